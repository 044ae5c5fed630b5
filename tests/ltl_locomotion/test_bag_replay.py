"""ltl_replay against a real subscriber process on real DDS."""

import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from ltl_locomotion.bag.bag_writer import BagWriter
from ltl_locomotion.bag.qos_profiles import QosProfile
from ltl_locomotion.bag.replay import main as replay_main
from ltl_locomotion_msgs.msg import PlannerStatus

sys.path.insert(0, str(Path(__file__).resolve().parent))
import pty
import termios

from graph_test_processes import private_domain_id, ros_environment  # noqa: E402

PYTHON = sys.executable
T0_NS = 1_700_000_000_000_000_000
N_MESSAGES = 1500
GAP_AT, GAP_NS = 700, 100_000_000  # a 100 ms hole in the 1 kHz stream, to check timing

# Subscriber process: takes raw messages of one topic until it has `count` (or times out) and
# prints, per message, the sha1 of its CDR bytes and its monotonic receive time [ns].
SUBSCRIBER = r'''
import json, sys, time, hashlib, rclpy
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy, DurabilityPolicy
from sensor_msgs.msg import JointState
topic, count, timeout_s = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
rclpy.init()
node = rclpy.create_node("bag_test_subscriber")
qos = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE)
sub = node.create_subscription(JointState, topic, lambda _m: None, qos, raw=True)
wait_set = _rclpy.WaitSet(1, 0, 0, 0, 0, 0, node.context.handle)
received = []
deadline = time.monotonic() + timeout_s
while len(received) < count and time.monotonic() < deadline:
    wait_set.clear_entities(); wait_set.add_subscription(sub.handle); wait_set.wait(50_000_000)
    while True:
        taken = sub.handle.take_message(JointState, True)
        if taken is None:
            break
        received.append((hashlib.sha1(taken[0]).hexdigest(), time.monotonic_ns()))
print(json.dumps(received), flush=True)
'''


def _env(offset):
    # A leased domain per graph: a pid-derived one could be another suite's or a user's.
    return ros_environment(private_domain_id(600 + offset))


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    """A bag as the recorder writes it: 1 kHz /joint_states with a gap, and a latched status."""
    path = tmp_path_factory.mktemp("replay") / "input.mcap"
    writer = BagWriter(str(path))
    writer.add_topic("/planner/status", "ltl_locomotion_msgs/msg/PlannerStatus",
                     [QosProfile(durability="transient_local", depth=1)])
    writer.add_topic("/joint_states", "sensor_msgs/msg/JointState", [QosProfile(depth=100)])
    writer.write("/planner/status", serialize_message(PlannerStatus(state="succeeded")), T0_NS, T0_NS)
    log_times, digests = [], []
    for k in range(N_MESSAGES):
        log_time = T0_NS + 1_000_000 * (k + 1) + (GAP_NS if k >= GAP_AT else 0)
        data = serialize_message(JointState(name=["hip"], position=[float(k)]))
        writer.write("/joint_states", data, log_time, log_time)
        log_times.append(log_time)
        digests.append(hashlib.sha1(data).hexdigest())
    writer.finish()
    return path, log_times, digests


def test_replay_republishes_every_message_in_order_with_its_timing(bag):
    path, log_times, digests = bag
    env = _env(3)
    subscriber = subprocess.Popen([PYTHON, "-c", SUBSCRIBER, "/replayed/joint_states", str(N_MESSAGES), "30"],
                                  env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    replay = subprocess.run(
        [PYTHON, "-m", "ltl_locomotion.bag.replay", str(path), "--wait-for-subscribers", "20",
         "--exclude-topics", "^/planner/", "--remap", "/joint_states:=/replayed/joint_states", "--clock", "100"],
        env=env, capture_output=True, text=True, timeout=60,
    )
    received_json, errors = subscriber.communicate(timeout=60)
    assert replay.returncode == 0, replay.stderr
    assert f"published {N_MESSAGES} messages" in replay.stderr + replay.stdout
    received = json.loads(received_json)
    assert [digest for digest, _ in received] == digests
    # Timing: each message's receive time less its recorded time, against the median of that offset
    # (not the first message's: on a busy machine the first sample alone arrived 6 ms late, which
    # made every other one look 6 ms off). A replay that kept no timing would spread these by the
    # bag's 1.6 s; a late process only adds jitter.
    offsets_ms = [(r - b) / 1e6 for (_, r), b in zip(received, log_times)]
    centre_ms = sorted(offsets_ms)[len(offsets_ms) // 2]
    errors_ms = sorted(abs(offset - centre_ms) for offset in offsets_ms)
    median_ms, worst_ms = errors_ms[len(errors_ms) // 2], errors_ms[-1]
    print(f"replay timing error over {len(errors_ms)} messages: median {median_ms:.3f} ms, max {worst_ms:.3f} ms")
    assert median_ms < 5.0
    # The recorded 0.1 s gap is kept: a replayer waits until a message's time, so it can be late
    # (on a busy machine) but never early.
    gap_s = (received[GAP_AT][1] - received[GAP_AT - 1][1]) / 1e9
    assert gap_s > 0.09


def test_rate_two_plays_twice_as_fast(bag):
    path, _, digests = bag
    env = _env(4)
    subscriber = subprocess.Popen([PYTHON, "-c", SUBSCRIBER, "/joint_states", str(N_MESSAGES), "30"],
                                  env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    replay = subprocess.run([PYTHON, "-m", "ltl_locomotion.bag.replay", str(path), "--rate", "2", "--topics",
                             "/joint_states",
                             "--wait-for-subscribers", "20"], env=env, capture_output=True, text=True, timeout=60)
    received = json.loads(subscriber.communicate(timeout=60)[0])
    assert replay.returncode == 0, replay.stderr
    assert [digest for digest, _ in received] == digests
    span_s = (received[-1][1] - received[0][1]) / 1e9
    assert 0.7 < span_s < 1.2  # 1.6 s of bag time at rate 2


@pytest.mark.parametrize(
    "arguments, message",
    [
        (["{missing}"], "ltl_replay: error: bag '{missing}': no such file; give the path of an .mcap file"),
        (["{text}"], "ltl_replay: error: bag '{text}': is not an MCAP file"),
        (["{bag}", "--exclude-topics", "(["],
         "ltl_replay: error: --exclude-topics '([': is not a valid regular expression"),
        (["{bag}", "--remap", "/a/b"], "ltl_replay: error: --remap '/a/b': must be FROM:=TO with exactly one ':='"),
        (["{bag}", "--topics", "/nope"],
         "ltl_replay: error: --topics '/nope': is not a topic of the bag; choose among /joint_states, /planner/status"),
        (["{bag}", "--rate", "fast"],
         "ltl_replay: error: argument --rate/-r: invalid float value: 'fast'; see 'ltl_replay --help'"),
    ],
)
def test_bad_input_is_one_error_line_and_exit_2(bag, tmp_path, capsys, arguments, message):
    text = tmp_path / "notes.txt"
    text.write_text("not a bag")
    values = {"missing": str(tmp_path / "missing.mcap"), "text": str(text), "bag": str(bag[0])}
    argv = [a.format(**values) for a in arguments]
    try:
        code = replay_main(argv)
    except SystemExit as exit_:  # argparse errors exit from inside parse_args
        code = exit_.code
    lines = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(lines) == 1 and lines[0].startswith(message.format(**values))


def test_keyboard_steps_and_resumes_from_a_terminal_and_restores_it(bag):
    path, _, digests = bag
    env = _env(6)
    master_fd, slave_fd = pty.openpty()
    before = termios.tcgetattr(slave_fd)
    subscriber = subprocess.Popen([PYTHON, "-c", SUBSCRIBER, "/joint_states", str(N_MESSAGES), "30"],
                                  env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    replay = subprocess.Popen(
        [PYTHON, "-m", "ltl_locomotion.bag.replay", str(path), "--topics", "/joint_states", "--start-paused",
         "--wait-for-subscribers", "20"],
        env=env, stdin=slave_fd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )
    try:
        lines = []
        for line in replay.stdout:
            lines.append(line)
            if "keys: space" in line:
                break
        assert any("keys: space" in line for line in lines), lines
        while termios.tcgetattr(slave_fd)[3] & termios.ICANON:  # key mode is set after the banner
            time.sleep(0.01)
        time.sleep(0.5)  # paused: nothing may be published now
        # CLOCK_MONOTONIC is one clock for every process on the machine: the subscriber's receive
        # times can be compared with these key times.
        keys_ns = [time.monotonic_ns()]
        os.write(master_fd, b"\x1b[C")
        time.sleep(0.3)
        keys_ns.append(time.monotonic_ns())
        os.write(master_fd, b"\x1b[C")
        time.sleep(0.3)
        keys_ns.append(time.monotonic_ns())
        os.write(master_fd, b" ")
        output, _ = replay.communicate(timeout=30)
        received = json.loads(subscriber.communicate(timeout=60)[0])
    finally:
        replay.kill()
        subscriber.kill()
    assert replay.returncode == 0, output
    assert output.count("stepped to /joint_states") == 2 and "playing" in output
    assert [digest for digest, _ in received] == digests
    # The two steps came one by one, each after its key, and the stream only after the space:
    # causality holds however late a busy machine delivers them (wall-clock gaps would not).
    assert received[0][1] > keys_ns[0] and received[1][1] > keys_ns[1] and received[2][1] > keys_ns[2], (
        [r[1] for r in received[:3]], keys_ns)
    assert termios.tcgetattr(slave_fd)[3] == before[3]
    os.close(master_fd)
    os.close(slave_fd)
