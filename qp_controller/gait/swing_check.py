"""Offline swing check: every phase of every step of a WalkingPlan against the terrain.

Each step's reference is built by qp_controller.gait.step_swing.StepSwing, as the controller
builds it, towards the plan's own foothold (no feedback) and sampled over the whole swing. Two
clearances of the foot sphere's bottom are measured:

- ``min_clearance_m``: above the highest terrain across the swing's band (the swing settings'
  pad_m to either side of the path at the foot: foot and shank) that stands higher than the level
  the foot is leaving (while it rises and holds) or reaching (while it descends): a riser, a side
  wall, the edge stepped off; inf for a step with no such terrain (flat ground);
- ``min_foot_clearance_m``: above the terrain under the sphere itself, over the whole swing
  (negative: the reference goes through the terrain).
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from qp_controller.controller_config import FOOT_RADIUS_M, ControllerConfig
from qp_controller.gait.step_swing import StepSwing
from qp_controller.plan import WalkingPlan
from qp_controller.swing_trajectory import SwingTerrainSettings, padded_terrain_height_m

# Terrain within this of a level counts as that level [m].
LEVEL_TOLERANCE_M = 0.005
# Probes across the band, in units of pad_m from the path (as the swing's own terrain profile).
BAND_WEIGHTS = (-1.0, -0.5, 0.0, 0.5, 1.0)


@dataclass(frozen=True)
class SwingClearance:
    """Clearances of the swing that lands ``plan.footsteps[footstep_index]`` (module docstring) [m]."""

    footstep_index: int
    foot: str
    min_clearance_m: float
    min_clearance_phase: float
    min_foot_clearance_m: float


def check_swing_clearance(
    plan: WalkingPlan,
    config: ControllerConfig,
    terrain_height_m: Callable[[float, float], float] | None = None,
    samples_per_step: int = 200,
) -> tuple[SwingClearance, ...]:
    """SwingClearance of every step of ``plan`` walked with ``config``.

    ``terrain_height_m``: the terrain to check against [m]; None: the plan's own terrain (flat
    ground at 0 for a plan without one). The controller shapes its swings with the plan's terrain.
    """
    terrain = terrain_height_m or plan.terrain_height_m or (lambda x, y: 0.0)
    pad_m = (config.swing_terrain or SwingTerrainSettings()).pad_m
    steps = plan.footsteps
    results = []
    for index in range(2, len(steps)):
        start = np.array(steps[index - 2].position_in_world, dtype=float)
        target = np.array(steps[index].position_in_world, dtype=float)
        target[2] -= config.touchdown_sink_m
        duration_s = steps[index].touchdown_time_s - steps[index - 1].touchdown_time_s
        swing = StepSwing(config, plan.terrain_height_m, start, target)
        direction = (target - start)[:2]
        length = float(np.linalg.norm(direction))
        across = np.array([-direction[1], direction[0]]) / length if length > 0.0 else np.zeros(2)
        best, best_phase, foot_best = np.inf, 0.0, np.inf
        for phase in np.linspace(0.0, 1.0, samples_per_step + 1):
            x, y, z = swing.sample(target, phase * duration_s, duration_s).position_in_world
            bottom = z - FOOT_RADIUS_M
            foot_best = min(foot_best, bottom - padded_terrain_height_m(terrain, x, y, FOOT_RADIUS_M))
            descending = phase >= swing.shape.descent_start_phase
            level_m = (target[2] if descending else start[2]) - FOOT_RADIUS_M
            highest = max(terrain(float(x + w * pad_m * across[0]), float(y + w * pad_m * across[1]))
                          for w in BAND_WEIGHTS)
            if highest > level_m + LEVEL_TOLERANCE_M and bottom - highest < best:
                best, best_phase = bottom - highest, float(phase)
        results.append(SwingClearance(index, steps[index].foot, float(best), best_phase, float(foot_best)))
    return tuple(results)
