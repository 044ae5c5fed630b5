"""A LIP WalkingPlan that starts from where the robot stands, for switching plans mid-walk.

qp_controller.lip_plan lays a walk out from feet side by side at the origin; this moves such a
plan rigidly (yaw about z, then a translation, mirrored when the right foot is the stance foot)
so that its stance footstep is ``stance`` and its first footstep is ``other`` (the foot about to
swing). The planner's own way to do the same is ltl_planner.planner.plan on an Environment whose
``start`` (StartPose: stance foot xy, heading, CoM height and speed) is the measured state.
"""

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from qp_controller.exceptions import PlanError
from qp_controller.lip_plan import lip_walking_plan
from qp_controller.plan import FEET, Footstep, WalkingPlan


def lip_plan_from_stance(
    other: Footstep,
    stance: Footstep,
    step_lengths_m: Sequence[float],
    heading_changes_rad: Sequence[float],
    step_duration_s: float = 0.4,
    com_height_m: float = 0.70,
) -> WalkingPlan:
    """A flat-ground plan whose footsteps[0] is ``other``, footsteps[1] is ``stance`` (its
    heading is the start heading) and whose steps follow lip_walking_plan's layout from there.
    Touchdown times are those of lip_walking_plan (footsteps[1] at 0.5 s)."""
    if other.foot == stance.foot:
        raise PlanError(f"other.foot = stance.foot = '{stance.foot}'; "
                        "the two starting footsteps must be different feet")
    base = lip_walking_plan(step_lengths_m, heading_changes_rad, step_duration_s=step_duration_s,
                            com_height_m=com_height_m)
    mirror = 1.0 if stance.foot == FEET[0] else -1.0  # lip_walking_plan stands on the left foot first
    swap = {FEET[0]: FEET[1], FEET[1]: FEET[0]}
    c, s = np.cos(stance.heading_rad), np.sin(stance.heading_rad)
    rotation = np.array([[c, -s], [s, c]]) @ np.diag([1.0, mirror])
    anchor = np.asarray(base.footsteps[1].position_in_world[:2], dtype=float)
    offset = np.asarray(stance.position_in_world[:2], dtype=float) - rotation @ anchor
    dz = float(stance.position_in_world[2] - base.footsteps[1].position_in_world[2])

    def moved(step: Footstep) -> Footstep:
        xy = rotation @ np.asarray(step.position_in_world[:2], dtype=float) + offset
        foot = step.foot if mirror > 0 else swap[step.foot]
        heading = stance.heading_rad + mirror * step.heading_rad
        return Footstep(foot, np.array([xy[0], xy[1], step.position_in_world[2] + dz]), heading, step.touchdown_time_s)

    footsteps = [Footstep(other.foot, np.asarray(other.position_in_world, dtype=float), other.heading_rad, 0.0)]
    footsteps += [moved(step) for step in base.footsteps[1:]]
    samples = np.array(base.com_samples_in_world, dtype=float)
    samples[:, 1:3] = samples[:, 1:3] @ rotation.T + offset
    samples[:, 4:6] = samples[:, 4:6] @ rotation.T
    samples[:, 3] += dz
    return replace(base, footsteps=tuple(footsteps), com_samples_in_world=samples, terrain_height_m=None)
