"""The plan as the controller walks it: the given plan, the steps in place after it, and its LIP constants.

Here rather than in qp_controller.plan: a WalkingPlan is what the planner hands over; which steps
are walked after it and the nominal DCMs the placement law aims at are the gait's business, and
change when the controller loads a plan (reset, plan switch), not when a plan is built.
"""

from dataclasses import dataclass, replace

import numpy as np

from qp_controller.foot_placement import nominal_step_dcms, omega
from qp_controller.plan import FEET, Footstep, WalkingPlan

# Half the stance width of the balance steps, whatever the plan's last two feet say [m].
BALANCE_HALF_WIDTH_LIMITS_M = (0.08, 0.15)


def with_balance_steps(plan: WalkingPlan, count: int, duration_s: float) -> WalkingPlan:
    """``plan`` followed by ``count`` steps in place beside the midpoint of its last two feet.

    A point-footed biped cannot stand still: stepping in place is how it stays up once the plan is
    done. The steps alternate feet from the plan's last one, ``duration_s`` [s] apart, at half the
    last two feet's lateral distance (clipped to BALANCE_HALF_WIDTH_LIMITS_M [m]) on each side of
    their midpoint, each foot at the height it last stood at. ``count`` <= 0 returns ``plan``.
    """
    if count <= 0:
        return plan
    steps = list(plan.footsteps)
    last, before = steps[-1], steps[-2]
    heading = last.heading_rad
    last_in_world, before_in_world = np.asarray(last.position_in_world), np.asarray(before.position_in_world)
    middle = 0.5 * (last_in_world + before_in_world)
    lateral = np.array([[-np.sin(heading)], [np.cos(heading)]])
    half_width = 0.5 * float(np.linalg.norm((last_in_world - before_in_world)[:2] @ lateral))
    half_width = float(np.clip(half_width, *BALANCE_HALF_WIDTH_LIMITS_M))
    left = np.array([-np.sin(heading), np.cos(heading), 0.0])
    time_s = last.touchdown_time_s
    foot = last.foot
    for _ in range(count):
        foot = FEET[1] if foot == FEET[0] else FEET[0]
        side = 1.0 if foot == FEET[0] else -1.0
        position = middle + side * half_width * left
        position[2] = last.position_in_world[2] if foot == last.foot else before.position_in_world[2]
        time_s += duration_s
        steps.append(Footstep(foot, position, heading, time_s))
    return replace(plan, footsteps=tuple(steps))


@dataclass(frozen=True)
class WalkedPlan:
    """A plan loaded into the controller.

    plan: the given plan with its balance steps appended (with_balance_steps).
    planned_footsteps: footsteps of the given plan, balance steps not counted [-].
    omega_1_s: LIP natural frequency ω = sqrt(g / z0) of the plan's CoM height (eq. 10) [1/s].
    nominal_dcm_in_world: K x 2 nominal DCMs ξ*_k at the start of each stance k, world xy [m]
        (read-only; foot_placement.nominal_step_dcms).
    """

    plan: WalkingPlan
    planned_footsteps: int
    omega_1_s: float
    nominal_dcm_in_world: np.ndarray

    @property
    def footsteps(self) -> tuple[Footstep, ...]:
        """The walked footsteps, balance steps included."""
        return self.plan.footsteps


def walked_plan(plan: WalkingPlan, balance_steps: int, balance_step_duration_s: float) -> WalkedPlan:
    """Load ``plan``: append ``balance_steps`` steps in place ``balance_step_duration_s`` [s] apart and
    compute the nominal DCMs of every stance (the first stance takes the second's duration; without a
    final capture step one more nominal step is extrapolated so that the last DCM is not a stop)."""
    planned_footsteps = len(plan.footsteps)
    plan = with_balance_steps(plan, balance_steps, balance_step_duration_s)
    steps = plan.footsteps
    xy = np.array([s.position_in_world[:2] for s in steps])
    durations = np.array(
        [steps[k + 1].touchdown_time_s - steps[k].touchdown_time_s for k in range(len(steps) - 1)] + [1.0]
    )
    durations[0] = durations[1]
    if not plan.final_capture_step:
        xy = np.vstack([xy, 2 * xy[-1] - xy[-3]])
        durations = np.append(durations, durations[-2])
    nominal_dcm = nominal_step_dcms(xy, durations, plan.com_height_m)
    nominal_dcm.setflags(write=False)
    return WalkedPlan(plan, planned_footsteps, omega(plan.com_height_m), nominal_dcm)
