"""The robot's foothold model (ltl_planner/environment/footholds.py) on hand-made cases."""

import math
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from ltl_planner.environment import Environment
from ltl_planner.environment.foothold_model import (
    LEFT_SIDE,
    RIGHT_SIDE,
    FootholdModel,
    foot_position_in_world,
    foothold_model_from_mapping,
    load_foothold_model,
)
from ltl_planner.environment.footholds import (
    Contact,
    check_plan,
    foothold_admissible,
    lateral_separation_check,
    plan_contacts,
    plan_footholds,
    step_admissible,
    step_contacts,
    swing_path_check,
)
from ltl_planner.environment.planar_distance import segment_box_distance
from ltl_planner.exceptions import FootholdConfigError
from ltl_planner.planner import plan
from ltl_planner.search.compiled import core_available
from ltl_planner.tasks import load_tasks

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ltl_locomotion"))
from graph_test_processes import REPOSITORY, private_domain_id, ros_environment  # noqa: E402

# Stairs up along +x: ground 0, tread 1 (0.15) x in [2, 2.6], tread 2 (0.30) x in [2.6, 3.2], then a
# 0.45 level; the stairs are 1.0 m wide (y in [1.5, 2.5]) with ground beside them; a box obstacle.
STAIRS = """
    name: stairs
    world: {min: [0, 0], max: [6, 4]}
    propositions: [red]
    start: {position: [0.5, 2.0], heading: 0.0}
    terrain:
      ground: {height: 0.0, action: gd}
      levels:
        - {name: upper, action: ul, height: 0.45, box: {min: [3.2, 0.0], max: [6.0, 4.0]}}
      stairs:
        - {name: steps, start: [2.0, 2.0], direction: "+x", count: 2, rise: 0.15, run: 0.6, width: 1.0,
           base_height: 0.0, action: st, approach: 0.6}
    regions:
      - {prop: red, box: {min: [4.0, 1.0], max: [5.0, 2.0]}}
    obstacles:
      - {name: crate, box: {min: [1.0, 0.2], max: [1.4, 0.6]}, height: 0.6}
"""
MODEL = FootholdModel()
# Level changes of 0.1 m or more walked step-to (footholds.step_contacts).
STEP_TO = FootholdModel(step_to_rise_m=0.1)
# Every level change one robot step (step-over-step), the default before step-to stairs.
OVER = FootholdModel(step_to_rise_m=1.0)


@pytest.fixture(scope="module")
def stairs(tmp_path_factory):
    path = tmp_path_factory.mktemp("world") / "stairs.yaml"
    path.write_text(textwrap.dedent(STAIRS))
    return Environment.from_yaml(path)


def test_feet_stand_half_the_step_width_to_their_side_of_the_line_point():
    assert foot_position_in_world((1.0, 2.0), 0.0, LEFT_SIDE) == pytest.approx((1.0, 2.1))
    assert foot_position_in_world((1.0, 2.0), 0.0, "right_foot") == pytest.approx((1.0, 1.9))
    x, y = foot_position_in_world((0.0, 0.0), math.pi / 2, LEFT_SIDE)
    assert (x, y) == pytest.approx((-0.1, 0.0))
    with pytest.raises(ValueError, match="unknown foot side 'middle'"):
        foot_position_in_world((0, 0), 0.0, "middle")


def test_edge_distance_grows_with_the_height_difference():
    assert MODEL.edge_distance_m(0.15) == pytest.approx(0.125)
    assert MODEL.edge_distance_m(0.30) == pytest.approx(0.20)
    assert MODEL.edge_distance_m(0.0) == pytest.approx(MODEL.drop_edge_distance_m)  # never below the level margin


def test_riser_in_front_of_a_foot_needs_the_edge_distance(stairs):
    # Ground foot 0.10 m before the 0.15 m riser at x = 2.0: needs 0.125 m.
    check = foothold_admissible(stairs, (1.9, 2.0), 0.0, MODEL)
    assert not check.ok and check.rule == "edge_distance"
    assert check.distance_m == pytest.approx(0.10) and check.required_m == pytest.approx(0.125)
    assert "0.100 m from the edge of terrain 0.150 m higher" in check.reason
    assert "needs >= 0.125 m" in check.reason
    assert foothold_admissible(stairs, (1.87, 2.0), 0.0, MODEL).ok
    # On tread 1, 0.15 m before tread 2's riser: fine; 0.10 m: not.
    assert foothold_admissible(stairs, (2.45, 2.0), 0.15, MODEL).ok
    assert foothold_admissible(stairs, (2.5, 2.0), 0.15, MODEL).rule == "edge_distance"


def test_step_down_lands_far_enough_from_the_edge_it_stepped_over(stairs):
    # Landing on the ground beside the stairs' side, 0.15 m from tread 2 (0.30 m higher): needs 0.20 m.
    check = foothold_admissible(stairs, (2.9, 1.35), 0.0, MODEL)
    assert not check.ok and check.rule == "edge_distance" and check.required_m == pytest.approx(0.20)
    assert foothold_admissible(stairs, (2.9, 1.29), 0.0, MODEL).ok


def test_side_drop_needs_the_level_margin(stairs):
    # On tread 1, 0.05 m from its side (ground 0.15 m lower).
    check = foothold_admissible(stairs, (2.3, 1.55), 0.15, MODEL)
    assert not check.ok and check.rule == "level_edge"
    assert check.distance_m == pytest.approx(0.05) and check.required_m == pytest.approx(0.08)
    assert "0.050 m from the edge of its level (a drop of 0.150 m)" in check.reason
    assert "needs >= 0.080 m" in check.reason
    assert foothold_admissible(stairs, (2.3, 1.59), 0.15, MODEL).ok


def test_the_distance_to_a_drop_grows_with_its_depth_when_asked(stairs):
    deep = FootholdModel(drop_margin_per_drop=0.4)
    assert deep.drop_distance_m(0.15) == pytest.approx(0.08) and deep.drop_distance_m(0.45) == pytest.approx(0.18)
    # On the upper level 0.10 m from its 0.45 m drop to the ground beside the stairs.
    assert foothold_admissible(stairs, (3.3, 1.0), 0.45, MODEL).ok
    check = foothold_admissible(stairs, (3.3, 1.0), 0.45, deep)
    assert not check.ok and check.rule == "level_edge"
    assert check.distance_m == pytest.approx(0.10) and check.required_m == pytest.approx(0.18)
    assert "0.100 m from the edge of its level (a drop of 0.450 m)" in check.reason
    assert "needs >= 0.180 m (the larger of foot radius + level margin and 0.4 x 0.450)" in check.reason
    assert foothold_admissible(stairs, (3.39, 1.0), 0.45, deep).ok
    # On tread 2, 0.10 m from its side (0.30 m above the ground): 0.12 m needed; a 0.15 m drop keeps 0.08 m.
    check = foothold_admissible(stairs, (2.9, 1.6), 0.30, deep)
    assert not check.ok and check.required_m == pytest.approx(0.12)
    assert foothold_admissible(stairs, (2.3, 1.59), 0.15, deep).ok


def test_a_foot_off_its_contact_level_is_named(stairs):
    check = foothold_admissible(stairs, (2.3, 1.45), 0.15, MODEL)
    assert check.rule == "off_level"
    assert "stands on terrain at 0.000 m, not on its contact's level 0.150 m" in check.reason


def test_obstacle_and_world_edge(stairs):
    check = foothold_admissible(stairs, (1.2, 0.7), 0.0, MODEL)
    assert check.rule == "obstacle" and "0.100 m from obstacle 'crate'" in check.reason
    assert check.required_m == pytest.approx(0.12)
    check = foothold_admissible(stairs, (0.05, 2.0), 0.0, MODEL)
    assert check.rule == "world_edge" and "0.050 m from the world's edge" in check.reason


def test_crossed_step_is_rejected_with_its_lateral_offset():
    # Right stance foot at (0, -0.1); the left foot lands 0.6 m ahead on a line turned 0.3 rad left.
    landing = foot_position_in_world((0.6, 0.0), 0.3, LEFT_SIDE)
    check = lateral_separation_check((0.0, -0.1), landing, 0.3, LEFT_SIDE, MODEL)
    assert not check.ok and check.rule == "crossed"
    assert check.distance_m == pytest.approx(-0.6 * math.sin(0.3) + 0.1 + 0.1 * math.cos(0.3), abs=1e-9)
    assert "in the landing heading's frame; the rule crossed needs >= 0.080 m" in check.reason
    assert lateral_separation_check((0.0, -0.1), (0.3, 0.1), 0.0, LEFT_SIDE, MODEL).ok
    # A truly crossed step: the right foot lands left of the left stance foot.
    check = lateral_separation_check((0.0, 0.1), (0.3, 0.15), 0.0, RIGHT_SIDE, MODEL)
    assert check.rule == "crossed" and check.distance_m == pytest.approx(-0.05)


def test_turning_stair_step_fails_for_one_foot_and_a_straight_one_passes(stairs):
    a = Contact(1.6, 2.0, 0.0, 0.0)
    straight = Contact(2.2, 2.0, 0.15, 0.0)
    assert step_contacts(a, straight, None, OVER) == (straight,)  # a level change is one robot step
    assert step_contacts(a, straight) == (straight, straight)  # ... or walked step-to (the default)
    for model in (OVER, MODEL):
        assert step_admissible(stairs, None, a, straight, model).ok
        turning = Contact(2.2, 2.0, 0.15, 0.3)
        check = step_admissible(stairs, None, a, turning, model)
        assert not check.ok and check.rule == "crossed"


def test_one_level_step_is_split_at_its_midpoint_and_turns_safely(stairs):
    a, b = Contact(0.5, 2.0, 0.0, 0.0), Contact(1.1, 2.0, 0.0, 0.3)
    mid, end = step_contacts(a, b)
    assert (mid.x, mid.y, mid.z, mid.heading) == pytest.approx((0.8, 2.0, 0.0, 0.15))
    assert end == b
    assert step_admissible(stairs, None, a, b, MODEL).ok


def test_swing_path_clears_obstacles(stairs):
    assert segment_box_distance(0.0, 0.0, 2.0, 0.0, 0.5, 0.1, 1.0, 0.5) == pytest.approx(0.1)
    assert segment_box_distance(0.0, 0.0, 2.0, 2.0, 0.5, 0.1, 1.0, 0.5) == 0.0
    check = swing_path_check(stairs, (0.8, 0.7), (1.6, 0.7), MODEL)
    assert check.rule == "swing_obstacle" and check.distance_m == pytest.approx(0.1)
    assert "passes 0.100 m from obstacle 'crate'; the rule swing_obstacle needs >= 0.120 m" in check.reason
    assert swing_path_check(stairs, (0.8, 0.75), (1.6, 0.75), MODEL).ok


def test_plan_footholds_cover_both_feet_at_every_robot_contact(stairs):
    footsteps = [(0.5, 2.0, 0.0, 0.0), (1.0, 2.0, 0.0, 0.0), (1.5, 2.0, 0.0, 0.0)]
    contacts = plan_contacts(footsteps)
    assert len(contacts) == 5
    assert len(plan_footholds(footsteps, MODEL)) == 10
    assert check_plan(stairs, footsteps, MODEL) == []
    bad = footsteps + [(1.9, 2.0, 0.0, 0.0)]
    failures = check_plan(stairs, bad, MODEL)
    assert [f.rule for f in failures] == ["edge_distance"]


def test_model_settings_are_validated_with_file_key_and_fix(tmp_path):
    assert foothold_model_from_mapping({"level_margin_m": 0.1}).level_margin_m == 0.1
    assert foothold_model_from_mapping(None) == FootholdModel()
    with pytest.raises(FootholdConfigError) as error:
        foothold_model_from_mapping({"step_width": 0.2}, "p.yaml")
    assert "p.yaml: key 'footholds.step_width': expected one of step_width_m" in str(error.value)
    with pytest.raises(FootholdConfigError) as error:
        foothold_model_from_mapping({"level_margin_m": "wide"}, "p.yaml")
    assert "key 'footholds.level_margin_m': expected a number of metres in [0, 0.5], got 'wide'" in str(error.value)
    path = tmp_path / "params.yaml"
    path.write_text("node:\n  footholds: {obstacle_clearance_m: 0.15}\n")
    assert load_foothold_model(path, "node.footholds").obstacle_clearance_m == 0.15


@pytest.mark.parametrize("case", [("env1", "phi1"), ("env1", "phi2"), ("env2", "phi1"), ("env3", "phi1")])
def test_every_foothold_of_the_shipped_plans_passes_the_model(case):
    env_name, task = case
    env = Environment.from_yaml(f"config/environments/{env_name}.yaml")
    engine = "compiled" if core_available() else "python"
    result = plan(env, load_tasks()[task], scenario="scn1", footholds=MODEL, timeout_s=120.0, engine=engine)
    assert result.status == "succeeded", result.reason
    assert check_plan(env, result.footsteps, MODEL) == []
    footholds = plan_footholds(result.footsteps, MODEL)
    assert len(footholds) == 2 * len(plan_contacts(result.footsteps))
    for _, side, xy, z, _ in footholds:
        assert foothold_admissible(env, xy, z, MODEL).ok, (side, xy, z)
    # A stair step turning 0.3 rad would cross one foot assignment (0.018 m < 0.08 m): none turns.
    stair_steps = [(a, b) for a, b in zip(result.footsteps[:-1], result.footsteps[1:]) if abs(a[2] - b[2]) > 1e-6]
    assert stair_steps and all(a[3] == b[3] for a, b in stair_steps)
    # Step-to on the stairs: every foothold admissible too, and no swing much longer than the longest
    # planner step (0.6 m), where step-over-step puts each foot two treads on (1.2 m swings that
    # landed short on env2 and env3).
    result = plan(env, load_tasks()[task], scenario="scn1", footholds=STEP_TO, timeout_s=120.0, engine=engine)
    assert result.status == "succeeded", result.reason
    assert check_plan(env, result.footsteps, STEP_TO) == []
    line = plan_contacts(result.footsteps, STEP_TO)
    for i in range(2, len(line)):
        for side in (LEFT_SIDE, RIGHT_SIDE):
            start = foot_position_in_world((line[i - 2].x, line[i - 2].y), line[i - 2].heading, side, STEP_TO)
            end = foot_position_in_world((line[i].x, line[i].y), line[i].heading, side, STEP_TO)
            assert math.dist(start, end) <= 0.65, (i, side)  # 0.6 m and an outer foot's turn


def test_the_start_feet_are_checked(tmp_path):
    path = tmp_path / "edge.yaml"
    path.write_text(textwrap.dedent(STAIRS).replace("position: [0.5, 2.0]", "position: [1.9, 2.0]"))
    env = Environment.from_yaml(path)
    result = plan(env, "F red", footholds=MODEL)
    assert result.status == "infeasible"
    assert result.reason.startswith("the start's feet are not admissible: foothold (1.900, 2.100) is 0.100 m from "
                                    "the edge of terrain 0.150 m higher")
    assert plan(env, "F red").status == "succeeded"  # the paper's contact point may start there


@pytest.mark.parametrize(("parameters", "expected"), [
    ("footholds: {level_margin_m: wide}",
     "key 'planner_node.ros__parameters.footholds.level_margin_m': expected a number, got 'wide'; fix: a number of "
     "metres in [0, 0.5]"),
    ("footholds: {obstacle_clearance_m: 2.0}",
     "key 'planner_node.ros__parameters.footholds.obstacle_clearance_m': expected a number in [0.0, 1.0], got 2.0"),
], ids=["wrong_type", "out_of_range"])
def test_planner_node_refuses_a_bad_foothold_parameter_naming_file_key_and_fix(tmp_path, parameters, expected):
    params = tmp_path / "planner_node.yaml"
    params.write_text(f"planner_node:\n  ros__parameters:\n    {parameters}\n")
    result = subprocess.run([sys.executable, "-m", "ltl_planner.planner_node", "--ros-args",
                             "--params-file", str(params)],
                            env=ros_environment(private_domain_id(53)), cwd=REPOSITORY, capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 2, result.stderr
    assert f"planner_node: cannot start: {params} (or a -p override): {expected}" in result.stderr
    assert "Traceback" not in result.stderr
