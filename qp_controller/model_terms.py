"""Per-tick Pinocchio terms of eq. (15): mass matrix, bias forces, CoM and foot Jacobians and drifts.

Frames: Pinocchio's free-flyer velocity is in the base (local) frame; PyBullet gives the base
velocity in world, so ``state_from_observation`` rotates it. Foot Jacobians are
LOCAL_WORLD_ALIGNED (world axes, foot origin) and the drift J̇q̇ is the *classical* acceleration
of the frame, which is what a point-contact no-slip constraint needs.
"""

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
    """Build Pinocchio's (q, v) from a ground-truth observation, mapping joints by name.

    The base velocities are rotated into the base frame (world_R_base^T). Assembled as one list of
    floats and one array (q and v are views of it) so that a single finiteness check covers both.
    """
    base = observation.base
    world_T_base = base.world_T_base
    rotation = world_T_base[:3, :3].tolist()
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = rotation
    lx, ly, lz = base.linear_velocity_base_in_world.tolist()
    ax, ay, az = base.angular_velocity_base_in_world.tolist()
    names = robot.joint_names
    positions, velocities = observation.joint_positions_rad, observation.joint_velocities_rad_s
    try:
        joints_q = [positions[name] for name in names]
        joints_v = [velocities[name] for name in names]
    except KeyError as missing:
        raise StateError("observation joint name", str(missing)) from missing
    values = world_T_base[:3, 3].tolist()
    values += base.quaternion_xyzw()
    values += joints_q
    values += (
        r00 * lx + r10 * ly + r20 * lz,
        r01 * lx + r11 * ly + r21 * lz,
        r02 * lx + r12 * ly + r22 * lz,
        r00 * ax + r10 * ay + r20 * az,
        r01 * ax + r11 * ay + r21 * az,
        r02 * ax + r12 * ay + r22 * az,
    )
    values += joints_v
    buffer = np.array(values, dtype=float)
    nq = 7 + len(names)
    q, v = buffer[:nq], buffer[nq:]
    if not np.isfinite(buffer).all():
        raise StateError("robot state (q, v)", (q, v))
    return RobotState(q=q, v=v)


def compute_model_terms(robot: RobotModel, data: pin.Data, state: RobotState) -> ModelTerms:
    """Evaluate the rigid-body terms of eq. (15b-15e) at ``state`` (writes into ``data``).

    One ``computeAllTerms`` pass gives M (both triangles), the bias forces, the CoM and its
    Jacobian, the joint Jacobians and the joint accelerations at q̈ = 0 (its forward pass leaves
    exactly those in ``data.a``). The drifts J̇q̇ are read from that pass: the classical frame
    acceleration of each foot, and the CoM acceleration from the stored kinematics
    (KinematicLevel.ACCELERATION), so the kinematics are not run a second time. Same numbers as
    compute_model_terms_reference (tests/qp_controller/test_tick_equivalence.py).
    """
    model = robot.model
    q, v = state.q, state.v
    pin.computeAllTerms(model, data, q, v)
    pin.updateFramePlacements(model, data)
    pin.centerOfMass(model, data, pin.KinematicLevel.ACCELERATION, False)
    feet_p, feet_v, feet_j, feet_a = {}, {}, {}, {}
    frame = pin.LOCAL_WORLD_ALIGNED
    oMf = data.oMf
    # Copies, not views: data is overwritten next tick, and ``Motion.linear`` of the temporary
    # Motion is a view that does not keep the Motion alive (owndata False, base None).
    for foot, frame_id in robot.foot_frame_ids.items():
        feet_p[foot] = oMf[frame_id].translation.copy()
        feet_v[foot] = pin.getFrameVelocity(model, data, frame_id, frame).linear.copy()
        feet_a[foot] = pin.getFrameClassicalAcceleration(model, data, frame_id, frame).linear.copy()
        feet_j[foot] = pin.getFrameJacobian(model, data, frame_id, frame)[:3]
    return ModelTerms(
        mass_matrix=data.M.copy(),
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
