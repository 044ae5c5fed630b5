"""The turning lower bound of search/turn_bound.py: zero when facing the target, the U-turn it
must see, and never above the turning cost that real plans still pay (admissibility)."""

import math
import textwrap

import pytest

from ltl_planner.automaton import translate
from ltl_planner.environment import Environment
from ltl_planner.planner import R_MATRIX, build_problem, plan
from ltl_planner.search.successors import AutomatonRunner
from ltl_planner.search.turn_bound import TurnBound
from ltl_planner.tasks import load_tasks

WORLD = """
    name: corridor
    world: {min: [0, 0], max: [20, 6]}
    propositions: [a, b]
    start: {position: [5.0, 3.0], heading: 0.0}
    regions:
      - {prop: a, box: {min: [14, 2], max: [15, 4]}}
      - {prop: b, box: {min: [1, 2], max: [2, 4]}}
"""


@pytest.fixture(scope="module")
def corridor(tmp_path_factory):
    path = tmp_path_factory.mktemp("world") / "corridor.yaml"
    path.write_text(textwrap.dedent(WORLD))
    return Environment.from_yaml(path)


def test_facing_the_target_costs_nothing_and_a_u_turn_costs_about_pi(corridor):
    dfa = translate("F (a & F b)")
    bound = TurnBound(corridor, dfa, AutomatonRunner(dfa).table, cost_per_rad=1.0)
    q0 = dfa.initial
    assert bound.value(q0, 5.0, 3.0, 0.0) == 0.0  # a is straight ahead
    assert bound.value(q0, 5.0, 3.0, math.pi) == pytest.approx(math.pi - math.atan2(1.0, 9.0))
    # Facing a, but b lies back behind the start: the path must turn around after a.
    u_turn = bound.chain_value(q0, 5.0, 3.0, 0.0)
    assert 2.5 < u_turn <= math.pi


@pytest.mark.parametrize("task", ["phi1", "phi2"])
def test_bound_never_exceeds_the_turning_a_plan_still_pays(task):
    env = Environment.from_yaml("config/environments/env1.yaml")
    formula = load_tasks()[task]
    problem = build_problem(env, formula, "scn1")
    result = plan(env, formula, scenario="scn1", problem=problem)
    assert result.status == "succeeded"
    paid = [R_MATRIX[0, 0] * s.keyframe.heading_change_rad ** 2 for s in result.steps]
    checked = 0
    for k, (x, y, _, heading) in enumerate(result.footsteps[:-1]):
        remaining = sum(paid[k:])
        q = result.automaton_states[k]
        assert problem.turn.chain_value(q, x, y, heading) <= remaining + 1e-9
        assert problem.turn.value(q, x, y, heading) <= remaining + 1e-9
        checked += problem.turn.chain_value(q, x, y, heading) > 0.0
    assert checked > 0  # the bound is not trivially zero along the plan
