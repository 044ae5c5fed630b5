"""The recorder keeps every 1 kHz tick while the machine is busy.

The whole graph on test_small walks and stands for 10 s of simulated time (10,000 lockstep ticks)
with the recorder on, while two CPU-bound hog processes compete for the two cores. Every tick
of every 1 kHz topic (/sim/state, the controller's answers) must be in the bag, and every 10th
tick of the standard state topics and /clock (sim_node's default periods); the recorder's own
loss count (gaps in the publishers' DDS sequence numbers) must be zero.
"""

import subprocess
import sys
from pathlib import Path

import pytest

from ltl_locomotion.bag.reader import iter_messages

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import TEST_WORLD, launcher, private_domain_id  # noqa: E402

TASK = "F red & F G yellow & G !obs"
TICKS = 10_000
SIM_TOPICS = ("/sim/state",)
# Published every 10th tick (sim_node's state_topics_period_ticks and clock_period_ticks).
SIM_PERIODIC_TOPICS = ("/clock", "/joint_states", "/sim/odom", "/sim/com", "/sim/contacts/left_foot",
                       "/sim/contacts/right_foot")
PERIOD_TICKS = 10
CONTROLLER_TOPICS = ("/controller/effort", "/controller/diagnostics")
HOG = "while True: pass"


def _tick_ms(topic: str, message) -> int:
    stamp = message.clock if topic == "/clock" else message.header.stamp
    return round((stamp.sec * 1_000_000_000 + stamp.nanosec) / 1_000_000)


@pytest.fixture(scope="module")
def loaded_run(tmp_path_factory):
    bag = tmp_path_factory.mktemp("loaded") / "run.mcap"
    hogs = [subprocess.Popen([sys.executable, "-c", HOG]) for _ in range(2)]
    try:
        process = launcher(["--env", TEST_WORLD, "--task", TASK, "--record", str(bag),
                            "--param", f"sim_node.max_ticks:={TICKS}"], private_domain_id(300))
        try:
            # The simulator ends the run after TICKS ticks; the launcher then stops the rest.
            process.wait(timeout_s=800)
        finally:
            process.kill_tree()
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
    return process.text(), bag


@pytest.mark.timeout(900)
def test_every_tick_of_every_1khz_topic_is_in_the_bag_under_load(loaded_run):
    text, bag = loaded_run
    ticks = {topic: [] for topic in SIM_TOPICS + SIM_PERIODIC_TOPICS + CONTROLLER_TOPICS}
    missed = 0
    for topic, _type, _log_time, message in iter_messages(str(bag), topics=[*ticks, "/sim/diagnostics"]):
        if topic == "/sim/diagnostics":
            missed = max(missed, message.missed_commands)
        else:
            ticks[topic].append(_tick_ms(topic, message))
    expected = set(range(TICKS + 1))
    for topic in SIM_TOPICS:
        absent = sorted(expected - set(ticks[topic]))
        assert not absent, f"{topic}: {len(absent)} of {TICKS + 1} ticks missing, first {absent[:10]}"
    every_period = set(range(0, TICKS + 1, PERIOD_TICKS))
    for topic in SIM_PERIODIC_TOPICS:
        absent = sorted(every_period - set(ticks[topic]))
        assert not absent, f"{topic}: {len(absent)} of {len(every_period)} ticks missing, first {absent[:10]}"
        assert set(ticks[topic]) <= every_period, topic
    # The controller answers every tick it was not too late for; both of its topics carry each answer.
    assert set(ticks["/controller/effort"]) == set(ticks["/controller/diagnostics"])
    assert len(ticks["/controller/effort"]) + missed >= TICKS, (len(ticks["/controller/effort"]), missed)
    assert "sim_node]: reached max_ticks" in text or "sim_node exited with exit code 0" in text, text[-3000:]
    assert ", 0 lost (gaps in the publishers' sequence numbers)" in text, text[-3000:]
    assert "never reached the bag" not in text
