"""The Pinocchio model of config/robot/biped.urdf with a free-flyer base, and its name maps."""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from qp_controller.exceptions import QpControllerError

DEFAULT_URDF_PATH = Path(__file__).resolve().parent.parent / "config" / "robot" / "biped.urdf"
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
