"""planner_node as a real process over DDS: rejections name the problem, then it takes the next task;
a new task preempts a running search, and the node answers while it searches."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import random
import time

from graph_test_processes import TEST_WORLD, TaskClient, launcher, private_domain_id, send_task  # noqa: E402

PLANNER_READY = r"\[planner_node-\d+\] .*waiting for tasks on /task"
FINAL = ("succeeded", "infeasible", "rejected", "failed", "preempted")


@pytest.fixture
def planner_graph(request):
    world, *params = getattr(request, "param", (TEST_WORLD,))
    domain_id = private_domain_id(10 + (0 if world == TEST_WORLD else 1))
    args = ["--env", world, "--nodes", "planner_node"]
    for param in params:
        args += ["--param", param]
    process = launcher(args, domain_id)
    client = None
    try:
        process.wait_for_line(PLANNER_READY, timeout_s=30)
        client = TaskClient(domain_id)
        client.wait_for_planner(timeout_s=60)
        yield process, client, domain_id
    finally:
        if client is not None:
            client.close()
        process.kill_tree()


def test_bad_task_is_rejected_with_its_column_then_a_good_task_succeeds(planner_graph):
    _process, client, _domain_id = planner_graph
    bad = "F red & (G !obs"
    sent = client.send(bad)
    _, status = client.wait_for_state(bad, FINAL, timeout_s=10, after_s=sent)
    assert status.state == "rejected"
    assert "syntax error at column 16" in status.detail
    assert "expected ')'" in status.detail

    unknown = "F blue & F red"
    sent = client.send(unknown)
    _, status = client.wait_for_state(unknown, FINAL, timeout_s=10, after_s=sent)
    assert status.state == "rejected"
    assert "unknown propositions blue" in status.detail
    assert "defines obs, red, yellow" in status.detail

    good = "F red & F G yellow & G !obs"
    sent = client.send(good)
    _, status = client.wait_for_state(good, FINAL, timeout_s=30, after_s=sent)
    assert status.state == "succeeded", status.detail
    assert status.num_steps >= 3
    assert status.cost > 0.0


def test_ltl_send_task_exits_zero_on_success_and_one_on_rejection(planner_graph):
    _process, _client, domain_id = planner_graph
    good = send_task("F red & F G yellow", domain_id)
    assert good.returncode == 0, good.stdout + good.stderr
    assert "succeeded:" in good.stdout
    assert "plan:" in good.stdout
    bad = send_task("F red &", domain_id)
    assert bad.returncode == 1
    assert "rejected: syntax error at column 8" in bad.stdout


def test_empty_and_overlong_tasks_are_rejected_by_name(planner_graph):
    _process, client, _domain_id = planner_graph
    sent = client.send("   ")
    _, status = client.wait_for_state("   ", FINAL, timeout_s=10, after_s=sent)
    assert status.state == "rejected"
    assert "the task is empty" in status.detail
    huge = "F red & " * 20000 + "F yellow"
    sent = client.send(huge)
    _, status = client.wait_for_state(huge[:40] + "...", FINAL, timeout_s=10, after_s=sent)
    assert status.state == "rejected"
    assert f"task is {len(huge)} characters long" in status.detail


# Uniform-cost search of eq. (17) on env3: ~1 s even on the compiled engine (A* with the default
# heuristic plans it in ~0.1 s, too fast to be sure it is still running when the next task comes).
@pytest.mark.parametrize("planner_graph", [("env3", "planner_node.heuristic:=none")], indirect=True)
def test_a_new_task_preempts_a_running_search_and_the_node_stays_responsive(planner_graph):
    _process, client, _domain_id = planner_graph
    slow = "F blue & F red & F G yellow & G !obs"
    sent = client.send(slow)
    client.wait_for_state(slow, ("planning",), timeout_s=10, after_s=sent)
    quick = "F yellow & G !obs"
    sent_quick = client.send(quick)
    received, _ = client.wait_for_state(quick, ("planning",), timeout_s=5, after_s=sent_quick)
    # The executor answered while a search was running: well under the search's seconds.
    assert received - sent_quick < 0.5
    _, preempted = client.wait_for_state(slow, FINAL, timeout_s=10, after_s=sent)
    assert preempted.state == "preempted"
    assert quick in preempted.detail
    _, status = client.wait_for_state(quick, FINAL, timeout_s=60, after_s=sent_quick)
    assert status.state == "succeeded", status.detail


def test_a_burst_of_tasks_gets_exactly_one_final_status_each(planner_graph):
    _process, client, _domain_id = planner_graph
    rng = random.Random(3)
    shapes = ["F red & (G !obs", "&& red", "F purple", "(" * 2000 + "red", "X", "F red & F G yellow & G !obs",
              "\u7ea2 & F", "F red U"]
    # Unique texts (trailing spaces do not change the meaning) so each answer names its task.
    tasks = [rng.choice(shapes) + " " * i for i in range(60)]
    for task in tasks:
        client.send(task)
        time.sleep(0.02)  # 50 tasks/s: most preempt the previous one
    last = tasks[-1]
    client.wait_for_state(last, FINAL, timeout_s=30)
    time.sleep(1.0)
    finals = {}
    for _, status in client.statuses:
        if status.state in FINAL:
            finals.setdefault(status.task, []).append(status.state)
    missing = [(i, task[:20]) for i, task in enumerate(tasks) if task not in finals]
    assert not missing, f"no final status for tasks {missing}; planner log:\n{_process.text()[-3000:]}"
    assert all(len(states) == 1 for states in finals.values()), finals
    assert set(state for states in finals.values() for state in states) <= {"rejected", "preempted", "succeeded"}
