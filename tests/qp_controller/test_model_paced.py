"""The robot-paced conversion with the robot's foothold model (qp_controller.gait.robot_paced.model_paced_plan):
the robot contacts and feet the planner checked, one conversion for standing starts and replacements."""

from pathlib import Path

import numpy as np
import pytest

from ltl_planner.environment.environment import Environment
from ltl_planner.environment.foothold_model import FootholdModel
from ltl_planner.environment.footholds import plan_contacts, plan_footholds
from qp_controller.gait.robot_paced import GUARD_LEVEL_MARGIN_M, RobotFootholds, model_paced_plan

WORLD = Path(__file__).resolve().parents[2] / "config" / "environments" / "test_small.yaml"
# On the ground, 0.5 m steps turning 0.3 rad once, then straight.
POINTS = [(0.8, 1.5, 0.0, 0.0), (1.3, 1.5, 0.0, 0.0), (1.78, 1.65, 0.0, 0.3), (2.26, 1.80, 0.0, 0.3)]


@pytest.fixture(scope="module")
def footholds():
    return RobotFootholds(Environment.from_yaml(WORLD), FootholdModel())


def test_the_robot_walks_the_contacts_and_feet_the_planner_checked(footholds):
    plan = model_paced_plan(POINTS, "left_foot", footholds)
    contacts = plan_contacts(POINTS)
    # Two initial feet beside p_0, then one robot step per robot contact after p_0.
    assert plan.step_count == len(contacts) - 1
    checked = {(round(x, 9), round(y, 9)) for _, _, (x, y), _, _ in plan_footholds(POINTS)}
    for step in plan.footsteps:
        assert (round(step.position_in_world[0], 9), round(step.position_in_world[1], 9)) in checked
        assert step.position_in_world[2] == pytest.approx(0.01)
    durations = np.diff([f.touchdown_time_s for f in plan.footsteps[1:]])
    assert durations == pytest.approx(0.4)
    # The controller's step adaptation tests footholds with the guard model: the planner's rules, but
    # only the foot radius + GUARD_LEVEL_MARGIN_M (0.03 m) from a drop or the world's edge.
    x, y, z = plan.footsteps[3].position_in_world
    assert plan.foothold_admissible(x, y, z - 0.01)
    assert GUARD_LEVEL_MARGIN_M == 0.02
    assert plan.foothold_admissible(4.45, 2.95, 0.0)  # 5 cm from the world's edge
    assert not footholds.admissible(4.45, 2.95, 0.0)  # the planner's model needs 8 cm
    assert not plan.foothold_admissible(4.48, 2.98, 0.0)  # 2 cm


def test_a_replacement_takes_over_from_the_feet_where_they_stand(footholds):
    other = np.array([0.6, 1.62, 0.01])
    standing = model_paced_plan(POINTS, "left_foot", footholds)
    replacing = model_paced_plan(POINTS, "left_foot", footholds, replacing_from=other)
    assert replacing.footsteps[0].position_in_world == pytest.approx(other)
    assert replacing.footsteps[0].touchdown_time_s == replacing.footsteps[1].touchdown_time_s == 0.0
    for ours, theirs in zip(replacing.footsteps[1:], standing.footsteps[1:]):
        np.testing.assert_array_equal(ours.position_in_world, theirs.position_in_world)
        assert ours.touchdown_time_s == pytest.approx(theirs.touchdown_time_s - standing.footsteps[1].touchdown_time_s)


def test_a_foot_the_model_rejects_is_moved_to_the_nearest_one_it_accepts(footholds):
    # p_0 so close to the obs-free world's top edge (y = 3.0) that the left foot (0.1 m further) is off it.
    points = [(1.0, 2.83, 0.0, 0.0), (1.5, 2.83, 0.0, 0.0)]
    plan = model_paced_plan(points, "right_foot", footholds)
    left = next(f for f in plan.footsteps[:2] if f.foot == "left_foot").position_in_world
    assert footholds.admissible(left[0], left[1], 0.0)
    assert left[1] < 2.93
