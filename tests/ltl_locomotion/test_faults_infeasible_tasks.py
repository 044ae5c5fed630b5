"""Tasks over known propositions that no plan satisfies are `infeasible`, with the reason.

Over real DDS to a planner_node process on config/environments/test_enclosed.yaml, where the only
red region is inside a closed ring of walls: `F red` is satisfiable only through an obstacle.
"""

import sys
from pathlib import Path

import pytest
import yaml

from ltl_planner.task_solver import TaskSolver

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import REPOSITORY, TaskClient, launcher, private_domain_id  # noqa: E402

FINAL = ("succeeded", "infeasible", "rejected", "failed", "preempted")
PLANNER_READY = r"\[planner_node-\d+\] .*waiting for tasks on /task"
ENCLOSED_WORLD = "test_enclosed"
# How long the test waits for an answer [s wall]: a liveness bound, not a speed goal. The answer
# times are printed, and stated in docs/faults.md; a wall-clock bound here failed a fresh clone's
# suite beside two CPU hogs (a fresh worker's first search waits for its imports).
ANSWER_TIMEOUT_S = 120.0


@pytest.fixture(scope="module")
def enclosed_planner():
    domain_id = private_domain_id(60)
    process = launcher(["--env", ENCLOSED_WORLD, "--nodes", "planner_node"], domain_id)
    client = None
    try:
        process.wait_for_line(PLANNER_READY, timeout_s=ANSWER_TIMEOUT_S)
        client = TaskClient(domain_id)
        client.wait_for_planner(timeout_s=60)
        yield process, client
    finally:
        if client is not None:
            client.close()
        process.kill_tree()


@pytest.mark.parametrize(("task", "reason"), [
    ("F red & G !red", "no trace satisfies the task (its automaton's initial state is a sink)"),
    ("F red", "search space exhausted: no sequence of motion primitives satisfies the task"),
    ("F red & F G yellow & G !obs", "search space exhausted"),
], ids=["unsatisfiable", "only_through_obstacles", "only_through_obstacles_with_more"])
def test_an_unsatisfiable_or_walled_off_task_is_infeasible_with_its_reason(enclosed_planner, task, reason):
    _process, client = enclosed_planner
    sent = client.send(task)
    received, status = client.wait_for_state(task, FINAL, timeout_s=ANSWER_TIMEOUT_S, after_s=sent)
    print(f"\n{task!r}: {status.state} in {(received - sent) * 1e3:.0f} ms ({status.expanded_nodes} nodes expanded)")
    assert status.state == "infeasible", status.detail
    assert reason in status.detail


def test_the_walls_are_the_reason_yellow_is_planned_and_red_is_without_them(enclosed_planner, tmp_path):
    _process, client = enclosed_planner
    sent = client.send("F yellow")
    _, status = client.wait_for_state("F yellow", FINAL, timeout_s=ANSWER_TIMEOUT_S, after_s=sent)
    assert status.state == "succeeded", status.detail
    data = yaml.safe_load((REPOSITORY / "config/environments" / f"{ENCLOSED_WORLD}.yaml").read_text())
    data.pop("obstacles")
    open_world = tmp_path / "open.yaml"
    open_world.write_text(yaml.safe_dump(data))
    outcome = TaskSolver(str(open_world), "scn1", "levelset").solve(1, "F red")
    assert outcome.state == "succeeded", outcome.detail
