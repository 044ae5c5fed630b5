"""Typed ground-truth observation returned by every SimBackend.

Frames: "world" is the inertial frame, z up; "base" is the base link frame of the URDF, whose
origin is the base inertial origin (kept at zero, because PyBullet reports that pose).
"""

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class BaseState:
    """Ground-truth floating-base state.

    world_T_base: 4x4 homogeneous transform of the base frame in world [m].
    linear_velocity_base_in_world: base origin velocity, world coordinates [m/s].
    angular_velocity_base_in_world: base angular velocity, world coordinates [rad/s].
    """

    world_T_base: np.ndarray
    linear_velocity_base_in_world: np.ndarray
    angular_velocity_base_in_world: np.ndarray

    @property
    def position_in_world(self) -> np.ndarray:
        """Base origin in world [m]."""
        return self.world_T_base[:3, 3]

    @property
    def world_R_base(self) -> np.ndarray:
        """Base orientation as a 3x3 rotation matrix (world from base)."""
        return self.world_T_base[:3, :3]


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
