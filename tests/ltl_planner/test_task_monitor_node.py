"""task_monitor's take loop: a batch of messages (take_all groups them by topic; a busy machine makes
batches of several ticks) is read in time order."""

from types import SimpleNamespace

from ltl_planner.task_monitor_node import time_ordered

PLAN, COM, DIAGNOSTICS = "plan", "com", "diagnostics"


def _message(sec: int, nanosec: int, name: str):
    return SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=sec, nanosec=nanosec)), name=name)


def test_a_batch_grouped_by_topic_is_read_by_stamp_and_com_before_the_diagnostics_of_its_tick():
    # As take_all returns them: every /sim/com sample first, then every diagnostics message.
    taken = [(COM, _message(1, 0, "com 1.000")), (COM, _message(1, 10_000_000, "com 1.010")),
             (DIAGNOSTICS, _message(1, 0, "diag 1.000")), (DIAGNOSTICS, _message(1, 5_000_000, "diag 1.005")),
             (DIAGNOSTICS, _message(1, 10_000_000, "diag 1.010")), (PLAN, _message(1, 7_000_000, "plan 1.007"))]
    ordered = [message.name for _, message in time_ordered(taken, (PLAN, COM, DIAGNOSTICS))]
    assert ordered == ["com 1.000", "diag 1.000", "diag 1.005", "plan 1.007", "com 1.010", "diag 1.010"]

