"""ltl_record against real publisher processes on real DDS.

Each test runs on its own ROS_DOMAIN_ID so parallel test runs of other parts do not cross-talk.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_ros2.reader import read_ros2_messages

from ltl_locomotion.bag.qos_profiles import parse_offered_qos_profiles
from ltl_locomotion.bag.reader import iter_messages, iter_raw_messages, read_summary

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import private_domain_id, ros_environment  # noqa: E402

PYTHON = sys.executable
N_JOINT_STATES = 3000
RATE_HZ = 1000.0

# A publisher process: /joint_states at 1 kHz (reliable), the project's and common messages
# every 100 ticks, a transient-local status latched before the recorder sees it, and a topic
# that appears only 1 s into the run.
PUBLISHER = r'''
import sys, time, rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from nav_msgs.msg import Path
from geometry_msgs.msg import PointStamped
from visualization_msgs.msg import MarkerArray, Marker
from ltl_locomotion_msgs.msg import PlannerStatus, ControllerDiagnostics, FootstepPlan, Footstep
count, rate_hz, wait_for = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
rclpy.init()
node = rclpy.create_node("bag_test_publisher")
reliable = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
latched = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
status = node.create_publisher(PlannerStatus, "/planner/status", latched)
status.publish(PlannerStatus(state="planning", task="F a"))
joints = node.create_publisher(JointState, "/joint_states", reliable)
periodic = {
    "/controller/diagnostics": (node.create_publisher(ControllerDiagnostics, "/controller/diagnostics", reliable),
                                lambda k: ControllerDiagnostics(solver_status="solved", qp_iterations=k)),
    "/plan/footsteps": (node.create_publisher(FootstepPlan, "/plan/footsteps", reliable),
                        lambda k: FootstepPlan(task="F a", footsteps=[Footstep()])),
    "/plan/com_path": (node.create_publisher(Path, "/plan/com_path", reliable), lambda k: Path()),
    "/sim/com": (node.create_publisher(PointStamped, "/sim/com", reliable), lambda k: PointStamped()),
    "/viz/plan": (node.create_publisher(MarkerArray, "/viz/plan", reliable),
                  lambda k: MarkerArray(markers=[Marker(id=k)])),
}
pubs = [joints] + ([p for p, _ in periodic.values()] if wait_for == "all" else [])
deadline = time.monotonic() + 20.0
while any(p.get_subscription_count() < 1 for p in pubs):
    if time.monotonic() > deadline:
        print("no recorder matched", flush=True); sys.exit(3)
    time.sleep(0.01)
print("matched", flush=True)
late = None
sent = {"/late": 0, **{t: 0 for t in periodic}}
message = JointState(name=[f"j{i}" for i in range(12)], velocity=[0.0] * 12, effort=[0.0] * 12)
start = time.monotonic()
for k in range(count):
    delay = start + k / rate_hz - time.monotonic()
    if delay > 0:
        time.sleep(delay)
    message.header.stamp.sec, message.header.stamp.nanosec = divmod(k * 1_000_000, 1_000_000_000)
    message.position = [float(k)] * 12
    joints.publish(message)
    if k % 100 == 0:
        for topic, (pub, make) in periodic.items():
            pub.publish(make(k)); sent[topic] += 1
    if k == int(rate_hz):
        late = node.create_publisher(String, "/late", latched)
    if late is not None and k % 100 == 0:
        late.publish(String(data=str(k))); sent["/late"] += 1
print("published", time.monotonic() - start, sent, flush=True)
time.sleep(1.0)
'''


def _env(offset):
    # A leased domain per graph: a pid-derived one could be another suite's or a user's.
    return ros_environment(private_domain_id(500 + offset))


def _start_recorder(path, env, *extra):
    return subprocess.Popen(
        [PYTHON, "-m", "ltl_locomotion.bag.record", "--output", str(path), *extra,
         "--ros-args", "-r", "__node:=recorder", "-p", "use_sim_time:=true"],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )


def _start_publisher(env, count, wait_for="all"):
    return subprocess.Popen([PYTHON, "-c", PUBLISHER, str(count), str(RATE_HZ), wait_for], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def _published_counts(output):
    for line in output.splitlines():
        if line.startswith("published"):
            return eval(line.split(" ", 2)[2])  # the dict printed by our own publisher script
    raise AssertionError(f"publisher did not finish:\n{output}")


@pytest.fixture(scope="module")
def recorded_bag(tmp_path_factory):
    path = tmp_path_factory.mktemp("record") / "run.mcap"
    env = _env(0)
    recorder = _start_recorder(path, env)
    publisher = _start_publisher(env, N_JOINT_STATES)
    publisher_output, _ = publisher.communicate(timeout=60)
    recorder.send_signal(signal.SIGINT)
    recorder_output, _ = recorder.communicate(timeout=30)
    assert publisher.returncode == 0, publisher_output
    assert recorder.returncode == 0, recorder_output
    return path, _published_counts(publisher_output), recorder_output


def test_every_1khz_joint_state_is_recorded_in_order(recorded_bag):
    path, _, _ = recorded_bag
    positions = [int(msg.position[0]) for _, _, _, msg in iter_messages(str(path), topics=["/joint_states"])]
    print(f"/joint_states: published {N_JOINT_STATES} at {RATE_HZ:g} Hz, recorded {len(positions)}; "
          f"bag size {os.path.getsize(path)} B")
    assert positions == list(range(N_JOINT_STATES))


def test_every_topic_decodes_with_mcap_ros2_and_counts_match(recorded_bag):
    path, sent, _ = recorded_bag
    by_topic = {}
    for item in read_ros2_messages(str(path)):
        by_topic.setdefault(item.channel.topic, []).append(item)
    for topic, count in sent.items():
        assert len(by_topic.get(topic, [])) == count, topic
    assert by_topic["/planner/status"][0].ros_msg.state == "planning"  # latched before recording
    assert by_topic["/controller/diagnostics"][1].ros_msg.qp_iterations == 100
    assert by_topic["/viz/plan"][0].schema.name == "visualization_msgs/msg/MarkerArray"
    assert by_topic["/plan/footsteps"][0].schema.name == "ltl_locomotion_msgs/msg/FootstepPlan"
    assert [m.ros_msg.data for m in by_topic["/late"]][:2] == ["1000", "1100"]


def test_channels_carry_offered_qos_and_type_hash_and_bag_is_finalised(recorded_bag):
    path, _, _ = recorded_bag
    summary = read_summary(str(path))
    assert summary.complete
    status = summary.topics["/planner/status"]
    (offer,) = parse_offered_qos_profiles("/planner/status", status.offered_qos_profiles)
    # History and depth are not sent in DDS discovery: rmw reports them as unknown/0, as rosbag2 records them.
    assert (offer.reliability, offer.durability) == ("reliable", "transient_local")
    assert summary.topics["/joint_states"].topic_type_hash.startswith("RIHS01_")
    info = summary.rosbag2_metadata["rosbag2_bagfile_information"]
    assert info["message_count"] == summary.message_count
    with open(path, "rb") as handle:
        reader = make_reader(handle)
        assert reader.get_header().profile == "ros2"
        assert reader.get_summary().statistics.message_count == summary.message_count


def test_log_time_is_receive_time_and_publish_time_the_source_stamp(recorded_bag):
    path, _, _ = recorded_bag

    messages = list(iter_raw_messages(str(path), topics=["/joint_states"]))
    span_s = (messages[-1].log_time_ns - messages[0].log_time_ns) / 1e9
    assert 2.5 < span_s < 6.0  # 3000 messages at 1 kHz, received over ~3 s of wall time
    assert all(0 <= m.log_time_ns - m.publish_time_ns < 1_000_000_000 for m in messages)


def test_sigkill_leaves_a_bag_whose_complete_chunks_stream(tmp_path):
    path = tmp_path / "killed.mcap"
    env = _env(1)
    recorder = _start_recorder(path, env, "--topics", "/joint_states", "--flush-period", "0.2", "--chunk-size", "32768")
    publisher = _start_publisher(env, 2000, wait_for="joint_states")
    # Kill the recorder mid-run, once the publisher is ~1 s into its 2 s of messages.
    for line in publisher.stdout:
        if line.startswith("matched"):
            break
    else:
        raise AssertionError("the publisher never matched the recorder")
    time.sleep(1.0)
    recorder.send_signal(signal.SIGKILL)
    recorder.wait(timeout=10)
    publisher.communicate(timeout=60)
    positions = [int(msg.position[0]) for _, _, _, msg in iter_messages(str(path))]
    print(f"SIGKILL after ~1 s: {len(positions)} of 2000 messages readable")
    assert 0 < len(positions) < 2000
    assert positions == list(range(len(positions)))
    assert read_summary(str(path)).complete is False


def test_bad_exclude_regex_is_one_line_and_exit_2(tmp_path):
    result = subprocess.run([PYTHON, "-m", "ltl_locomotion.bag.record", "--output", str(tmp_path / "x.mcap"),
                             "--exclude-topics", "(["], env=_env(2), capture_output=True, text=True, timeout=30)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        "ltl_record: error: --exclude-topics '([': is not a valid regular expression "
        "(unterminated character set at position 1); quote it and fix the pattern"
    ]
