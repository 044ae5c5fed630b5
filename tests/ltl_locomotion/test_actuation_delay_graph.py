"""``ltl_launch --actuation-delay-ticks 1`` through the real graph: tick k is stepped with the command
stamped k - 1 (ticks 0 and 1 with tick 0's), as the lockstep core says, the controller (compensating the
delay) keeps the robot up, and nothing is missed or lost.

Read from the bag: /sim/state of tick t carries the torques applied on the step that led to it (tick
t - 1), which must be /controller/effort of tick max(t - 2, 0).
"""

import sys
from pathlib import Path

import pytest

from ltl_locomotion.bag.reader import iter_messages

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import TEST_WORLD, launcher, private_domain_id  # noqa: E402

TASK = "F red & F G yellow & G !obs"
TICKS = 1500


def _tick(message) -> int:
    stamp = message.header.stamp
    return round((stamp.sec * 1_000_000_000 + stamp.nanosec) / 1_000_000)


@pytest.mark.timeout(600)
def test_a_one_tick_delay_applies_each_command_one_tick_later(tmp_path):
    bag = tmp_path / "delayed.mcap"
    process = launcher(["--env", TEST_WORLD, "--task", TASK, "--record", str(bag),
                        "--actuation-delay-ticks", "1", "--param", f"sim_node.max_ticks:={TICKS}"],
                       private_domain_id(310))
    try:
        process.wait(timeout_s=500)
    finally:
        process.kill_tree()
    text = process.text()
    states, efforts, missed, fell = {}, {}, 0, False
    for topic, _type, _log_time, message in iter_messages(str(bag), topics=["/sim/state", "/controller/effort",
                                                                            "/sim/diagnostics"]):
        if topic == "/sim/state":
            states[_tick(message)] = dict(zip(message.joint_names, message.joint_efforts_nm))
        elif topic == "/controller/effort":
            efforts[_tick(message)] = dict(zip(message.name, message.effort))
        else:
            missed = max(missed, message.missed_commands)
            fell = fell or message.fell
    assert "sim_node]: reached max_ticks" in text or "sim_node exited with exit code 0" in text, text[-3000:]
    assert sorted(states) == list(range(TICKS + 1)), (min(states), max(states), len(states))
    assert missed == 0 and not fell, (missed, fell)
    assert set(efforts) >= set(range(TICKS - 1)), sorted(set(range(TICKS - 1)) - set(efforts))[:10]
    wrong = [t for t in range(1, TICKS + 1) if states[t] != efforts[max(t - 2, 0)]]
    assert not wrong, [(t, states[t], efforts.get(t - 1)) for t in wrong[:3]]
    # Not the undelayed rule: the torques of tick t - 1 are not yet applied at tick t.
    assert sum(states[t] != efforts[t - 1] for t in range(2, TICKS + 1)) > TICKS // 2
    assert ", 0 lost (gaps in the publishers' sequence numbers)" in text, text[-3000:]


@pytest.mark.timeout(600)
def test_a_simulator_delay_the_controller_does_not_compensate_is_named():
    process = launcher(["--env", TEST_WORLD, "--task", TASK, "--param", "sim_node.actuation_delay_ticks:=1",
                        "--param", "sim_node.max_ticks:=300"], private_domain_id(311))
    try:
        process.wait(timeout_s=500)
    finally:
        process.kill_tree()
    text = process.text()
    assert ("sim_node applies each command 1 tick(s) after the state it answers, but this node's "
            "actuation_delay_ticks is 0, so it compensates the wrong delay; fix: give both nodes the same "
            "actuation_delay_ticks (ltl_launch --actuation-delay-ticks sets both)") in text, text[-3000:]
    assert text.count("compensates the wrong delay") == 1
