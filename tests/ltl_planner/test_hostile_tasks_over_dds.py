"""1,000 hostile /task strings to a real planner_node process over real DDS.

Tasks go one after the other as fast as the planner answers (the next is sent when the previous
one's final status arrives, so none is preempted and every answer is the planner's own verdict).
Checked: the node never dies, every task gets exactly one final status in its class's states with
the class's message text, and the node's resident memory grows by less than RSS_GROWTH_BOUND_MB.
The latency from send to first status (`planning`, or `rejected` for an over-long task) is printed,
not asserted: on a shared machine it measures the load as much as the node (a 1 s bound failed
with the suite beside two CPU hogs); the measured figures are in docs/faults.md.
"""

import collections
import re
import sys
import threading
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ltl_locomotion"))
from graph_test_processes import TEST_WORLD, TaskClient, launcher, private_domain_id  # noqa: E402
from hostile_tasks import EXPECTED, hostile_tasks  # noqa: E402

FINAL = ("succeeded", "infeasible", "rejected", "failed", "preempted")
PLANNER_READY = r"\[planner_node-\d+\] .*waiting for tasks on /task"
# Resident memory growth of the planner node process over the 1,000 tasks [MiB].
RSS_GROWTH_BOUND_MB = 30.0
# The node shows an over-long task by its first 40 characters.
MAX_TASK_CHARS = 65536


def _rss_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    raise AssertionError(f"no VmRSS for pid {pid}")


class _StatusWaiter:
    """Wakes on each new /planner/status of a TaskClient (its callback list is appended to)."""

    def __init__(self, client: TaskClient):
        self.client = client
        self.condition = threading.Condition()
        original = client._on_status

        def on_status(message) -> None:
            original(message)
            with self.condition:
                self.condition.notify_all()

        # The subscription calls the bound method it was created with; route it through us.
        client.status_subscription.callback = on_status

    def wait_for_final(self, start_index: int, timeout_s: float) -> list:
        """Statuses from ``start_index`` on, once one of them is final."""
        deadline = time.monotonic() + timeout_s
        with self.condition:
            while True:
                statuses = self.client.statuses[start_index:]
                if any(message.state in FINAL for _, message in statuses):
                    return statuses
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    seen = [(m.state, m.detail[:60]) for _, m in statuses]
                    raise AssertionError(f"no final status within {timeout_s} s; saw {seen}")
                self.condition.wait(remaining)


@pytest.fixture
def planner_process():
    domain_id = private_domain_id(40)
    process = launcher(["--env", TEST_WORLD, "--nodes", "planner_node"], domain_id)
    client = None
    try:
        pid = int(process.wait_for_line(r"process started with pid \[(\d+)\]: planner_node", timeout_s=60).group(1))
        process.wait_for_line(PLANNER_READY, timeout_s=30)
        # A reader history for the whole burst: this process publishes and reads under one GIL.
        client = TaskClient(domain_id, status_depth=4000)
        client.wait_for_planner(timeout_s=60)
        yield process, client, pid
    finally:
        if client is not None:
            client.close()
        process.kill_tree()


def test_the_generator_is_deterministic_and_covers_every_class():
    first, second = hostile_tasks(), hostile_tasks()
    assert first == second
    assert len(first) == 1000
    assert len({task.text for task in first}) == 1000
    assert {task.kind for task in first} == set(EXPECTED)
    assert max(len(task.text) for task in first) >= 1 << 20
    assert any(task.text.count("(") >= 10_000 for task in first)


def test_a_thousand_hostile_tasks_each_get_one_named_answer_and_the_node_stays_up(planner_process):
    process, client, pid = planner_process
    waiter = _StatusWaiter(client)
    tasks = hostile_tasks()
    rss_before_mb = _rss_mb(pid)
    rss_peak_mb = rss_before_mb
    first_status_latencies_s = []
    answers = []
    started = time.monotonic()
    for task in tasks:
        index = len(client.statuses)
        sent = client.send(task.text)
        statuses = waiter.wait_for_final(index, timeout_s=30)
        first_status_latencies_s.append(statuses[0][0] - sent)
        finals = [message for _, message in statuses if message.state in FINAL]
        answers.append((task, statuses, finals))
        if len(answers) % 100 == 0:
            rss_peak_mb = max(rss_peak_mb, _rss_mb(pid))
    elapsed_s = time.monotonic() - started
    time.sleep(0.5)  # a duplicate final status would arrive by now
    rss_after_mb = _rss_mb(pid)
    assert process.process.poll() is None, process.text()[-3000:]
    assert "Traceback" not in process.text()

    total_statuses = len(client.statuses)
    assert total_statuses == sum(len(statuses) for _, statuses, _ in answers), \
        "a status arrived after its task's final one"
    by_kind = collections.defaultdict(collections.Counter)
    for task, statuses, finals in answers:
        # DDS strings are C strings: a NUL ends the task in transit (rosidl), so the planner sees
        # the text before it.
        received = task.text.split("\x00", 1)[0]
        shown = received if len(received) <= MAX_TASK_CHARS else received[:40] + "..."
        assert len(finals) == 1, (task.kind, [(m.state, m.detail[:60]) for m in finals])
        final = finals[0]
        assert final.task == shown, (task.kind, final.task[:60], shown[:60])
        states, detail = EXPECTED[task.kind]
        assert final.state in states, (task.kind, task.text[:80], final.state, final.detail[:200])
        if not received.strip():
            assert "the task is empty" in final.detail, (task.kind, final.detail[:200])
        elif task.kind == "random_bytes":
            assert ("syntax error at column" in final.detail
                    or "unknown propositions" in final.detail), final.detail[:200]
        elif final.state == "rejected":
            assert detail in final.detail, (task.kind, task.text[:80], final.detail[:300])
        by_kind[task.kind][final.state] += 1
    # Message texts of a sample per class name the problem and where it is.
    samples = {task.kind: final for task, _, (final,) in answers}
    megabyte_task = next(task for task in tasks if len(task.text) == 1 << 20)
    assert "fix: send an LTL formula" in samples["empty"].detail
    assert f"task is {1 << 20} characters long" in next(
        final.detail for task, _, (final,) in answers if task is megabyte_task)
    assert "raise max_task_chars" in samples["megabyte"].detail
    assert "^" in samples["dangling_operator"].detail or "expected" in samples["dangling_operator"].detail
    assert "environment 'test_small' defines obs, red, yellow" in samples["unknown_proposition"].detail
    xray = next(final for task, _, (final,) in answers if task.text.startswith("Xray"))
    assert "unknown propositions ray" in xray.detail and "'Xray' reads as X ray" in xray.detail
    fred = next(final for task, _, (final,) in answers if task.text.rstrip() == "F Fred")
    assert fred.state == "succeeded", fred.detail  # Spot syntax: F F red
    rejected = sum(counts["rejected"] for counts in by_kind.values())
    assert rejected >= 900, dict(by_kind)

    worst_latency_s = max(first_status_latencies_s)
    print(f"\n{len(tasks)} tasks in {elapsed_s:.1f} s; states {dict((k, dict(v)) for k, v in by_kind.items())}")
    print(f"first-status latency p50 {sorted(first_status_latencies_s)[500] * 1e3:.1f} ms, "
          f"max {worst_latency_s * 1e3:.1f} ms; RSS {rss_before_mb:.1f} -> peak {rss_peak_mb:.1f} -> "
          f"{rss_after_mb:.1f} MiB")
    assert max(rss_peak_mb, rss_after_mb) - rss_before_mb < RSS_GROWTH_BOUND_MB


# Open-loop burst: the 1,000 tasks at this rate, each preempting the one before [tasks/s].
BURST_RATE_HZ = 100.0


def test_the_thousand_sent_as_a_burst_each_get_exactly_one_final_status(planner_process):
    process, client, pid = planner_process
    tasks = hostile_tasks(seed=8)
    rss_before_mb = _rss_mb(pid)
    period_s = 1.0 / BURST_RATE_HZ
    started = time.monotonic()
    sent_at = []
    for i, task in enumerate(tasks):
        # Paced against the start, so a slow publish does not lower the rate.
        time.sleep(max(0.0, started + i * period_s - time.monotonic()))
        sent_at.append(client.send(task.text))
    sent_s = time.monotonic() - started
    shown = [text if len(text) <= MAX_TASK_CHARS else text[:40] + "..."
             for text in (task.text.split("\x00", 1)[0] for task in tasks)]
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline:
        finals = collections.Counter(m.task for _, m in list(client.statuses) if m.state in FINAL)
        if sum(finals.values()) >= len(tasks):
            break
        time.sleep(0.1)
    time.sleep(1.0)  # a duplicate would arrive by now
    received = list(client.statuses)
    statuses = [message for _, message in received]
    # The probe: send to first status (`planning`, or `rejected` at the node) of each task whose
    # shown text is unique, while the burst runs.
    first_status_s = {}
    for at, message in received:
        first_status_s.setdefault(message.task, at)
    unique = [i for i, text in enumerate(shown) if shown.count(text) == 1]
    burst_latencies_s = sorted(first_status_s[shown[i]] - sent_at[i] for i in unique if shown[i] in first_status_s)
    rss_after_mb = _rss_mb(pid)
    assert process.process.poll() is None, process.text()[-3000:]
    assert "Traceback" not in process.text()
    finals = [message for message in statuses if message.state in FINAL]
    states = collections.Counter(message.state for message in finals)
    print(f"\nburst of {len(tasks)} sent in {sent_s:.1f} s; {len(statuses)} statuses, finals {dict(states)}; "
          f"RSS {rss_before_mb:.1f} -> {rss_after_mb:.1f} MiB; first-status latency p50 "
          f"{burst_latencies_s[len(burst_latencies_s) // 2] * 1e3:.1f} ms, max {burst_latencies_s[-1] * 1e3:.1f} ms "
          f"over {len(burst_latencies_s)} tasks")
    # Exactly one final per task, counted per text (over-long texts share their shown prefix).
    job_ids = [int(n) for n in re.findall(r"task (\d+) (?:planning|rejected)", process.text())]
    print(f"planner saw {len(set(job_ids))} tasks (last job id {max(job_ids, default=0)})")
    expected = collections.Counter(shown)
    got = collections.Counter(message.task for message in finals)
    assert got == expected, {text[:40]: (expected[text], got[text]) for text in expected if expected[text] != got[text]}
    assert set(states) <= {"rejected", "preempted", "infeasible", "succeeded"}, states
    assert rss_after_mb - rss_before_mb < RSS_GROWTH_BOUND_MB
