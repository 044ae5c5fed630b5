"""Honest fall detection from ground truth: base height, base tilt, and non-foot contacts."""

from dataclasses import dataclass

import numpy as np

from sim_bridge.observation import Observation


@dataclass(frozen=True)
class FallCriteria:
    """Thresholds. min_base_height_above_feet_m: base origin above the higher foot [m] (legs are
    1.01 m; walking keeps it near 0.85 m). max_tilt_rad: angle between base z and world z [rad]."""

    min_base_height_above_feet_m: float = 0.45
    max_tilt_rad: float = 0.8


@dataclass(frozen=True)
class FallVerdict:
    """fell: True once any criterion is violated; detail says which one, with the value."""

    fell: bool
    detail: str


def detect_fall(observation: Observation, criteria: FallCriteria = FallCriteria()) -> FallVerdict:
    """Judge whether the robot has fallen on this tick."""
    if observation.non_foot_contact_links:
        return FallVerdict(True, f"non-foot contact with terrain: {', '.join(observation.non_foot_contact_links)}")
    base_z = float(observation.base.position_in_world[2])
    feet_z = max(float(c.position_in_world[2]) for c in observation.foot_contacts.values())
    height = base_z - feet_z
    if height < criteria.min_base_height_above_feet_m:
        return FallVerdict(
            True,
            f"base height above feet {height:.3f} m < {criteria.min_base_height_above_feet_m} m",
        )
    tilt = float(np.arccos(np.clip(observation.base.world_R_base[2, 2], -1.0, 1.0)))
    if tilt > criteria.max_tilt_rad:
        return FallVerdict(True, f"base tilt {tilt:.3f} rad > {criteria.max_tilt_rad} rad")
    return FallVerdict(False, "")
