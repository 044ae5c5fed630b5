"""The search's exact fast paths agree with the environment's own checks (successor pruning unchanged)."""

import numpy as np
import pytest

from ltl_planner.automaton import translate
from ltl_planner.environment import Environment
from ltl_planner.search.action_grid import ActionGrid
from ltl_planner.search.foot_grid import FootGrid
from ltl_planner.search.heuristic import GridHeuristic
from ltl_planner.search.successors import AutomatonRunner
from ltl_planner.tasks import load_tasks

ENVS = ("env1", "env3")


def _points(env, count, seed):
    rng = np.random.default_rng(seed)
    lo, hi = env.bounds.min_xy, env.bounds.max_xy
    uniform = rng.uniform(lo, hi, size=(count, 2))
    # Points right at piece edges, where the buckets must defer to the exact check.
    edges = []
    for stairs in env.terrain.stairs:
        for box, _ in stairs.treads():
            for x in (box.min_xy[0], box.max_xy[0]):
                edges += [(x + d, y) for d in (-0.05, -1e-9, 0.0, 1e-9, 0.05)
                          for y in np.linspace(box.min_xy[1], box.max_xy[1], 7)]
    return np.vstack([uniform, np.array(edges).reshape(-1, 2)])


@pytest.mark.parametrize("name", ENVS)
def test_action_and_foot_grids_match_the_environment(name):
    env = Environment.from_yaml(f"config/environments/{name}.yaml")
    actions, feet = ActionGrid(env), FootGrid(env)
    known = sum(sum(row) for row in actions.uniform)
    assert known > 0.5 * actions.nx * actions.ny  # the fast path is actually used
    for x, y in _points(env, 4000, 1):
        assert actions.actions_at(x, y) == env.actions_at(x, y), (x, y)
        height = feet.foot_height(x, y)
        if env.foot_placement_ok(x, y):
            assert height == env.terrain.height_scalar(x, y), (x, y)
        else:
            assert height is None, (x, y)


def test_heuristic_lookup_equals_value():
    env = Environment.from_yaml("config/environments/env1.yaml")
    dfa = translate("F blue & F red & F G yellow & G !obs")
    grid = GridHeuristic(env, dfa, AutomatonRunner(dfa).table, 0.2, 0.05)
    rng = np.random.default_rng(2)
    for kind in ("none", "nearest", "levelset_euclidean", "product", "levelset"):
        lookup = grid.lookup(kind)
        for x, y in rng.uniform((-0.5, -0.5), (12.5, 10.5), size=(300, 2)):
            for q in range(dfa.num_states):
                assert lookup(q, x, y) == grid.value(kind, q, x, y)


def test_run_runs_equals_sample_by_sample():
    dfa = translate(load_tasks()["phi1"])
    runner = AutomatonRunner(dfa)
    rng = np.random.default_rng(3)
    for _ in range(300):
        letters = rng.integers(0, 1 << len(dfa.propositions), size=rng.integers(1, 5)).tolist()
        lengths = rng.integers(1, 30, size=len(letters)).tolist()
        masks = np.repeat(letters, lengths)
        assert runner.run_runs(0, letters, lengths) == runner.run(0, masks)
