"""plan(): optimality against uniform-cost search, plan re-checks, infeasibility, interface errors."""

import textwrap

import numpy as np
import pytest

from ltl_planner.automaton import translate
from ltl_planner.environment import Environment
from ltl_planner.exceptions import PlannerUsageError, UnknownPropositionError
from ltl_planner.planner import plan
from ltl_planner.search.lattice import Lattice
from ltl_planner.tasks import load_tasks

PHI1 = load_tasks()["phi1"]
PHI2 = "F blue & F red & F G yellow & G !obs"
SMALL = """
    name: small
    world: {min: [0, 0], max: [6, 4]}
    propositions: [obs, red, yellow]
    start: {position: [0.5, 1.0], heading: 0.0}
    regions:
      - {prop: red, box: {min: [2.2, 1.6], max: [3.0, 2.6]}}
      - {prop: obs, colour: green, box: {min: [2.2, 0.0], max: [2.8, 0.8]}}
      - {prop: yellow, box: {min: [4.4, 2.4], max: [5.6, 3.6]}}
    obstacles:
      - {box: {min: [3.6, 0.0], max: [3.9, 1.8]}, height: 1.0}
"""
TASK = "F red & F G yellow & G !obs"
EXACT = Lattice(position_m=1e-6, heading_rad=1e-6)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    path = tmp_path_factory.mktemp("world") / "small.yaml"
    path.write_text(textwrap.dedent(SMALL))
    return Environment.from_yaml(path)


def recheck(env, result):
    """Re-run the automaton over the labels of result.com and collision-check CoM and feet."""
    dfa = translate(result.formula)
    q = dfa.initial
    for x, y, z in result.com[:, 1:4]:
        q = dfa.step(q, env.label(x, y, z))
        assert not dfa.is_sink(q)
    assert dfa.is_accepting(q)
    assert not env.in_collision(result.com[:, 1], result.com[:, 2]).any()
    for x, y, z, _ in result.footsteps:
        assert env.foot_placement_ok(x, y) and abs(z - float(env.height_at(x, y))) < 1e-9
    steps = np.array([f[:3] for f in result.footsteps])
    assert np.all(np.abs(np.diff(steps[:, 2])) <= env.robot.max_step_rise_m + 1e-9)
    assert np.all(np.diff(result.com[:, 0]) > 0)
    assert np.array_equal(result.com_automaton_states[-1:], [q])


@pytest.mark.parametrize("heuristic", ["levelset", "levelset_distance", "product", "levelset_euclidean", "nearest"])
def test_astar_cost_equals_uniform_cost_on_an_exact_lattice(small, heuristic):
    uniform = plan(small, TASK, heuristic="none", lattice=EXACT)
    informed = plan(small, TASK, heuristic=heuristic, lattice=EXACT)
    assert uniform.status == informed.status == "succeeded"
    assert informed.cost == pytest.approx(uniform.cost, abs=1e-9)
    assert informed.expanded_nodes <= uniform.expanded_nodes
    recheck(small, informed)


def test_scn2_is_never_costlier_than_scn1(small):
    scn1 = plan(small, TASK, scenario="scn1", lattice=EXACT)
    scn2 = plan(small, TASK, scenario="scn2", lattice=EXACT)
    assert scn2.cost <= scn1.cost + 1e-9
    recheck(small, scn2)


def test_env1_plan_rechecks_and_reports_per_step_data():
    env = Environment.from_yaml("config/environments/env1.yaml")
    result = plan(env, PHI1, scenario="scn1")
    assert result.status == "succeeded"
    recheck(env, result)
    assert len(result.steps) == result.num_steps == len(result.automaton_states) - 1
    assert all(s.start_time_s < s.switch_time_s < s.end_time_s for s in result.steps)
    assert result.com.shape[1] == 7 and result.com_acceleration.shape == (len(result.com), 3)
    assert result.cost == pytest.approx(sum(s.cost for s in result.steps))


def test_phi2_in_env2_is_infeasible_before_any_search():
    # The time target (< 50 ms) is met and printed by `python -m ltl_planner.bench`, not asserted
    # here: a shared 2-core machine makes wall-clock assertions flaky. What makes it fast is that
    # the pre-check decides without expanding a node, and that is what this test pins down.
    env = Environment.from_yaml("config/environments/env2.yaml")
    result = plan(env, PHI2)
    assert result.status == "infeasible" and result.expanded_nodes == 0
    assert "never true here (no region): blue" in result.reason


def test_unknown_proposition_names_it_and_the_known_ones(small):
    with pytest.raises(UnknownPropositionError, match="unknown proposition.*purple.*are: obs, red, yellow"):
        plan(small, "F purple")


def test_cancellation_and_budget(small):
    cancelled = plan(small, TASK, heuristic="none", lattice=EXACT, should_stop=lambda: True)
    assert cancelled.status == "cancelled"
    budget = plan(small, TASK, heuristic="none", lattice=None, duplicate_detection=False, max_expansions=50)
    assert budget.status == "timeout" and "budget of 50" in budget.reason


def test_unknown_heuristic_is_a_usage_error(small):
    with pytest.raises(PlannerUsageError, match="unknown heuristic 'astar'"):
        plan(small, TASK, heuristic="astar")
