"""The Pinocchio model of config/robot/biped.urdf with a free-flyer base, its name maps, and the
standing posture a walk starts from."""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ltl_share.paths import ROBOT_URDF_PATH
from qp_controller.exceptions import QpControllerError
from qp_controller.plan import FEET, WalkingPlan
from sim_bridge.backend import InitialState

DEFAULT_URDF_PATH = ROBOT_URDF_PATH
FOOT_FRAMES = ("left_foot", "right_foot")


@dataclass(frozen=True)
class RobotModel:
    """Pinocchio model plus the names and limits the QP needs.

    joint_names: actuated joints in Pinocchio order (v index 6 + i) [-].
    position_lower_rad / position_upper_rad / effort_limit_nm: per actuated joint, from the URDF.
    foot_frame_ids: Pinocchio frame id of each foot sphere centre.
    total_mass_kg: whole-body mass [kg].
    """

    model: pin.Model
    joint_names: tuple[str, ...]
    position_lower_rad: np.ndarray
    position_upper_rad: np.ndarray
    effort_limit_nm: np.ndarray
    foot_frame_ids: dict[str, int]
    total_mass_kg: float

    @property
    def nv(self) -> int:
        """Number of velocity coordinates (6 base + actuated joints)."""
        return self.model.nv

    @property
    def n_actuated(self) -> int:
        """Number of actuated joints."""
        return self.model.nv - 6


def load_robot_model(urdf_path: Path = DEFAULT_URDF_PATH) -> RobotModel:
    """Load the biped URDF into Pinocchio with a free-flyer root joint."""
    model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
    joint_names = tuple(model.names[2:])
    for joint_id in range(2, model.njoints):
        if model.joints[joint_id].nv != 1:
            raise QpControllerError(
                f"{urdf_path}: joint '{model.names[joint_id]}' has nv={model.joints[joint_id].nv}; "
                "only 1-DoF revolute joints are supported"
            )
    foot_ids = {}
    for foot in FOOT_FRAMES:
        if not model.existFrame(foot):
            raise QpControllerError(f"{urdf_path}: frame '{foot}' missing; the feet must be links named {FOOT_FRAMES}")
        foot_ids[foot] = model.getFrameId(foot)
    return RobotModel(
        model=model,
        joint_names=joint_names,
        position_lower_rad=np.array(model.lowerPositionLimit[7:]),
        position_upper_rad=np.array(model.upperPositionLimit[7:]),
        effort_limit_nm=np.array(model.effortLimit[6:]),
        foot_frame_ids=foot_ids,
        total_mass_kg=float(sum(inertia.mass for inertia in model.inertias)),
    )


def standing_posture(robot: RobotModel, plan: WalkingPlan) -> InitialState:
    """Joint angles and base pose with both feet on their initial footsteps and the CoM at the
    plan's first CoM sample (a point-footed robot cannot stand: the plan's small lean ahead of
    the feet starts the walk)."""
    left = next(f for f in plan.footsteps[:2] if f.foot == FEET[0]).position_in_world
    right = next(f for f in plan.footsteps[:2] if f.foot == FEET[1]).position_in_world
    data = robot.model.createData()
    base = np.array([0.5 * (left[0] + right[0]), 0.5 * (left[1] + right[1]), 0.0])
    base[2] = max(left[2], right[2]) + plan.com_height_m + 0.22
    joints: dict[str, float] = {}
    for _ in range(30):
        joints = {}
        for side, foot in (("left", left), ("right", right)):
            hip = base + np.array([0.0, 0.1 if side == "left" else -0.1, 0.0])
            dx, dy, dz = foot - hip
            roll = float(np.arctan2(dy, -dz))
            sagittal_z = -np.hypot(dy, dz)
            distance = min(np.hypot(dx, sagittal_z), 0.999)
            knee = float(np.arccos(2.0 * distance**2 - 1.0))
            alpha = float(np.arctan2(-dx, -sagittal_z))
            joints.update({f"{side}_hip_yaw": 0.0, f"{side}_hip_roll": roll,
                           f"{side}_hip_pitch": alpha - knee / 2.0, f"{side}_knee": knee})
        q = np.concatenate([base, [0, 0, 0, 1], [joints[n] for n in robot.joint_names]])
        com = pin.centerOfMass(robot.model, data, q)
        target_com = plan.com_samples_in_world[0, 1:3]
        base[:2] += target_com - com[:2]
        base[2] += max(left[2], right[2]) - 0.01 + plan.com_height_m - com[2]
    return InitialState(base_position_in_world=base, base_yaw_rad=0.0, joint_positions_rad=joints)
