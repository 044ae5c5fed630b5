"""ltl_launch with real node processes over real DDS: start, clean stop, a dead node named."""

import os
import signal
import sys
import time
from pathlib import Path

import pytest

# Importlib mode puts no test folder on sys.path; the shared helpers sit beside this file.
sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import TEST_WORLD, launcher, private_domain_id, process_running  # noqa: E402

PLANNER_READY = r"\[planner_node-\d+\] .*waiting for tasks on /task"


def test_launcher_starts_the_graph_and_stops_it_cleanly_on_sigint():
    process = launcher(["--env", TEST_WORLD, "--nodes", "planner_node,task_monitor"], private_domain_id(1))
    try:
        process.wait_for_line(PLANNER_READY, timeout_s=30)
        process.process.send_signal(signal.SIGINT)
        code = process.wait(timeout_s=60)
    finally:
        process.kill_tree()
    text = process.text()
    assert code == 130, text
    assert "signal SIGINT received, stopping" in text
    # Both nodes stopped on the SIGINT itself (exit 0), none needed SIGTERM/SIGKILL.
    assert "planner_node exited with exit code 0" in text
    assert "task_monitor exited with exit code 0" in text
    assert "sending SIGTERM" not in text and "sending SIGKILL" not in text


def test_killing_a_node_makes_the_launcher_exit_non_zero_naming_it():
    process = launcher(["--env", TEST_WORLD, "--nodes", "planner_node,task_monitor"], private_domain_id(2))
    try:
        pid = int(process.wait_for_line(r"process started with pid \[(\d+)\]: task_monitor", timeout_s=60).group(1))
        process.wait_for_line(PLANNER_READY, timeout_s=30)
        killed_at = time.monotonic()
        os.kill(pid, signal.SIGKILL)
        # The launcher notices a dead node within 2 s.
        process.wait_for_line(r"required node task_monitor died", timeout_s=2.0)
        detection_s = time.monotonic() - killed_at
        code = process.wait(timeout_s=60)
    finally:
        process.kill_tree()
    text = process.text()
    assert detection_s < 2.0
    assert code != 0, text
    assert "task_monitor died with exit code -9 (SIGKILL)" in text
    # The other node was stopped by the launcher, cleanly.
    assert "planner_node exited with exit code 0" in text


def test_unknown_environment_is_refused_before_any_node_starts():
    process = launcher(["--env", "no_such_world"], private_domain_id(3))
    code = process.wait(timeout_s=60)
    text = process.text()
    assert code == 2
    assert "no file for 'no_such_world'" in text
    assert "process started" not in text


@pytest.mark.parametrize("node_list", ["planner_node,bogus"])
def test_unknown_node_in_nodes_is_named(node_list):
    process = launcher(["--env", TEST_WORLD, "--nodes", node_list], private_domain_id(4))
    code = process.wait(timeout_s=60)
    assert code == 2
    assert "--nodes names ['bogus']" in process.text()


def test_a_controller_that_stops_answering_ends_the_run_as_a_named_failure():
    # 20 held ticks of 20 ms: the simulator gives up after 0.4 s of silence instead of hanging.
    process = launcher(
        ["--env", TEST_WORLD, "--task", "F red & F G yellow & G !obs", "--nodes",
         "planner_node,sim_node,controller_node",
         "--param", "sim_node.command_timeout_s:=0.02", "--param", "sim_node.max_consecutive_missed_commands:=20"],
        private_domain_id(5),
    )
    try:
        pid = int(process.wait_for_line(r"process started with pid \[(\d+)\]: controller_node", timeout_s=60).group(1))
        process.wait_for_line(r"stepping in lockstep at 1 kHz", timeout_s=60)
        os.kill(pid, signal.SIGSTOP)
        code = process.wait(timeout_s=30)
    finally:
        try:
            os.kill(pid, signal.SIGCONT)
        except (ProcessLookupError, UnboundLocalError):
            pass
        process.kill_tree()
    text = process.text()
    assert code == 3, text
    assert "controller sent no command for 20 consecutive ticks (waited 0.02 s each" in text
    assert "required node sim_node exited with exit code 3" in text


def test_nodes_do_not_outlive_a_launcher_killed_with_sigkill():
    process = launcher(["--env", TEST_WORLD, "--nodes", "planner_node,task_monitor"], private_domain_id(6))
    try:
        pids = {name: int(process.wait_for_line(rf"process started with pid \[(\d+)\]: {name}", timeout_s=60).group(1))
                for name in ("planner_node", "task_monitor")}
        # The task monitor may still be importing here on a busy machine; it must go all the same.
        process.wait_for_line(PLANNER_READY, timeout_s=30)
        process.process.kill()
        process.wait(timeout_s=60)
        # A liveness bound, not a timing goal: the nodes go within a second on a quiet machine.
        deadline = time.monotonic() + 30.0
        alive = dict(pids)
        while alive and time.monotonic() < deadline:
            time.sleep(0.1)
            alive = {name: pid for name, pid in pids.items() if process_running(pid)}
    finally:
        process.kill_tree()
    assert not alive, f"nodes {alive} survived their launcher by 30 s; its output:\n{process.text()[-3000:]}"

