"""Per-tick Pinocchio terms of eq. (15): mass matrix, bias forces, CoM and foot Jacobians and drifts.

Frames: Pinocchio's free-flyer velocity is in the base (local) frame; PyBullet gives the base
velocity in world, so ``state_from_observation`` rotates it. Foot Jacobians are
LOCAL_WORLD_ALIGNED (world axes, foot origin) and the drift J̇q̇ is the *classical* acceleration
of the frame, which is what a point-contact no-slip constraint needs.
"""

import functools
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from qp_controller.exceptions import StateError
from qp_controller.robot_model import RobotModel
from sim_bridge.observation import Observation


@dataclass(frozen=True)
class RobotState:
    """Generalised coordinates: q = (base position world, base quaternion xyzw, joints) and
    v = (base linear velocity in base, base angular velocity in base, joint velocities)."""

    q: np.ndarray
    v: np.ndarray


@dataclass(frozen=True)
class ModelTerms:
    """Everything build_qp needs from the model at one state (read-only arrays).

    mass_matrix (nv x nv) and bias_forces (nv): H and C of eq. (15b, 15c) stacked.
    com_in_world, com_velocity_in_world, com_jacobian (3 x nv), com_drift (J̇q̇, 3) [m, m/s, -, m/s^2].
    foot_positions_in_world, foot_velocities_in_world, foot_jacobians (3 x nv), foot_drifts (3).
    world_R_base, base_angular_velocity_in_base.
    joint_positions_rad, joint_velocities_rad_s: actuated part of q and v.
    """

    mass_matrix: np.ndarray
    bias_forces: np.ndarray
    com_in_world: np.ndarray
    com_velocity_in_world: np.ndarray
    com_jacobian: np.ndarray
    com_drift: np.ndarray
    foot_positions_in_world: dict[str, np.ndarray]
    foot_velocities_in_world: dict[str, np.ndarray]
    foot_jacobians: dict[str, np.ndarray]
    foot_drifts: dict[str, np.ndarray]
    world_R_base: np.ndarray
    base_angular_velocity_in_base: np.ndarray
    joint_positions_rad: np.ndarray
    joint_velocities_rad_s: np.ndarray


def state_from_observation(robot: RobotModel, observation: Observation) -> RobotState:
    """Build Pinocchio's (q, v) from a ground-truth observation, mapping joints by name."""
    base = observation.base
    world_R_base = base.world_R_base
    quat = pin.Quaternion(world_R_base)
    quat.normalize()
    try:
        joints_q = [observation.joint_positions_rad[name] for name in robot.joint_names]
        joints_v = [observation.joint_velocities_rad_s[name] for name in robot.joint_names]
    except KeyError as missing:
        raise StateError("observation joint name", str(missing)) from missing
    q = np.concatenate([base.position_in_world, quat.coeffs(), joints_q])
    v = np.concatenate(
        [
            world_R_base.T @ base.linear_velocity_base_in_world,
            world_R_base.T @ base.angular_velocity_base_in_world,
            joints_v,
        ]
    )
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
        raise StateError("robot state (q, v)", (q, v))
    return RobotState(q=q, v=v)


def compute_model_terms(robot: RobotModel, data: pin.Data, state: RobotState) -> ModelTerms:
    """Evaluate the rigid-body terms of eq. (15b-15e) at ``state`` (writes into ``data``).

    One ``computeAllTerms`` pass gives M, the bias forces, the CoM and its Jacobian, the joint
    Jacobians and the joint accelerations at q̈ = 0 (its forward pass leaves exactly those in
    ``data.a``). The drifts J̇q̇ are read from that pass: the classical frame acceleration of each
    foot, and the CoM acceleration from the stored kinematics (KinematicLevel.ACCELERATION), so
    the kinematics are not run a second time. Same numbers as compute_model_terms_reference.
    """
    model = robot.model
    q, v = state.q, state.v
    pin.computeAllTerms(model, data, q, v)
    pin.updateFramePlacements(model, data)
    pin.centerOfMass(model, data, pin.KinematicLevel.ACCELERATION, False)
    mass_matrix = np.array(data.M)
    # computeAllTerms (crba) fills the upper triangle; mirror it (a no-op where already full).
    lower = _lower_triangle_indices(model.nv)
    mass_matrix[lower] = mass_matrix.T[lower]
    feet_p, feet_v, feet_j, feet_a = {}, {}, {}, {}
    frame = pin.LOCAL_WORLD_ALIGNED
    for foot, frame_id in robot.foot_frame_ids.items():
        feet_p[foot] = data.oMf[frame_id].translation.copy()
        feet_v[foot] = pin.getFrameVelocity(model, data, frame_id, frame).linear
        feet_a[foot] = pin.getFrameClassicalAcceleration(model, data, frame_id, frame).linear
        feet_j[foot] = pin.getFrameJacobian(model, data, frame_id, frame)[:3]
    return ModelTerms(
        mass_matrix=mass_matrix,
        bias_forces=data.nle.copy(),
        com_in_world=data.com[0].copy(),
        com_velocity_in_world=data.vcom[0].copy(),
        com_jacobian=data.Jcom.copy(),
        com_drift=data.acom[0].copy(),
        foot_positions_in_world=feet_p,
        foot_velocities_in_world=feet_v,
        foot_jacobians=feet_j,
        foot_drifts=feet_a,
        world_R_base=data.oMi[1].rotation.copy(),
        base_angular_velocity_in_base=v[3:6].copy(),
        joint_positions_rad=q[7:].copy(),
        joint_velocities_rad_s=v[6:].copy(),
    )


@functools.cache
def _lower_triangle_indices(size: int) -> tuple[np.ndarray, np.ndarray]:
    return np.tril_indices(size, -1)
