"""External pushes on the base: an explicit *test disturbance*, never stabilisation.

A push is an impulse J [N s] in the world frame, applied as a constant force F = J / T on the
base's centre of mass (its origin) for T = ``duration_s`` (default 0.1 s = 100 ticks of 1 ms),
through PyBulletBackend.apply_base_force_in_world (pybullet.applyExternalForce, WORLD_FRAME).
The robot's velocity changes by about J / m (m = 20 kg for config/robot/biped.urdf, so 10 N s
is 0.5 m/s). Pushes only ever destabilise: the robot still moves only through joint torques
and contacts; the push is the thing being resisted.
"""

from dataclasses import dataclass

import numpy as np

from sim_bridge.exceptions import SimBridgeError


class DisturbanceError(SimBridgeError):
    """A Push is invalid (non-positive duration, non-finite impulse, start before time 0)."""

    def __init__(self, field_name: str, value: object, rule: str) -> None:
        self.field_name = field_name
        self.value = value
        super().__init__(f"Push.{field_name} = {value!r} violates {rule}; fix the push definition")


#: Unit directions in the world frame for a robot walking along +x (heading 0).
SAGITTAL_IN_WORLD = np.array([1.0, 0.0, 0.0])
LATERAL_IN_WORLD = np.array([0.0, 1.0, 0.0])


@dataclass(frozen=True)
class Push:
    """impulse_in_world_n_s: J [N s], world frame; start_time_s: simulator time of the first
    pushed step [s]; duration_s: T [s]; time_step_s: simulator tick [s]."""

    impulse_in_world_n_s: np.ndarray
    start_time_s: float
    duration_s: float = 0.1
    time_step_s: float = 1e-3

    def __post_init__(self) -> None:
        impulse = np.asarray(self.impulse_in_world_n_s, dtype=float)
        if impulse.shape != (3,) or not np.isfinite(impulse).all():
            raise DisturbanceError("impulse_in_world_n_s", self.impulse_in_world_n_s, "a finite 3-vector [N s]")
        if not self.duration_s >= self.time_step_s:
            raise DisturbanceError("duration_s", self.duration_s, f"duration_s >= time_step_s = {self.time_step_s}")
        if not self.start_time_s >= 0.0:
            raise DisturbanceError("start_time_s", self.start_time_s, "start_time_s >= 0")

    @property
    def first_tick(self) -> int:
        """Index of the first pushed tick (the step that starts at start_time_s)."""
        return int(round(self.start_time_s / self.time_step_s))

    @property
    def tick_count(self) -> int:
        """Number of pushed ticks; force * tick_count * time_step_s == impulse exactly."""
        return int(round(self.duration_s / self.time_step_s))

    @property
    def force_in_world_n(self) -> np.ndarray:
        """The constant force F = J / (tick_count * time_step_s) [N]."""
        return np.asarray(self.impulse_in_world_n_s, dtype=float) / (self.tick_count * self.time_step_s)

    def force_at_tick(self, tick: int) -> np.ndarray:
        """Force [N] for the step that starts at simulator tick ``tick`` (zero outside the window)."""
        if self.first_tick <= tick < self.first_tick + self.tick_count:
            return self.force_in_world_n
        return np.zeros(3)

    def apply(self, backend, tick: int) -> bool:
        """Apply this push's force for the step about to start at ``tick`` (call before
        backend.step); returns True when a force was applied."""
        if not self.first_tick <= tick < self.first_tick + self.tick_count:
            return False
        backend.apply_base_force_in_world(self.force_in_world_n)
        return True
