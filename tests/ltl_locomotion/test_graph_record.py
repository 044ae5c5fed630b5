"""The whole graph once, recorded: every topic in the bag, lockstep stamps, --until-done summary, ltl_report.

One short run on test_small (1.5 s of simulation) shared by the tests of this file.
"""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.writer import Writer
from mcap_ros2.decoder import DecoderFactory

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import REPOSITORY, TEST_WORLD, launcher, private_domain_id, ros_environment  # noqa: E402

TASK = "F red & F G yellow & G !obs"
SIM_TIMEOUT_S = 1.5
GRAPH_TOPICS = {
    "/task": "std_msgs/msg/String",
    "/sim/state": "ltl_locomotion_msgs/msg/SimState",
    "/clock": "rosgraph_msgs/msg/Clock",
    "/joint_states": "sensor_msgs/msg/JointState",
    "/sim/odom": "nav_msgs/msg/Odometry",
    "/sim/com": "geometry_msgs/msg/PointStamped",
    "/sim/contacts/left_foot": "geometry_msgs/msg/WrenchStamped",
    "/sim/contacts/right_foot": "geometry_msgs/msg/WrenchStamped",
    "/sim/diagnostics": "ltl_locomotion_msgs/msg/SimDiagnostics",
    "/controller/effort": "sensor_msgs/msg/JointState",
    "/controller/diagnostics": "ltl_locomotion_msgs/msg/ControllerDiagnostics",
    "/planner/status": "ltl_locomotion_msgs/msg/PlannerStatus",
    "/plan/footsteps": "ltl_locomotion_msgs/msg/FootstepPlan",
    "/plan/com_trajectory": "ltl_locomotion_msgs/msg/ComTrajectory",
    "/plan/com_path": "nav_msgs/msg/Path",
    "/viz/environment": "visualization_msgs/msg/MarkerArray",
    "/viz/plan": "visualization_msgs/msg/MarkerArray",
    "/task/progress": "ltl_locomotion_msgs/msg/TaskProgress",
    "/planner/environment": "std_msgs/msg/String",
}

# What sim_node publishes every state_topics_period_ticks (/clock: clock_period_ticks), both 10 by default.
STANDARD_STATE_TOPICS = ("/clock", "/joint_states", "/sim/odom", "/sim/com", "/sim/contacts/left_foot",
                         "/sim/contacts/right_foot")


@pytest.fixture(scope="module")
def recorded_run(tmp_path_factory):
    bag = tmp_path_factory.mktemp("graph") / "run.mcap"
    process = launcher(
        ["--env", TEST_WORLD, "--task", TASK, "--record", str(bag), "--until-done", "--timeout", str(SIM_TIMEOUT_S)],
        private_domain_id(20),
    )
    try:
        code = process.wait(timeout_s=120)
    finally:
        process.kill_tree()
    return code, process.text(), bag


class _Decoded:
    def __init__(self, schema, channel, ros_msg):
        self.schema, self.channel, self.ros_msg = schema, channel, ros_msg


def _messages(bag: Path):
    """Every message of the bag, decoded by mcap_ros2 from the schemas in the bag (no ROS needed)."""

    with bag.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        return [_Decoded(schema, channel, decoded)
                for schema, channel, _message, decoded in reader.iter_decoded_messages()]


def test_until_done_ends_with_a_one_line_summary(recorded_run):
    code, text, _bag = recorded_run
    summaries = [line for line in text.splitlines() if line.startswith("ltl_launch: ")]
    assert len(summaries) == 1, text
    # 1.5 s of simulation cannot finish the 5-step walk: the run ends on the timeout, or on a fall.
    assert code == 1
    assert "TIMEOUT after 1.5 s of simulation" in summaries[0] or "FELL" in summaries[0]
    assert f"task {TASK!r}" in summaries[0]
    assert "planner succeeded" in summaries[0]
    assert "recorder exited with exit code 0" in text


def test_the_bag_decodes_and_has_every_topic_with_its_schema(recorded_run):
    _code, _text, bag = recorded_run
    seen = {}
    for item in _messages(bag):
        seen.setdefault(item.channel.topic, item.schema.name)
    missing = sorted(set(GRAPH_TOPICS) - set(seen))
    assert not missing, f"topics missing from the bag: {missing}"
    for topic, type_name in GRAPH_TOPICS.items():
        assert seen[topic] == type_name, topic


def test_every_command_answers_a_published_tick_in_lockstep(recorded_run):
    _code, _text, bag = recorded_run
    state_stamps, effort_stamps, diagnostics = [], [], []
    applied, commanded = {}, {}
    standard_stamps = {topic: set() for topic in STANDARD_STATE_TOPICS}
    for item in _messages(bag):
        topic, message = item.channel.topic, item.ros_msg
        if topic == "/sim/state":
            state_stamps.append(message.header.stamp.sec * 10**9 + message.header.stamp.nanosec)
            applied[state_stamps[-1]] = dict(zip(message.joint_names, message.joint_efforts_nm))
        elif topic == "/controller/effort":
            effort_stamps.append(message.header.stamp.sec * 10**9 + message.header.stamp.nanosec)
            commanded[effort_stamps[-1]] = dict(zip(message.name, message.effort))
        elif topic == "/sim/diagnostics":
            diagnostics.append(message)
        elif topic in standard_stamps:
            stamp = message.clock if topic == "/clock" else message.header.stamp
            standard_stamps[topic].add(stamp.sec * 10**9 + stamp.nanosec)
    ticks = sorted(set(state_stamps))
    # The standard topics and /clock carry every 10th tick (sim_node's default periods), and only those.
    every_tenth = {stamp for stamp in ticks if stamp % 10_000_000 == 0}
    for topic, stamps in standard_stamps.items():
        assert stamps == every_tenth, (topic, sorted(stamps ^ every_tenth)[:10])
    # Ticks are consecutive 1 ms steps of simulation time (tick 0 may be republished while waiting).
    assert all(b - a == 1_000_000 for a, b in zip(ticks, ticks[1:]))
    assert ticks[-1] >= int(1.0e9)
    assert set(effort_stamps) <= set(ticks)
    assert len(effort_stamps) == len(set(effort_stamps))
    # Every stepped tick had its command, or was held and counted as a miss.
    missed = max(message.missed_commands for message in diagnostics)
    assert len(effort_stamps) + missed >= len(ticks) - 1
    # sim_node's default actuation_delay_ticks (0): tick t's state carries tick t - 1's command.
    held = [t for t in range(1, len(ticks)) if applied[ticks[t]] != commanded.get(ticks[t - 1])]
    assert len(held) <= missed, held[:5]


def test_ltl_report_summarises_the_bag_without_a_graph(recorded_run, tmp_path):
    _code, _text, bag = recorded_run
    completed = subprocess.run(
        [sys.executable, "-m", "ltl_locomotion.report", str(bag), "--out", str(tmp_path), "--env", TEST_WORLD],
        cwd=REPOSITORY, env=ros_environment(private_domain_id(21)), capture_output=True, text=True, timeout=120,
    )
    assert completed.returncode == 0, completed.stderr
    summary = json.loads(completed.stdout)
    assert summary["task"] == TASK
    assert summary["plan_status"] == "succeeded"
    assert summary["steps_planned"] >= 3
    assert summary["task_verdict_on_recorded_com"] in ("pending", "satisfied", "violated")
    assert summary["task_satisfied_on_recorded_com"] is (summary["task_verdict_on_recorded_com"] == "satisfied")
    # /sim/com at 100 Hz (sim_node's state_topics_period_ticks) over > 1 s of simulation.
    assert summary["com_samples"] > 100
    assert 0.0 < summary["real_time_factor"] < 10.0
    assert summary["qp_solve_time"]["p50_ms"] > 0.0
    assert summary["qp_solve_time"]["p50_ms"] <= summary["qp_solve_time"]["p99_ms"]
    for name in ("top_view.png", "tracking_errors.png", "automaton_state.png"):
        path = tmp_path / name
        assert path.is_file() and path.stat().st_size > 5000, name
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_ltl_report_takes_the_environment_from_the_bag_when_no_env_is_given(recorded_run, tmp_path):
    _code, _text, bag = recorded_run
    environments = [message.ros_msg.data for message in _messages(bag)
                    if message.channel.topic == "/planner/environment"]
    assert len(environments) == 1
    assert json.loads(environments[0]) == {
        "name": TEST_WORLD, "path": str(REPOSITORY / "config/environments" / f"{TEST_WORLD}.yaml")}

    def report(*extra):
        completed = subprocess.run(
            [sys.executable, "-m", "ltl_locomotion.report", str(bag), "--out", str(tmp_path), *extra],
            cwd=REPOSITORY, env=ros_environment(private_domain_id(22)), capture_output=True, text=True, timeout=120,
        )
        assert completed.returncode == 0, completed.stderr
        return json.loads(completed.stdout)

    from_bag = report()
    given = report("--env", TEST_WORLD)
    assert from_bag["environment"] == TEST_WORLD and from_bag["environment_source"] == "/planner/environment"
    assert given["environment_source"] == "--env"
    assert from_bag["task_verdict_on_recorded_com"] is not None
    assert from_bag["task_verdict_on_recorded_com"] == given["task_verdict_on_recorded_com"]


def test_ltl_report_names_a_bag_without_a_run(tmp_path):
    empty = tmp_path / "empty.mcap"

    with empty.open("wb") as stream:
        writer = Writer(stream)
        writer.start(profile="ros2")
        writer.finish()
    completed = subprocess.run(
        [sys.executable, "-m", "ltl_locomotion.report", str(empty)], cwd=REPOSITORY,
        capture_output=True, text=True, timeout=60,
    )
    assert completed.returncode == 2
    assert "has no /planner/status or /plan/footsteps message" in completed.stderr
