"""qp_controller.gait.step_boundary: boundaries ahead on a hand-made plan, and the switch touchdown checks."""

import numpy as np
import pytest

from qp_controller import diagnostics as diag
from qp_controller.controller_config import ControllerConfig
from qp_controller.exceptions import PlanError
from qp_controller.gait.lip_state import unmeasured_lip_state
from qp_controller.gait.step_adaptation import no_corrections
from qp_controller.gait.step_boundary import boundary_at, check_switch_touchdown, step_boundary_ahead
from qp_controller.gait.step_clock import StepClock, stopped_clock
from qp_controller.gait.walked_plan import walked_plan
from qp_controller.plan import FEET, Footstep, WalkingPlan

LEFT, RIGHT = FEET
CONFIG = ControllerConfig()
PLAN = WalkingPlan(
    footsteps=(
        Footstep(LEFT, np.array([0.0, 0.1, 0.01]), 0.0, 0.0),
        Footstep(RIGHT, np.array([0.0, -0.1, 0.01]), 0.0, 0.5),
        Footstep(LEFT, np.array([0.3, 0.1, 0.01]), 0.0, 1.0),
        Footstep(RIGHT, np.array([0.6, -0.1, 0.01]), 0.0, 1.5),
        Footstep(LEFT, np.array([0.9, 0.1, 0.01]), 0.0, 2.0),
    ),
    com_samples_in_world=np.array([[0.0, 0.0, 0.0, 0.66, 0.0, 0.0, 0.0], [3.0, 0.9, 0.0, 0.66, 0.3, 0.0, 0.0]]),
    com_height_m=0.65,
)
WALKED = walked_plan(PLAN, 0, 0.4)
STANCE = np.array([0.0, -0.1, 0.01])
START_S = 10.0  # simulator time of plan time 0 [s]


def ahead(clock: StepClock, time_s: float, lead_s: float = 0.0, touchdowns: int = 0):
    return step_boundary_ahead(CONFIG, WALKED, clock, START_S, touchdowns, STANCE, np.array([0.31, 0.1, 0.0]),
                               unmeasured_lip_state(), no_corrections(), time_s, lead_s)


def test_in_the_initial_double_support_boundaries_are_the_planned_touchdowns():
    clock = stopped_clock(WALKED.footsteps, 0).stop_ticked()
    first = ahead(clock, START_S)
    assert first.touchdown_index == 1 and first.foot == LEFT
    assert first.time_s == pytest.approx(START_S + 1.0)
    np.testing.assert_array_equal(first.position_in_world, PLAN.footsteps[2].position_in_world)
    np.testing.assert_array_equal(first.other_position_in_world, STANCE)
    later = ahead(clock, START_S, lead_s=1.2)
    assert later.touchdown_index == 2 and later.foot == RIGHT and later.time_s == pytest.approx(START_S + 1.5)
    np.testing.assert_array_equal(later.other_position_in_world, PLAN.footsteps[2].position_in_world)
    # The last footstep is not a boundary: the plan no longer walks after it.
    assert ahead(clock, START_S, lead_s=1.7) is None


def test_in_single_support_the_next_boundary_is_the_swing_target_at_the_adapted_time():
    clock = StepClock(diag.PHASE_SINGLE_SUPPORT_RIGHT, RIGHT, step_index=2, step_start_s=0.5).shortened(0.4)
    boundary = ahead(clock, START_S + 0.6, touchdowns=0)
    assert boundary.time_s == pytest.approx(START_S + 0.9)
    np.testing.assert_array_equal(boundary.position_in_world, [0.31, 0.1, 0.0])


def test_no_boundary_when_stopped_fallen_or_done():
    clock = stopped_clock(WALKED.footsteps, 0).stop_ticked()
    assert ahead(clock.stopped(), START_S) is None
    assert ahead(clock.fallen(), START_S) is None
    assert ahead(StepClock(diag.PHASE_DONE, LEFT, step_index=5), START_S) is None


def test_boundary_carries_the_planned_mid_stance_speed():
    boundary = boundary_at(WALKED, 2, 1, 11.0, np.zeros(3), np.ones(3))
    _, velocity = PLAN.com_reference_at(1.25)
    assert boundary.com_speed_mps == pytest.approx(velocity[0])
    assert boundary.com_height_m == pytest.approx(0.65) and boundary.heading_rad == 0.0


def test_switch_touchdowns_that_cannot_be_used_are_refused_with_the_reason():
    clock = StepClock(diag.PHASE_SINGLE_SUPPORT_RIGHT, RIGHT, step_index=2)
    new_plan_on_left = PLAN  # footsteps[1] is right: it needs a right touchdown
    with pytest.raises(PlanError, match="has passed"):
        check_switch_touchdown(WALKED, clock, 1, new_plan_on_left, 1)
    with pytest.raises(PlanError, match="is of left_foot but the new plan stands on"):
        check_switch_touchdown(WALKED, clock, 0, new_plan_on_left, 1)
    check_switch_touchdown(WALKED, clock, 0, new_plan_on_left, 2)
    with pytest.raises(PlanError, match="past the last step"):
        check_switch_touchdown(WALKED, clock, 0, new_plan_on_left, 4)
