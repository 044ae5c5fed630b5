"""Replacement plans (docs/preemption.md): the planner's plan from a step boundary -> the WalkingPlan
that takes over at that touchdown; and the inverse foot placement the planner starts from."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from builtin_interfaces.msg import Time

from ltl_planner import messages
from ltl_planner.environment.environment import Environment
from ltl_planner.environment.parts import StartPose
from ltl_planner.plan_outcome import with_first_foot
from ltl_planner.task_solver import TaskSolver
from qp_controller.gait.conversion import (
    LEFT,
    RIGHT,
    ROBOT_PACED,
    ConversionSettings,
    PlanConversionError,
    first_plan_from_messages,
    initial_stance_position,
    replacement_plan_from_messages,
    start_contact_xy,
)
from qp_controller.gait.robot_paced import INITIAL_DOUBLE_SUPPORT_S

WORLD = Path(__file__).resolve().parents[2] / "config" / "environments" / "test_small.yaml"
TASK = "F G yellow & G !obs"
STAMP = Time(sec=3, nanosec=0)
# The right foot lands here at the boundary, heading 0.2 rad; the left foot stands behind it.
RIGHT_FOOT_XY = (1.6, 1.3)
HEADING_RAD = 0.2
OTHER_FOOT = np.array([1.2, 1.5, 0.01])


@pytest.fixture(scope="module")
def boundary_plan():
    solver = TaskSolver(str(WORLD), "scn1", "levelset")
    p0 = start_contact_xy(RIGHT_FOOT_XY, HEADING_RAD, RIGHT)
    solver.environment = dataclasses.replace(solver.environment, start=StartPose(p0, HEADING_RAD, 0.65, 0.5))
    outcome = solver.solve(1, TASK)
    assert outcome.state == "succeeded", outcome.detail
    outcome = with_first_foot(outcome, RIGHT)
    return messages.footstep_plan(outcome, STAMP), messages.com_trajectory(outcome, STAMP)


@pytest.mark.parametrize("foot", [LEFT, RIGHT])
def test_start_contact_is_half_the_step_width_inside_the_foot(foot):
    xy = start_contact_xy((2.0, 1.0), 0.5, foot)
    outward = np.array([-np.sin(0.5), np.cos(0.5)]) * (1.0 if foot == LEFT else -1.0)
    np.testing.assert_allclose(np.array([2.0, 1.0]) - np.array(xy), 0.5 * ConversionSettings().step_width_m * outward,
                               atol=1e-12)


def test_replacement_plan_starts_on_the_boundary_feet_without_a_stop(boundary_plan):
    footsteps, com = boundary_plan
    plan = replacement_plan_from_messages(footsteps, com, OTHER_FOOT)
    foot, position = initial_stance_position(footsteps)
    assert foot == "right_foot"
    # The plan's p_0 foot is where the boundary's foot lands (the inverse placement round-trips).
    np.testing.assert_allclose(position[:2], RIGHT_FOOT_XY, atol=1e-9)
    assert [f.foot for f in plan.footsteps[:3]] == ["left_foot", "right_foot", "left_foot"]
    np.testing.assert_allclose(plan.footsteps[0].position_in_world, OTHER_FOOT)
    np.testing.assert_allclose(plan.footsteps[1].position_in_world, position)
    # No initial double support; p_1 lands as long after p_0 as the planner's step 0 takes from
    # its apex to its switch, plus the switch-to-apex time it is shifted by.
    first = footsteps.footsteps[0]
    offset_s = first.end_time_s - first.switch_time_s
    assert plan.footsteps[0].touchdown_time_s == plan.footsteps[1].touchdown_time_s == 0.0
    assert plan.footsteps[2].touchdown_time_s == pytest.approx(offset_s + first.switch_time_s)
    assert plan.com_samples_in_world[0, 0] == pytest.approx(offset_s)
    assert plan.step_count == len(footsteps.footsteps) - 1


def test_a_plan_whose_first_step_ends_at_its_switch_is_refused(boundary_plan):
    footsteps, com = boundary_plan
    footsteps.footsteps[0].end_time_s = footsteps.footsteps[0].switch_time_s
    try:
        with pytest.raises(PlanConversionError, match=r"footsteps\[0\] has end_time_s - switch_time_s = 0.0 s"):
            replacement_plan_from_messages(footsteps, com, OTHER_FOOT)
    finally:
        footsteps.footsteps[0].end_time_s = footsteps.footsteps[1].start_time_s


def test_a_foot_value_that_is_neither_left_nor_right_is_named(boundary_plan):
    footsteps, _ = boundary_plan
    saved = footsteps.footsteps[0].foot
    footsteps.footsteps[0].foot = 7
    try:
        with pytest.raises(PlanConversionError, match=r"foot = 7 is neither LEFT \(0\) nor RIGHT \(1\)"):
            initial_stance_position(footsteps)
    finally:
        footsteps.footsteps[0].foot = saved


def test_a_robot_paced_walk_is_replaced_by_the_same_robot_paced_conversion(boundary_plan):
    footsteps, com = boundary_plan
    height = Environment.from_yaml(WORLD).terrain.height_scalar
    plan = replacement_plan_from_messages(footsteps, com, OTHER_FOOT, terrain_height_m=height, gait=ROBOT_PACED)
    standing = first_plan_from_messages(footsteps, com, ROBOT_PACED, height)
    foot, position = initial_stance_position(footsteps)
    # From the boundary's feet, without a stop: the other foot where it stands, p_0's foot at t = 0.
    assert [f.foot for f in plan.footsteps[:2]] == ["left_foot", foot]
    np.testing.assert_allclose(plan.footsteps[0].position_in_world, OTHER_FOOT)
    np.testing.assert_allclose(plan.footsteps[1].position_in_world, position)
    assert plan.footsteps[0].touchdown_time_s == plan.footsteps[1].touchdown_time_s == 0.0
    # Then the very steps the same plan walked from standing takes, earlier by its initial double support.
    assert plan.step_count == standing.step_count
    for ours, theirs in zip(plan.footsteps[2:], standing.footsteps[2:]):
        assert ours.foot == theirs.foot
        np.testing.assert_array_equal(ours.position_in_world, theirs.position_in_world)
        assert ours.touchdown_time_s == pytest.approx(theirs.touchdown_time_s - INITIAL_DOUBLE_SUPPORT_S)
