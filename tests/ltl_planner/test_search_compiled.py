"""The compiled search engine (search/_astar_core.c) against the Python reference engine (astar.py).

Both must expand the same nodes in the same order and return the same plan, bit for bit: the C
core repeats every floating-point operation of the Python engine in the same order.
"""

import math
import textwrap

import numpy as np
import pytest

from ltl_planner.environment import Environment
from ltl_planner.environment.foothold_model import FootholdModel
from ltl_planner.environment.footholds import Contact, check_plan, foothold_map, step_admissible, step_ok
from ltl_planner.exceptions import KeyframeRuleError, PlannerUsageError
from ltl_planner.planner import plan
from ltl_planner.search.compiled import probe_steps, probe_terrain
from ltl_planner.search.lattice import Lattice
from ltl_planner.tasks import load_tasks

SMALL = """
    name: small
    world: {min: [0, 0], max: [6, 4]}
    propositions: [obs, red, yellow]
    start: {position: [0.5, 1.0], heading: 0.0}
    regions:
      - {prop: red, box: {min: [2.2, 1.6], max: [3.0, 2.6]}}
      - {prop: obs, colour: green, polygon: [[2.2, 0.0], [2.9, 0.1], [2.8, 0.8], [2.3, 0.7]]}
      - {prop: yellow, box: {min: [4.4, 2.4], max: [5.6, 3.6]}}
    obstacles:
      - {box: {min: [3.6, 0.0], max: [3.9, 1.8]}, height: 1.0}
"""
# A ramp (no shipped world has one) next to a level and stairs, for the terrain ports.
RAMPED = """
    name: ramped
    world: {min: [0, 0], max: [8, 6]}
    propositions: [red]
    start: {position: [0.5, 0.5], heading: 0.0}
    terrain:
      ground: {height: 0.0, action: gd}
      levels:
        - {name: upper, action: ul, height: 0.3, box: {min: [5.0, 0.0], max: [8.0, 6.0]}}
      ramps:
        - {name: ramp, start: [2.0, 3.0], direction: "+x", length: 3.0, width: 1.5, start_height: 0.0,
           end_height: 0.3, action: st, approach: 0.6}
      stairs:
        - {name: steps, start: [3.8, 1.0], direction: "+x", count: 2, rise: 0.15, run: 0.6, width: 1.0,
           base_height: 0.0, action: st, approach: 0.6}
    regions:
      - {prop: red, box: {min: [6.0, 4.0], max: [7.0, 5.0]}}
    obstacles:
      - {box: {min: [1.0, 4.5], max: [1.5, 5.5]}, height: 1.0}
"""
TASK = "F red & F G yellow & G !obs"
EXACT = Lattice(position_m=1e-6, heading_rad=1e-6)


def _world(tmp_path, text, name):
    path = tmp_path / f"{name}.yaml"
    path.write_text(textwrap.dedent(text))
    return Environment.from_yaml(path)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return _world(tmp_path_factory.mktemp("world"), SMALL, "small")


# Every comparison runs with timeout_s=None: plan()'s default 30 s wall-clock limit is for users, and
# on a busy machine it stopped the Python engine on Table I cases before the compiled one's result.
def assert_same_plan(a, b):
    assert (a.status, a.expanded_nodes, a.generated_nodes, a.reason) == \
           (b.status, b.expanded_nodes, b.generated_nodes, b.reason)
    assert a.cost == b.cost  # exact: same additions in the same order
    assert a.footsteps == b.footsteps
    assert a.automaton_states == b.automaton_states
    assert np.array_equal(a.com, b.com)
    assert [s.cost for s in a.steps] == [s.cost for s in b.steps]
    assert [s.keyframe for s in a.steps] == [s.keyframe for s in b.steps]


@pytest.mark.parametrize("heuristic", ["levelset", "levelset_distance", "product", "nearest", "none"])
@pytest.mark.parametrize("lattice", [EXACT, Lattice()], ids=["exact", "default"])
def test_engines_agree_on_a_small_world(small, heuristic, lattice):
    compiled = plan(small, TASK, heuristic=heuristic, lattice=lattice, timeout_s=None, engine="compiled")
    python = plan(small, TASK, heuristic=heuristic, lattice=lattice, timeout_s=None, engine="python")
    assert compiled.status == "succeeded"
    assert_same_plan(compiled, python)


def test_engines_agree_without_duplicate_detection_with_and_without_a_budget(small):
    kwargs = dict(heuristic="nearest", duplicate_detection=False, timeout_s=None)
    compiled, python = plan(small, TASK, engine="compiled", **kwargs), plan(small, TASK, engine="python", **kwargs)
    assert compiled.status == "succeeded" and compiled.expanded_nodes > 300
    assert_same_plan(compiled, python)
    kwargs["max_expansions"] = 300
    compiled, python = plan(small, TASK, engine="compiled", **kwargs), plan(small, TASK, engine="python", **kwargs)
    assert compiled.status == "timeout" and "node budget of 300 expansions exhausted" in compiled.reason
    assert_same_plan(compiled, python)


@pytest.mark.parametrize("case", [("env1", "scn1", "phi1"), ("env2", "scn2", "phi1"), ("env1", "scn1", "phi2")])
def test_engines_agree_on_table_i_cases(case):
    env_name, scenario, task = case
    env = Environment.from_yaml(f"config/environments/{env_name}.yaml")
    formula = load_tasks()[task]
    compiled = plan(env, formula, scenario=scenario, timeout_s=None, engine="compiled")
    python = plan(env, formula, scenario=scenario, timeout_s=None, engine="python")
    assert compiled.status == "succeeded"
    assert_same_plan(compiled, python)


def test_engines_agree_on_env3_polygons_and_walls_up_to_a_budget():
    # env3 has a polygon region and the maze walls; a budget keeps the Python engine's share short.
    env = Environment.from_yaml("config/environments/env3.yaml")
    formula = load_tasks()["phi2"]
    runs = [plan(env, formula, scenario="scn2", max_expansions=15000, timeout_s=None, engine=e)
            for e in ("compiled", "python")]
    assert runs[0].status == "timeout"
    assert_same_plan(*runs)


def test_should_stop_and_timeout_are_polled_every_128_expansions(small):
    for engine in ("compiled", "python"):
        cancelled = plan(small, TASK, heuristic="none", lattice=EXACT, should_stop=lambda: True, engine=engine)
        assert (cancelled.status, cancelled.expanded_nodes, cancelled.reason) == \
               ("cancelled", 128, "cancelled by the caller")
        late = plan(small, TASK, heuristic="none", lattice=EXACT, timeout_s=0.0, engine=engine)
        assert (late.status, late.expanded_nodes) == ("timeout", 128)


def test_an_error_in_python_code_called_by_the_core_reaches_the_caller(small, tmp_path):
    # No rule for the ground: the template callback raises at the first expansion.
    rules = tmp_path / "partial.yaml"
    rules.write_text(textwrap.dedent("""
        name: partial
        rules:
          - {name: stairs_only, when: "st", keyframe: ["*", "h", "s", "h", "h"]}
    """))
    messages = []
    for engine in ("compiled", "python"):
        with pytest.raises(KeyframeRuleError) as error:
            plan(small, TASK, scenario=str(rules), engine=engine)
        messages.append(str(error.value))
    assert messages[0] == messages[1] and "no keyframe rule" in messages[0].lower()


def test_unknown_engine_is_rejected_with_the_choices(small):
    with pytest.raises(PlannerUsageError, match=r"unknown engine 'fast'; expected one of compiled, python"):
        plan(small, TASK, engine="fast")


@pytest.mark.parametrize("name", ["env1", "env3", "ramped"])
def test_terrain_ports_match_the_environment(tmp_path, name):
    if name == "ramped":
        env = _world(tmp_path, RAMPED, name)
    else:
        env = Environment.from_yaml(f"config/environments/{name}.yaml")
    rng = np.random.default_rng(7)
    lo, hi = np.array(env.bounds.min_xy), np.array(env.bounds.max_xy)
    points = [rng.uniform(lo - 0.2, hi + 0.2, size=(3000, 2))]
    # Right at every piece edge and approach-zone edge, where rounding decides.
    edges = []
    boxes = [lv.box for lv in env.terrain.levels] + [p.footprint for p in (*env.terrain.stairs, *env.terrain.ramps)]
    boxes += [b for s in env.terrain.stairs for b, _ in s.treads()] + [o.box for o in env.obstacles]
    for box in boxes:
        for x in (box.min_xy[0], box.max_xy[0]):
            for d in (-0.6, -0.12, -1e-9, 0.0, 1e-9, 0.12, 0.6):
                edges += [(x + d, y) for y in np.linspace(box.min_xy[1] - 0.7, box.max_xy[1] + 0.7, 9)]
        for y in (box.min_xy[1], box.max_xy[1]):
            for d in (-0.6, -0.12, -1e-9, 0.0, 1e-9, 0.12, 0.6):
                edges += [(x, y + d) for x in np.linspace(box.min_xy[0] - 0.7, box.max_xy[0] + 0.7, 9)]
    points.append(np.array(edges))
    xy = np.vstack(points)
    probes = probe_terrain(env, xy[:, 0], xy[:, 1])
    kinds = set()
    for (x, y), (foot_ok, height, actions) in zip(xy, probes):
        assert foot_ok == env.foot_placement_ok(x, y), (x, y)
        assert height == env.terrain.height_scalar(x, y), (x, y)
        assert actions == env.actions_at(x, y), (x, y)
        kinds.add((foot_ok, actions))
    assert len(kinds) >= 4  # the points really cover several answers


# --- the robot's footholds (ltl_planner/environment/footholds.py) in both engines ---------------------
ROBOT = FootholdModel()


@pytest.mark.parametrize("name", ["env1", "env3", "ramped"])
def test_foothold_port_matches_the_python_model(tmp_path, name):
    # step_ok of random steps near every terrain edge and obstacle: the C port against footholds.py.
    if name == "ramped":
        env = _world(tmp_path, RAMPED, name)
    else:
        env = Environment.from_yaml(f"config/environments/{name}.yaml")
    fm = foothold_map(env, ROBOT)
    rng = np.random.default_rng(3)
    lo, hi = np.array(env.bounds.min_xy), np.array(env.bounds.max_xy)
    rows = []
    for x, y in rng.uniform(lo, hi, size=(4000, 2)):
        heading = float(rng.choice([0.0, 0.3, -0.3, 1.5, -1.5, 3.0, 3.3]))
        a = Contact(float(x), float(y), env.terrain.height_scalar(x, y), heading)
        length = float(rng.choice([0.4, 0.5, 0.6]))
        bx, by = a.x + length * math.cos(heading), a.y + length * math.sin(heading)
        b = Contact(bx, by, env.terrain.height_scalar(bx, by), heading + float(rng.choice([-0.3, 0.0, 0.3])))
        back = Contact(a.x - 0.3 * math.cos(heading), a.y - 0.3 * math.sin(heading), a.z, heading - 0.15)
        rows.append((None if rng.random() < 0.2 else back, a, b))
    python = [step_ok(fm, *row) for row in rows]
    assert probe_steps(env, ROBOT, rows) == python
    assert [step_admissible(env, *row, ROBOT).ok for row in rows[:1500]] == python[:1500]
    assert 0.2 < sum(python) / len(python) < 0.95  # the steps really cover both answers


@pytest.mark.parametrize("heuristic", ["levelset", "none"])
def test_engines_agree_with_the_robot_footholds_on_a_small_world(small, heuristic):
    compiled = plan(small, TASK, heuristic=heuristic, timeout_s=None, engine="compiled", footholds=ROBOT)
    python = plan(small, TASK, heuristic=heuristic, timeout_s=None, engine="python", footholds=ROBOT)
    assert compiled.status == "succeeded"
    assert_same_plan(compiled, python)
    paper = plan(small, TASK, heuristic=heuristic, timeout_s=None, engine="compiled")
    assert paper.expanded_nodes != compiled.expanded_nodes  # the model really changes the search
    assert check_plan(small, compiled.footsteps, ROBOT) == []


def test_engines_agree_with_the_robot_footholds_on_stairs_and_ramps(tmp_path):
    env = _world(tmp_path, RAMPED, "ramped")
    compiled = plan(env, "F red", timeout_s=None, engine="compiled", footholds=ROBOT)
    python = plan(env, "F red", timeout_s=None, engine="python", footholds=ROBOT)
    assert compiled.status == "succeeded"
    assert_same_plan(compiled, python)


@pytest.mark.parametrize("case", [("env1", "phi1", 3000), ("env2", "phi1", 3000), ("env3", "phi2", 2000)])
def test_engines_agree_with_the_robot_footholds_on_shipped_worlds_up_to_a_budget(case):
    env_name, task, budget = case
    env = Environment.from_yaml(f"config/environments/{env_name}.yaml")
    formula = load_tasks()[task]
    runs = [plan(env, formula, max_expansions=budget, timeout_s=None, engine=e, footholds=ROBOT)
            for e in ("compiled", "python")]
    assert runs[0].expanded_nodes == budget
    assert_same_plan(*runs)
