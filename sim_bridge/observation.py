"""Typed ground-truth observation returned by every SimBackend.

Frames: "world" is the inertial frame, z up; "base" is the base link frame of the URDF, whose
origin is the base inertial origin (kept at zero, because PyBullet reports that pose).
"""

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class BaseState:
    """Ground-truth floating-base state.

    world_T_base: 4x4 homogeneous transform of the base frame in world [m].
    linear_velocity_base_in_world: base origin velocity, world coordinates [m/s].
    angular_velocity_base_in_world: base angular velocity, world coordinates [rad/s].
    orientation_xyzw: world_R_base as the unit quaternion (x, y, z, w) it was measured as (the
        simulator's, or the message's), so that the lockstep and the controller's model carry it
        on instead of deriving it again from world_T_base; None for an observation made from a
        rotation alone (then ``quaternion_xyzw`` derives it).
    """

    world_T_base: np.ndarray
    linear_velocity_base_in_world: np.ndarray
    angular_velocity_base_in_world: np.ndarray
    orientation_xyzw: tuple | None = None

    @property
    def position_in_world(self) -> np.ndarray:
        """Base origin in world [m]."""
        return self.world_T_base[:3, 3]

    @property
    def world_R_base(self) -> np.ndarray:
        """Base orientation as a 3x3 rotation matrix (world from base)."""
        return self.world_T_base[:3, :3]

    def quaternion_xyzw(self) -> tuple:
        """Base orientation as a unit quaternion (x, y, z, w): the measured one, else world_R_base's."""
        if self.orientation_xyzw is not None:
            return self.orientation_xyzw
        return quaternion_xyzw_of_rotation(self.world_T_base[:3, :3].tolist())


def quaternion_xyzw_of_rotation(rotation: list) -> tuple:
    """Unit quaternion (x, y, z, w) of a rotation matrix given as three rows of floats.

    Eigen's algorithm (that of pin.Quaternion(R).normalize()), in plain floats because a 3x3 is
    too small for numpy calls to pay off; it agrees with Pinocchio to 2.3e-16
    (tests/qp_controller/test_tick_equivalence.py) and is stable on every branch of the trace.
    """
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = rotation
    trace = m00 + m11 + m22
    if trace > 0.0:
        t = math.sqrt(trace + 1.0)
        w = 0.5 * t
        t = 0.5 / t
        x, y, z = (m21 - m12) * t, (m02 - m20) * t, (m10 - m01) * t
    else:
        i = 1 if m11 > m00 else 0
        if m22 > (m11 if i else m00):
            i = 2
        j, k = (i + 1) % 3, (i + 2) % 3
        m = rotation
        t = math.sqrt(m[i][i] - m[j][j] - m[k][k] + 1.0)
        xyz = [0.0, 0.0, 0.0]
        xyz[i] = 0.5 * t
        t = 0.5 / t
        w = (m[k][j] - m[j][k]) * t
        xyz[j] = (m[j][i] + m[i][j]) * t
        xyz[k] = (m[k][i] + m[i][k]) * t
        x, y, z = xyz
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    return x / norm, y / norm, z / norm, w / norm


@dataclass(frozen=True)
class FootContact:
    """Contact of one foot with the terrain.

    force_in_world: total contact force on the foot (normal + friction), world [N].
    in_contact: True when at least one contact point exists this tick.
    position_in_world: foot sphere centre in world [m].
    """

    in_contact: bool
    force_in_world: np.ndarray
    position_in_world: np.ndarray


@dataclass(frozen=True)
class Observation:
    """Everything a controller may read after one simulator tick.

    time_s: simulated time [s]; tick: number of steps taken since reset [-].
    joint_positions_rad / joint_velocities_rad_s: by joint name (never by simulator index).
    com_position_in_world / com_velocity_in_world: whole-body centre of mass [m], [m/s].
    foot_contacts: by foot link name, e.g. "left_foot".
    non_foot_contact_links: robot links other than the feet that touch the terrain (fall cue).
    """

    time_s: float
    tick: int
    base: BaseState
    joint_positions_rad: dict[str, float]
    joint_velocities_rad_s: dict[str, float]
    com_position_in_world: np.ndarray
    com_velocity_in_world: np.ndarray
    foot_contacts: dict[str, FootContact]
    non_foot_contact_links: tuple[str, ...] = field(default_factory=tuple)
