"""The robot-paced conversion walks a level change step-to (footholds.step_contacts): every foot of
a stair reaches the next tread from the one below it, never two treads on."""

import textwrap

import numpy as np
import pytest

from ltl_planner.environment import Environment
from ltl_planner.environment.foothold_model import FootholdModel
from ltl_planner.environment.footholds import plan_contacts
from qp_controller.gait.robot_paced import STEP_TO_STEP_S, RobotFootholds, model_paced_plan

STAIRS = """
    name: stairs
    world: {min: [0, 0], max: [8, 4]}
    propositions: [red]
    start: {position: [0.5, 2.0], heading: 0.0}
    terrain:
      ground: {height: 0.0, action: gd}
      levels:
        - {name: upper, action: ul, height: 0.30, box: {min: [3.6, 0.5], max: [8.0, 3.5]}}
      stairs:
        - {name: steps, start: [3.0, 2.0], direction: "+x", count: 1, rise: 0.15, run: 0.6, width: 3.0,
           base_height: 0.0, action: st, approach: 0.6}
    regions:
      - {prop: red, box: {min: [6.0, 1.0], max: [7.0, 2.0]}}
"""
# Planner contacts: ground, ground (0.3 m before the riser), tread, upper level, upper level.
POINTS = [(2.1, 2.0, 0.0, 0.0), (2.7, 2.0, 0.0, 0.0), (3.3, 2.0, 0.15, 0.0), (3.9, 2.0, 0.30, 0.0),
          (4.5, 2.0, 0.30, 0.0)]


@pytest.fixture(scope="module")
def footholds(tmp_path_factory):
    path = tmp_path_factory.mktemp("world") / "stairs.yaml"
    path.write_text(textwrap.dedent(STAIRS))
    return RobotFootholds(Environment.from_yaml(path), FootholdModel(step_to_rise_m=0.1))


def test_each_foot_climbs_one_tread_per_swing_in_step_to_time(footholds):
    plan = model_paced_plan(POINTS, "left_foot", footholds)
    steps = plan.footsteps
    assert len(steps) == 1 + len(plan_contacts(POINTS, footholds.model))
    swings = [np.linalg.norm(np.subtract(steps[i].position_in_world, steps[i - 2].position_in_world)[:2])
              for i in range(2, len(steps))]
    assert max(swings) == pytest.approx(0.6)  # step-over-step would swing 2.7 -> 3.9 (1.2 m)
    rises = [steps[i].position_in_world[2] - steps[i - 2].position_in_world[2] for i in range(2, len(steps))]
    assert max(rises) == pytest.approx(0.15)
    durations = [steps[i].touchdown_time_s - steps[i - 1].touchdown_time_s for i in range(2, len(steps))]
    assert durations == pytest.approx([0.4] * len(durations))
    assert STEP_TO_STEP_S == 0.4
    # Both feet stand on the tread, side by side, before either steps on.
    on_tread = [s for s in steps if abs(s.position_in_world[2] - 0.16) < 1e-9]
    assert len(on_tread) == 2 and {s.foot for s in on_tread} == {"left_foot", "right_foot"}
    assert on_tread[0].position_in_world[0] == pytest.approx(on_tread[1].position_in_world[0])


def test_a_slower_stair_step_is_given_to_both_feet_of_the_level_change(footholds):
    plan = model_paced_plan(POINTS, "left_foot", footholds, step_to_step_s=0.5)
    steps = plan.footsteps
    durations = [round(steps[i].touchdown_time_s - steps[i - 1].touchdown_time_s, 9) for i in range(2, len(steps))]
    levels = [round(s.position_in_world[2], 3) for s in steps]
    # Both feet that reach a new level (the stepping one and the one joining it) take 0.5 s.
    for i in range(2, len(steps)):
        changes = levels[i] != levels[i - 1] or levels[i] != levels[i - 2]
        assert durations[i - 2] == (0.5 if changes else 0.4), (i, levels)


def test_stairs_are_walked_step_to_by_default():
    assert FootholdModel().step_to_rise_m == 0.1


def test_with_step_to_rise_m_1_a_level_change_is_one_step_over_step_robot_step(footholds):
    over = RobotFootholds(footholds.environment, FootholdModel(step_to_rise_m=1.0))
    steps = model_paced_plan(POINTS, "left_foot", over).footsteps
    assert len(steps) == 1 + len(plan_contacts(POINTS, over.model))
    swings = [np.linalg.norm(np.subtract(steps[i].position_in_world, steps[i - 2].position_in_world)[:2])
              for i in range(2, len(steps))]
    assert max(swings) == pytest.approx(1.2)
    durations = [round(steps[i].touchdown_time_s - steps[i - 1].touchdown_time_s, 9) for i in range(2, len(steps))]
    assert durations.count(0.45) == 2  # tread and upper level, one robot step each
