"""Per-tick task references that the walking logic hands to build_qp."""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class QpWeights:
    """Weights of eq. (15a) plus the additions documented in docs/robot_and_control.md.

    com, stance, swing: the paper's w_com = 1e5, w_st = 1e8, w_sw = 1e5.
    torque_change: w_tau on ||τ - τ_prev||^2. base_orientation, posture: added tasks that fix the
    base attitude and the leg redundancy the paper's planar model did not have.
    regularisation: on q̈ and λ so that H is positive definite.
    """

    com: tuple[float, float, float] = (1e2, 1e2, 1e6)
    stance: float = 1e8
    swing: float = 1e5
    torque_change: float = 1e-2
    torque: float = 1e-4
    base_orientation: tuple[float, float, float] = (1e5, 1e5, 1e3)
    posture: float = 1e1
    regularisation: float = 1e-6


@dataclass(frozen=True)
class TaskReferences:
    """What the QP should achieve at this tick (all accelerations already include feedback).

    com_acceleration_in_world [m/s^2]: ẍ_k of eq. (15a).
    foot_acceleration_in_world [m/s^2]: per foot, desired acceleration (zero for stance, eq. 15d
        with α = 0; the swing profile's f̈_k plus feedback for the swing foot, eq. 15e).
    foot_in_stance: per foot, True when the foot is a contact (λ free in the friction cone).
    base_angular_acceleration_in_base [rad/s^2]: attitude task.
    joint_acceleration_rad_s2: posture task per actuated joint (Pinocchio order).
    previous_torques_nm: τ_pre of eq. (15a).
    friction_coefficient: μ of the linearised friction cone (15h) [-].
    max_normal_force_n: upper bound of each contact's normal force [N].
    joint_limit_horizon_s: horizon over which (15g) is enforced on accelerations [s].
    """

    com_acceleration_in_world: np.ndarray
    foot_acceleration_in_world: dict[str, np.ndarray]
    foot_in_stance: dict[str, bool]
    base_angular_acceleration_in_base: np.ndarray
    joint_acceleration_rad_s2: np.ndarray
    previous_torques_nm: np.ndarray
    friction_coefficient: float = 0.8
    max_normal_force_n: float = 1500.0
    joint_limit_horizon_s: float = 0.05
