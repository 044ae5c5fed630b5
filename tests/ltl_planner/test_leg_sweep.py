"""Leg-level rules of the foothold model: step-to stairs and the legs' top-view sweep (leg_obstacle),
on hand-made cases, in both engines (footholds.step_ok and the compiled core's port)."""

import math
import textwrap

import numpy as np
import pytest

from ltl_planner.environment import Environment
from ltl_planner.environment.foothold_model import LEFT_SIDE, RIGHT_SIDE, FootholdModel, foot_position_in_world
from ltl_planner.environment.footholds import (
    Contact,
    foothold_map,
    leg_sweep_check,
    plan_contacts,
    previous_contact,
    step_admissible,
    step_contacts,
    step_ok,
)
from ltl_planner.environment.planar_distance import quad_box_distance
from ltl_planner.planner import plan
from ltl_planner.search.compiled import core_available, probe_steps
from ltl_planner.tasks import load_tasks

SIDES = (LEFT_SIDE, RIGHT_SIDE)

# Flat 6 x 4 m world with a 0.4 x 0.4 m crate and a 0.15 m stair (tread x in [3.0, 3.6]) up to a
# 0.30 m level beyond x = 3.6, 1.6 m wide (y in [2.2, 3.8]).
WORLD = """
    name: legs
    world: {min: [0, 0], max: [6, 4]}
    propositions: [red]
    start: {position: [0.5, 1.0], heading: 0.0}
    terrain:
      ground: {height: 0.0, action: gd}
      levels:
        - {name: upper, action: ul, height: 0.30, box: {min: [3.6, 2.2], max: [6.0, 3.8]}}
      stairs:
        - {name: steps, start: [3.0, 3.0], direction: "+x", count: 1, rise: 0.15, run: 0.6, width: 1.6,
           base_height: 0.0, action: st, approach: 0.6}
    regions:
      - {prop: red, box: {min: [5.0, 0.2], max: [5.8, 1.0]}}
    obstacles:
      - {name: crate, box: {min: [2.0, 1.0], max: [2.4, 1.4]}, height: 0.6}
"""
MODEL = FootholdModel()
STEP_TO = FootholdModel(step_to_rise_m=0.1)
# Every level change one robot step (step-over-step), the default before step-to stairs.
OVER = FootholdModel(step_to_rise_m=1.0)


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    path = tmp_path_factory.mktemp("world") / "legs.yaml"
    path.write_text(textwrap.dedent(WORLD))
    return Environment.from_yaml(path)


def _feet_swing_length(line, i, side):
    a = foot_position_in_world((line[i - 2].x, line[i - 2].y), line[i - 2].heading, side, MODEL)
    b = foot_position_in_world((line[i].x, line[i].y), line[i].heading, side, MODEL)
    return math.dist(a, b)


def test_a_level_change_is_walked_step_to_so_no_swing_skips_a_tread():
    ground, tread = Contact(2.7, 3.0, 0.0, 0.0), Contact(3.3, 3.0, 0.15, 0.0)
    # With step_to_rise_m 1.0 a level change is one robot step (step-over-step); by default (0.1)
    # the 0.15 m stairs are walked step-to.
    assert step_contacts(ground, tread, None, OVER) == (tread,)
    assert previous_contact(ground, tread, OVER) == ground
    assert step_contacts(ground, tread) == step_contacts(ground, tread, None, STEP_TO)
    # Feet together at the start: the stair step is its end twice (one foot up, the other joins).
    assert step_contacts(ground, tread, None, STEP_TO) == (tread, tread)
    # Feet apart (the robot contact before is the midpoint of a flat step): the trailing foot first
    # joins the stance foot at `ground`.
    mid = Contact(2.4, 3.0, 0.0, 0.0)
    assert step_contacts(ground, tread, mid, STEP_TO) == (ground, tread, tread)
    assert previous_contact(ground, tread, STEP_TO) == tread
    # A rise below step_to_rise_m stays step-over-step.
    assert step_contacts(ground, tread, mid, FootholdModel(step_to_rise_m=0.2)) == (tread,)
    footsteps = [(2.1, 3.0, 0.0, 0.0), (2.7, 3.0, 0.0, 0.0), (3.3, 3.0, 0.15, 0.0), (3.9, 3.0, 0.30, 0.0),
                 (4.5, 3.0, 0.30, 0.0)]
    line = plan_contacts(footsteps, STEP_TO)
    assert [round(c.x, 3) for c in line] == [2.1, 2.4, 2.7, 2.7, 3.3, 3.3, 3.9, 3.9, 4.2, 4.5]
    # Each foot steps one planner step (0.6 m) at most; step-over-step swings 2.7 -> 3.9 (1.2 m).
    assert max(_feet_swing_length(line, i, s) for i in range(2, len(line)) for s in SIDES) == pytest.approx(0.6)
    over = plan_contacts(footsteps, OVER)
    assert [round(c.x, 3) for c in over] == [2.1, 2.4, 2.7, 3.3, 3.9, 4.2, 4.5]
    assert max(_feet_swing_length(over, i, s) for i in range(2, len(over)) for s in SIDES) == pytest.approx(1.2)


def test_quad_box_distance_sees_edges_and_a_box_inside():
    square = (0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0)
    assert quad_box_distance(square, 1.2, 0.4, 1.5, 0.6) == pytest.approx(0.2)
    assert quad_box_distance(square, 0.4, 0.4, 0.6, 0.6) == 0.0  # inside, no edge touches it
    assert quad_box_distance(square, -1.0, -1.0, 2.0, 2.0) == 0.0  # the quad inside the box
    assert quad_box_distance(square, 1.3, 1.4, 2.0, 2.0) == pytest.approx(0.5)


def test_a_turn_swings_the_knee_onto_a_crate_the_foot_path_clears(world):
    # The left foot swings from (1.4, 0.9) to (1.9, 0.78): its straight path stays 0.22 m below and
    # 0.1 m left of the crate's corner (2.0, 1.0), but the robot turns 0.6 rad left on the way, so
    # the knee 0.4 m ahead of the landing foot comes within 0.05 m of the crate.
    lift_off = Contact(1.4, 0.8, 0.0, 0.0)
    touchdown = Contact(1.85, 0.69, 0.0, 0.6)
    check = leg_sweep_check(world, lift_off, touchdown, LEFT_SIDE, MODEL)
    assert not check.ok and check.rule == "leg_obstacle" and check.distance_m < 0.05
    assert "the left leg swinging" in check.reason and "obstacle 'crate'" in check.reason
    # Straight on, the same feet keep the knee clear.
    assert leg_sweep_check(world, lift_off, Contact(1.85, 0.69, 0.0, 0.0), LEFT_SIDE, MODEL).ok
    # The rule is the leg's, not the foot's: with no leg reach it passes.
    assert leg_sweep_check(world, lift_off, touchdown, LEFT_SIDE, FootholdModel(leg_ahead_m=0.0, leg_behind_m=0.0)).ok


def test_the_thigh_behind_a_landing_foot_counts(world):
    # Walking away from the crate: the right foot lands 0.12 m past its face; the thigh 0.15 m
    # behind the foot reaches into the crate.
    lift_off = Contact(2.2, 1.53, 0.0, math.pi / 2)
    touchdown = Contact(2.2, 1.61, 0.0, math.pi / 2)
    foot = foot_position_in_world((touchdown.x, touchdown.y), touchdown.heading, RIGHT_SIDE, MODEL)
    assert foot[1] - 1.4 == pytest.approx(0.21)
    check = leg_sweep_check(world, lift_off, touchdown, RIGHT_SIDE, MODEL)
    assert not check.ok and check.rule == "leg_obstacle"
    assert leg_sweep_check(world, lift_off, touchdown, RIGHT_SIDE, FootholdModel(leg_behind_m=0.0)).ok


def test_a_step_whose_leg_sweeps_the_crate_is_inadmissible_in_both_engines(world):
    a, b = Contact(1.2, 0.75, 0.0, 0.3), Contact(1.69, 0.9, 0.0, 0.6)
    check = step_admissible(world, None, a, b, MODEL)
    assert not check.ok and check.rule == "leg_obstacle", check
    assert step_admissible(world, None, a, b, FootholdModel(leg_clearance_m=0.0)).ok
    assert not step_ok(foothold_map(world, MODEL), None, a, b)
    if core_available():
        assert probe_steps(world, MODEL, [(None, a, b)]) == [False]
        assert probe_steps(world, FootholdModel(leg_clearance_m=0.0), [(None, a, b)]) == [True]


@pytest.mark.skipif(not core_available(), reason="the compiled core is not built")
@pytest.mark.parametrize("leg_clearance_m, step_to_rise_m, drop_margin_per_drop",
                         [(0.05, 0.1, 0.0), (0.3, 0.1, 0.0), (0.05, 1.0, 0.0), (0.05, 0.1, 0.6)])
def test_engines_agree_on_step_to_and_leg_sweeps_near_the_crate_and_the_stair(world, leg_clearance_m,
                                                                              step_to_rise_m, drop_margin_per_drop):
    model = FootholdModel(leg_clearance_m=leg_clearance_m, step_to_rise_m=step_to_rise_m,
                          drop_margin_per_drop=drop_margin_per_drop)
    fm = foothold_map(world, model)
    rng = np.random.default_rng(12)
    rows = []
    for x, y in rng.uniform((1.0, 0.3), (4.2, 3.7), size=(3000, 2)):
        heading = float(rng.choice([0.0, 0.3, -0.3, 1.5, -1.5, 3.0]))
        a = Contact(float(x), float(y), world.terrain.height_scalar(x, y), heading)
        length = float(rng.choice([0.4, 0.5, 0.6]))
        bx, by = a.x + length * math.cos(heading), a.y + length * math.sin(heading)
        b = Contact(bx, by, world.terrain.height_scalar(bx, by), heading + float(rng.choice([-0.3, 0.0, 0.3])))
        back = Contact(a.x - 0.3 * math.cos(heading), a.y - 0.3 * math.sin(heading), a.z, heading - 0.15)
        choice = rng.random()
        # None: the start; a itself: the feet together after a level change; back: feet apart.
        rows.append((None if choice < 0.2 else (Contact(*a) if choice < 0.5 else back), a, b))
    python = [step_ok(fm, *row) for row in rows]
    assert probe_steps(world, model, rows) == python
    assert [step_admissible(world, *row, model).ok for row in rows] == python
    # The rows cover both answers, level changes and the leg rule itself.
    assert 0.1 < sum(python) / len(python) < 0.95
    assert any(abs(a.z - b.z) > 1e-6 and ok for (_, a, b), ok in zip(rows, python))
    checks = [step_admissible(world, *row, model) for row in rows]
    assert "leg_obstacle" in {check.rule for check in checks}
    if drop_margin_per_drop > 0.0:
        # The deep-drop distance itself decides some rows (0.30 m drop: 0.18 m, not 0.08 m).
        assert any(check.rule == "level_edge" and check.required_m > model.drop_edge_distance_m for check in checks)


@pytest.mark.skipif(not core_available(), reason="the compiled core is not built")
def test_engines_agree_on_a_step_to_search_of_env2_up_to_a_budget():
    env = Environment.from_yaml("config/environments/env2.yaml")
    runs = [plan(env, load_tasks()["phi1"], max_expansions=3000, engine=e, footholds=STEP_TO)
            for e in ("compiled", "python")]
    assert runs[0].expanded_nodes == runs[1].expanded_nodes == 3000
    assert runs[0].status == runs[1].status
    assert runs[0].footsteps == runs[1].footsteps
