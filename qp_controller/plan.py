"""The controller's plain, typed input: footsteps, step timing and planned CoM samples.

Both the planner (ltl_planner.planner.plan, N x 7 CoM arrays) and the LIP generator in
qp_controller.lip_plan produce this.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from qp_controller.exceptions import PlanError

FEET = ("left_foot", "right_foot")


@dataclass(frozen=True)
class Footstep:
    """One foot contact. position_in_world: sphere-centre target in world [m]; heading_rad: base
    yaw planned while standing on it [rad]; touchdown_time_s: planned touchdown t_{k+1} [s]."""

    foot: str
    position_in_world: np.ndarray
    heading_rad: float
    touchdown_time_s: float


@dataclass(frozen=True)
class WalkingPlan:
    """A whole walk.

    footsteps[0], footsteps[1]: the initial contacts (both on the ground at t = 0).
    footsteps[1].touchdown_time_s: end of the initial double support; from then footsteps[1] is
    the stance foot. Step i >= 2 moves the foot of footsteps[i-2] to footsteps[i] during
    [footsteps[i-1].touchdown_time_s, footsteps[i].touchdown_time_s]; feet alternate.
    com_samples_in_world: N x 7 rows (t, x, y, z, vx, vy, vz) of the planned CoM, world [s, m, m/s].
    com_height_m: nominal CoM height above the stance foot used by the LIP model [m].
    final_capture_step: when True the last step is moved to the capture point so the robot ends
    at rest in double support instead of continuing to fall forward.
    terrain_height_m: optional terrain height z(x, y) in world [m]; when given, the controller
    keeps each feedback-moved foothold on the planned level (away from stair edges).
    foothold_admissible: optional (x, y, level_m) -> whether a foot may stand there [m] (the robot's
    foothold model, ltl_planner.environment.footholds, bound by the plan conversion); when given it
    replaces the terrain-only test of a foothold (the terrain within 6 cm at the level).
    step_length_bounds_m, apex_velocity_bounds_m_s: optional keyframe bounds of the planner
    (Sec. VII-A); when given, the controller bisects the next step length inside its bounds so
    that the predicted next apex velocity stays inside its bounds (Sec. VII-B).
    """

    footsteps: tuple[Footstep, ...]
    com_samples_in_world: np.ndarray
    com_height_m: float = 0.65
    final_capture_step: bool = True
    terrain_height_m: Callable[[float, float], float] | None = None
    foothold_admissible: Callable[[float, float, float], bool] | None = None
    step_length_bounds_m: tuple[float, float] | None = None
    apex_velocity_bounds_m_s: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if len(self.footsteps) < 3:
            raise PlanError(f"WalkingPlan has {len(self.footsteps)} footsteps; it needs >= 3 (two initial + one step)")
        for index, step in enumerate(self.footsteps):
            if step.foot not in FEET:
                raise PlanError(f"footsteps[{index}].foot = '{step.foot}' must be one of {FEET}")
            if index >= 1 and step.foot == self.footsteps[index - 1].foot:
                raise PlanError(f"footsteps[{index}].foot = '{step.foot}' repeats "
                                f"footsteps[{index - 1}]; feet alternate")
            if index >= 2 and step.touchdown_time_s <= self.footsteps[index - 1].touchdown_time_s:
                raise PlanError(
                    f"footsteps[{index}].touchdown_time_s = {step.touchdown_time_s} <= "
                    f"{self.footsteps[index - 1].touchdown_time_s}; touchdown times must increase"
                )
        samples = np.asarray(self.com_samples_in_world)
        if samples.ndim != 2 or samples.shape[1] != 7 or samples.shape[0] < 2:
            raise PlanError(f"com_samples_in_world has shape {samples.shape}; expected N x 7 with N >= 2")

    @property
    def step_count(self) -> int:
        """Number of swing steps (footsteps after the two initial contacts)."""
        return len(self.footsteps) - 2

    @property
    def end_time_s(self) -> float:
        """Planned touchdown of the last step [s]."""
        return self.footsteps[-1].touchdown_time_s

    def com_reference_at(self, time_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Planned CoM position [m] and velocity [m/s] in world at ``time_s`` (linear interpolation,
        held constant outside the samples)."""
        samples = self.com_samples_in_world
        times = samples[:, 0]
        index = int(np.searchsorted(times, time_s))
        if index <= 0:
            row = samples[0]
        elif index >= len(times):
            row = samples[-1]
        else:
            before, after = samples[index - 1], samples[index]
            weight = (time_s - before[0]) / (after[0] - before[0]) if after[0] > before[0] else 1.0
            row = before + weight * (after - before)
        return row[1:4].copy(), row[4:7].copy()
