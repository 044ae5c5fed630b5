"""SIGKILL each node in turn during a recorded run.

The launcher notices within 2 s, stops the rest cleanly, names the dead node and its exit code,
exits non-zero, and the bag written so far is readable: finalised when the recorder survives, its
complete chunks when the recorder itself is the one killed.
"""

import os
import signal
import sys
import time
from pathlib import Path

import pytest

from ltl_locomotion.bag.reader import iter_messages, read_summary

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import TEST_WORLD, launcher, private_domain_id  # noqa: E402

TASK = "F red & F G yellow & G !obs"
NODES = ("planner_node", "sim_node", "controller_node", "task_monitor", "recorder")
DETECTION_BOUND_S = 2.0
# Simulated time is running when this is printed; the kill comes this long after it [s wall].
RUNNING_BEFORE_KILL_S = 1.0


@pytest.mark.parametrize("victim", NODES)
def test_sigkill_of_a_node_during_a_recorded_run_is_named_and_the_bag_stays_readable(tmp_path, victim):
    bag = tmp_path / "run.mcap"
    process = launcher(["--env", TEST_WORLD, "--task", TASK, "--record", str(bag), "--timeout", "30"],
                       private_domain_id(70 + NODES.index(victim)))
    try:
        pids = {name: int(process.wait_for_line(rf"process started with pid \[(\d+)\]: {name}$", timeout_s=60).group(1))
                for name in NODES}
        process.wait_for_line(r"stepping in lockstep at 1 kHz", timeout_s=90)
        time.sleep(RUNNING_BEFORE_KILL_S)
        killed_at = time.monotonic()
        os.kill(pids[victim], signal.SIGKILL)
        process.wait_for_line(rf"required node {victim} died", timeout_s=DETECTION_BOUND_S + 3.0)
        detection_s = time.monotonic() - killed_at
        code = process.wait(timeout_s=30)
    finally:
        process.kill_tree()
    text = process.text()
    print(f"\n{victim}: detected in {detection_s * 1e3:.0f} ms; launcher exit code {code}")
    assert detection_s < DETECTION_BOUND_S, text[-2000:]
    assert code != 0, text[-2000:]
    assert f"required node {victim} died with exit code -9 (SIGKILL)" in text
    survivors = [name for name in NODES if name != victim]
    # The launcher's own lines, joined: a string message is shown whole (pytest shortens a list's repr).
    launcher_lines = "\n".join(line for line in text.splitlines() if "[launch]" in line or "ltl_launch:" in line)
    for name in survivors:
        # Stopped by the launcher's SIGINT, not by SIGTERM/SIGKILL escalation.
        assert any(f"{name} exited with exit code {c}" in line
                   for line in launcher_lines.splitlines() for c in ("0", "130")), (
            f"{name}:\n{launcher_lines}\n{name}'s last lines:\n" + "\n".join(
                [line for line in text.splitlines() if line.startswith(f"[{name}-")][-30:]))
    assert "sending SIGKILL" not in text, launcher_lines

    summary = read_summary(str(bag))
    assert summary.complete == (victim != "recorder"), (victim, summary.complete)
    counts = summary.message_count_by_topic
    # Simulation had been running: its ticks are in the readable part.
    assert counts.get("/clock", 0) > 0 and counts.get("/sim/com", 0) > 0, counts
    assert counts.get("/planner/status", 0) >= 2, counts
    # Every message of the readable part decodes.
    decoded = sum(1 for _ in iter_messages(str(bag), topics=["/sim/com", "/planner/status"]))
    assert decoded == counts["/sim/com"] + counts["/planner/status"]
