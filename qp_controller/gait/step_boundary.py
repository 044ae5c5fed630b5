"""Step boundaries: the upcoming touchdowns at which a new plan may take over, and where the feet will be.

In qp_controller.gait beside the step clock and the step adaptation it reads: a boundary is a
touchdown the clock schedules, at a foothold the adaptation predicts. The records (StepBoundary,
PlanSwitch) and the switching rule are described in qp_controller.plan_replacement and
docs/preemption.md; the controller does the switch itself. Pure functions.
"""

import numpy as np

from qp_controller import diagnostics as diag
from qp_controller.controller_config import ControllerConfig
from qp_controller.exceptions import PlanError
from qp_controller.gait.lip_state import LipState
from qp_controller.gait.step_adaptation import LearntCorrections, predicted_next_landing
from qp_controller.gait.step_clock import StepClock
from qp_controller.gait.walked_plan import WalkedPlan
from qp_controller.plan import WalkingPlan
from qp_controller.plan_replacement import StepBoundary


def check_switch_touchdown(walked: WalkedPlan, clock: StepClock, touchdown_count: int, plan: WalkingPlan,
                           touchdown_index: int) -> None:
    """Raise PlanError unless touchdown number ``touchdown_index`` (touchdowns since reset, counting it) is
    still ahead of the ``touchdown_count`` so far, is one after which ``walked`` still walks, and is a
    touchdown of ``plan.footsteps[1].foot`` (the new plan's stance foot)."""
    if touchdown_index <= touchdown_count:
        raise PlanError(
            f"touchdown_index = {touchdown_index} has passed ({touchdown_count} touchdowns so far); "
            "plan from a later step boundary"
        )
    step_index = clock.step_index
    k = step_index + touchdown_index - touchdown_count - 1
    steps = walked.footsteps
    if k >= len(steps) - 1:
        raise PlanError(
            f"touchdown_index = {touchdown_index} is past the last step after which the current plan "
            f"still walks (touchdown {touchdown_count + len(steps) - 1 - step_index}); plan from an earlier boundary"
        )
    if steps[k].foot != plan.footsteps[1].foot:
        raise PlanError(
            f"touchdown {touchdown_index} is of {steps[k].foot} but the new plan stands on "
            f"footsteps[1].foot = {plan.footsteps[1].foot!r}; the stance foot must be the one that touches down"
        )


def boundary_at(walked: WalkedPlan, index: int, touchdown_index: int, time_s: float, position_in_world: np.ndarray,
                other_position_in_world: np.ndarray) -> StepBoundary:
    """The StepBoundary of footstep ``index`` landing at simulator time ``time_s`` [s] at
    ``position_in_world`` [m] beside the other foot at ``other_position_in_world`` [m]: its heading, the
    plan's CoM height [m] and the planned CoM speed along the heading in mid-stance on it [m/s]."""
    plan = walked.plan
    steps = plan.footsteps
    step = steps[index]
    # Mid-stance on the new stance foot (the LIP apex over it), in the plan's clock.
    mid_s = 0.5 * (step.touchdown_time_s + steps[index + 1].touchdown_time_s)
    _, velocity = plan.com_reference_at(mid_s)
    forward = np.array([np.cos(step.heading_rad), np.sin(step.heading_rad)])
    return StepBoundary(
        touchdown_index=touchdown_index, time_s=float(time_s), foot=step.foot,
        position_in_world=np.asarray(position_in_world, dtype=float),
        other_position_in_world=np.asarray(other_position_in_world, dtype=float),
        heading_rad=float(step.heading_rad), com_height_m=float(plan.com_height_m),
        com_speed_mps=float(forward @ velocity[:2]),
    )


def step_boundary_ahead(config: ControllerConfig, walked: WalkedPlan, clock: StepClock, plan_start_s: float,
                        touchdown_count: int, stance_position_in_world: np.ndarray, swing_target_in_world: np.ndarray,
                        lip: LipState, corrections: LearntCorrections, time_s: float,
                        lead_s: float) -> StepBoundary | None:
    """The first upcoming touchdown expected at or after simulator time ``time_s + lead_s`` [s] after
    which ``walked`` is still walking, or None (stop state after stop(), fallen, done, or no such
    touchdown left). ``plan_start_s``: simulator time of plan time 0 [s].

    Times: the clock's scheduled touchdown (adapted duration) for the next one, the plan's step
    durations after it. Footholds [m]: the current swing target for the next touchdown, the
    step-to-step law one step further for the one after (step_adaptation.predicted_next_landing),
    the plan's footholds beyond."""
    if clock.phase in (diag.PHASE_FALLEN, diag.PHASE_DONE):
        return None
    if clock.phase == diag.PHASE_STOP and clock.stop_ticks_left < 0:
        return None
    steps = walked.footsteps
    k = clock.step_index
    if clock.in_single_support or clock.between_steps:
        next_time_s = clock.step_start_s + clock.step_duration_s(steps)
        landing = swing_target_in_world.copy() if clock.in_single_support else None
    else:
        next_time_s = steps[k].touchdown_time_s
        landing = None
    other = stance_position_in_world.copy()
    for j in range(len(steps) - 1 - k):
        index = k + j
        time_of_touchdown_s = plan_start_s + next_time_s + steps[index].touchdown_time_s - steps[k].touchdown_time_s
        if j == 0 and landing is not None:
            position = landing
        elif j == 1 and landing is not None:
            remaining_s = clock.step_start_s + clock.step_duration_s(steps) - (time_s - plan_start_s)
            position = predicted_next_landing(config, walked, clock, stance_position_in_world[:2], lip, corrections,
                                              landing, remaining_s)
        else:
            position = np.array(steps[index].position_in_world, dtype=float)
        if time_of_touchdown_s >= time_s + lead_s:
            return boundary_at(walked, index, touchdown_count + j + 1, time_of_touchdown_s, position, other)
        other = position
    return None
