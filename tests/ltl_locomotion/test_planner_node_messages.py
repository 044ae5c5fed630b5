"""Message builders of the planner node and the ROS-plan -> WalkingPlan conversion, on a real plan."""

import math
from pathlib import Path

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from visualization_msgs.msg import Marker

from ltl_locomotion_msgs.msg import Footstep
from ltl_planner import messages
from ltl_planner.environment import Environment
from ltl_planner.environment_markers import environment_markers
from ltl_planner.plan_outcome import LEFT, REJECTED, RIGHT, PlanOutcome
from ltl_planner.task_solver import TaskSolver
from qp_controller.gait import conversion
from qp_controller.gait.conversion import ConversionSettings, PlanConversionError, walking_plan_from_messages

WORLD = Path(__file__).resolve().parents[2] / "config" / "environments" / "test_small.yaml"
TASK = "F red & F G yellow & G !obs"
STAMP = Time(sec=12, nanosec=500)


@pytest.fixture(scope="module")
def outcome():
    planned = TaskSolver(str(WORLD), "scn1", "levelset").solve(7, TASK)
    assert planned.state == "succeeded", planned.detail
    return planned


def test_status_carries_the_plan_summary(outcome):
    status = messages.planner_status(outcome, STAMP)
    assert (status.state, status.task, status.num_steps) == ("succeeded", TASK, outcome.num_steps)
    assert status.cost == pytest.approx(outcome.cost)
    assert status.header.stamp == STAMP
    rejected = messages.planner_status(PlanOutcome(1, "F (", REJECTED, "syntax error at column 4"), STAMP)
    assert math.isinf(rejected.cost) and rejected.num_steps == 0


def test_footsteps_and_com_keep_the_plan_in_world(outcome):
    plan = messages.footstep_plan(outcome, STAMP)
    assert plan.header.frame_id == "world"
    assert len(plan.footsteps) == outcome.num_steps + 1
    assert [f.foot for f in plan.footsteps[:4]] == [0, 1, 0, 1]
    assert plan.footsteps[0].position.x == pytest.approx(0.5) and plan.footsteps[0].position.y == pytest.approx(1.5)
    com = messages.com_trajectory(outcome, STAMP)
    assert len(com.samples) == len(outcome.com.time_s)
    assert com.samples[0].time_s == 0.0
    assert all(b.time_s >= a.time_s for a, b in zip(com.samples, com.samples[1:]))
    # The planned trace ends accepting: the last sample's automaton state is the DFA's accepting one.
    assert com.samples[-1].automaton_state != com.samples[0].automaton_state
    path = messages.com_path(outcome, STAMP, stride=10)
    assert len(path.poses) == len(range(0, len(com.samples), 10)) + (1 if (len(com.samples) - 1) % 10 else 0)
    assert path.poses[-1].pose.position.x == pytest.approx(com.samples[-1].position.x)


def test_footstep_messages_name_the_planners_feet_as_footstep_msg_does(outcome):
    plan = messages.footstep_plan(outcome, STAMP)
    assert (Footstep.LEFT, Footstep.RIGHT) == (LEFT, RIGHT)
    assert [step.foot for step in plan.footsteps] == [int(step.foot) for step in outcome.steps]
    assert {step.foot for step in plan.footsteps} == {Footstep.LEFT, Footstep.RIGHT}


def test_the_controllers_conversion_reads_the_feet_as_footstep_msg_names_them():
    # The conversion is a core and reads /plan/footsteps by its fields, with the planner's values.
    assert (conversion.foot_name(Footstep.LEFT), conversion.foot_name(Footstep.RIGHT)) == ("left_foot", "right_foot")


def test_plan_markers_replace_the_previous_plan_and_colour_the_path_by_state(outcome):
    markers = messages.plan_markers(outcome, STAMP).markers
    assert markers[0].action == Marker.DELETEALL
    cubes = [m for m in markers if m.ns == "footsteps"]
    assert len(cubes) == outcome.num_steps + 1
    line = next(m for m in markers if m.ns == "com_path")
    assert line.type == Marker.LINE_STRIP and len(line.points) == len(line.colors) > 10
    colours = {(round(c.r, 2), round(c.g, 2), round(c.b, 2)) for c in line.colors}
    assert len(colours) == len(set(outcome.com.automaton_state.tolist()))


def test_environment_markers_show_terrain_obstacles_and_regions_in_their_colours():
    environment = Environment.from_yaml(WORLD)
    markers = environment_markers(environment, STAMP).markers
    regions = [m for m in markers if m.ns == "regions"]
    labels = [m.text for m in markers if m.ns == "regions_labels"]
    assert len(regions) == 3
    assert sorted(labels) == ["obs", "red", "yellow"]
    red = next(m for m, label in zip(regions, [r.prop for r in environment.regions]) if label == "red")
    assert (red.color.r, red.color.g, red.color.b) == pytest.approx((0.90, 0.15, 0.15))
    assert len([m for m in markers if m.ns == "terrain"]) == len(environment.terrain_boxes())


def test_walking_plan_touches_each_foot_down_at_the_switch_time(outcome):
    footsteps, com = messages.footstep_plan(outcome, STAMP), messages.com_trajectory(outcome, STAMP)
    settings = ConversionSettings(step_width_m=0.2, initial_double_support_s=0.5)
    plan = walking_plan_from_messages(footsteps, com, settings)
    assert plan.step_count == outcome.num_steps
    # footsteps[0] is the other foot beside p_0, footsteps[1] is p_0; each foot half a step width aside.
    assert [f.foot for f in plan.footsteps[:3]] == ["right_foot", "left_foot", "right_foot"]
    assert plan.footsteps[0].position_in_world[1] == pytest.approx(1.4)
    assert plan.footsteps[1].position_in_world[1] == pytest.approx(1.6)
    assert plan.footsteps[1].touchdown_time_s == pytest.approx(0.5)
    for k in range(1, len(footsteps.footsteps)):
        expected = 0.5 + footsteps.footsteps[k - 1].switch_time_s
        assert plan.footsteps[k + 1].touchdown_time_s == pytest.approx(expected)
    assert plan.com_height_m == pytest.approx(0.65, abs=0.05)
    samples = plan.com_samples_in_world
    assert samples[0, 0] == pytest.approx(0.0) and np.all(np.diff(samples[:, 0]) > 0.0)


def test_messages_of_different_tasks_are_not_combined(outcome):
    footsteps, com = messages.footstep_plan(outcome, STAMP), messages.com_trajectory(outcome, STAMP)
    com.task = "F yellow"
    with pytest.raises(PlanConversionError, match="is for task 'F red & F G yellow & G !obs' but"):
        walking_plan_from_messages(footsteps, com)
