"""BagWriter + reader: rosbag2 layout, mcap_ros2 decoding of every message family, truncation."""

import os

import pytest
import yaml
from geometry_msgs.msg import PointStamped
from mcap.reader import make_reader
from mcap_ros2.reader import read_ros2_messages
from nav_msgs.msg import Odometry, Path
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from visualization_msgs.msg import Marker, MarkerArray

from ltl_locomotion.bag.bag_writer import BagWriter, BagWriterConfig
from ltl_locomotion.bag.exceptions import BagFileError
from ltl_locomotion.bag.qos_profiles import QosProfile
from ltl_locomotion.bag.reader import iter_messages, iter_raw_messages, read_summary
from ltl_locomotion_msgs.msg import ComTrajectory, ControllerDiagnostics, Footstep, FootstepPlan, PlannerStatus

T0_NS = 1_700_000_000_000_000_000


def _messages():
    plan = FootstepPlan(task="F a")
    plan.footsteps = [Footstep(), Footstep()]
    markers = MarkerArray(markers=[Marker(ns="regions", id=3)])
    return {
        "/joint_states": ("sensor_msgs/msg/JointState", JointState(name=["hip"], position=[0.25])),
        "/planner/status": ("ltl_locomotion_msgs/msg/PlannerStatus", PlannerStatus(state="succeeded", num_steps=7)),
        "/plan/footsteps": ("ltl_locomotion_msgs/msg/FootstepPlan", plan),
        "/plan/com_trajectory": ("ltl_locomotion_msgs/msg/ComTrajectory", ComTrajectory()),
        "/controller/diagnostics": ("ltl_locomotion_msgs/msg/ControllerDiagnostics",
                                    ControllerDiagnostics(solver_status="solved")),
        "/plan/com_path": ("nav_msgs/msg/Path", Path()),
        "/sim/odom": ("nav_msgs/msg/Odometry", Odometry(child_frame_id="base")),
        "/sim/com": ("geometry_msgs/msg/PointStamped", PointStamped()),
        "/viz/plan": ("visualization_msgs/msg/MarkerArray", markers),
        "/task": ("std_msgs/msg/String", String(data="F a")),
    }


def _write_bag(path, repeats=1, chunk_size_bytes=1024 * 1024, compression="zstd"):
    writer = BagWriter(str(path), BagWriterConfig(chunk_size_bytes=chunk_size_bytes, compression=compression))
    time_ns = T0_NS
    for _ in range(repeats):
        for topic, (type_name, message) in _messages().items():
            if not writer.has_topic(topic):
                writer.add_topic(topic, type_name,
                                 [QosProfile(durability="transient_local" if "status" in topic else "volatile")])
            writer.write(topic, serialize_message(message), time_ns, time_ns - 1000)
            time_ns += 1_000_000
    writer.finish()
    return writer


@pytest.mark.parametrize("compression", ["zstd", "lz4"])
def test_mcap_ros2_decodes_every_topic_with_its_schema(tmp_path, compression):
    path = tmp_path / "all.mcap"
    _write_bag(path, compression=compression)
    decoded = {item.channel.topic: item for item in read_ros2_messages(str(path))}
    assert set(decoded) == set(_messages())
    for topic, (type_name, _) in _messages().items():
        assert decoded[topic].schema.name == type_name
        assert decoded[topic].schema.encoding == "ros2msg"
        assert decoded[topic].channel.message_encoding == "cdr"
        assert decoded[topic].channel.metadata["topic_type_hash"].startswith("RIHS01_")
    assert decoded["/planner/status"].ros_msg.num_steps == 7
    assert len(decoded["/plan/footsteps"].ros_msg.footsteps) == 2
    assert decoded["/viz/plan"].ros_msg.markers[0].ns == "regions"
    assert decoded["/joint_states"].ros_msg.position == [0.25]


def test_file_has_ros2_profile_chunks_and_rosbag2_metadata(tmp_path):
    path = tmp_path / "meta.mcap"
    _write_bag(path, repeats=3)
    with open(path, "rb") as handle:
        reader = make_reader(handle)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert summary.chunk_indexes and summary.chunk_indexes[0].compression == "zstd"
        (metadata,) = [m for m in reader.iter_metadata() if m.name == "rosbag2"]
    info = yaml.safe_load(metadata.metadata["serialized_metadata"])["rosbag2_bagfile_information"]
    assert (info["version"], info["storage_identifier"], info["message_count"]) == (9, "mcap", 30)
    status = [t for t in info["topics_with_message_count"] if t["topic_metadata"]["name"] == "/planner/status"][0]
    assert status["message_count"] == 3
    assert status["topic_metadata"]["offered_qos_profiles"][0]["durability"] == "transient_local"
    assert info["relative_file_paths"] == ["meta.mcap"]


def test_iter_messages_yields_decoded_tuples_for_chosen_topics(tmp_path):
    path = tmp_path / "pick.mcap"
    _write_bag(path, repeats=2)
    items = list(iter_messages(str(path), topics=["/task", "/planner/status"]))
    assert [(topic, type_name) for topic, type_name, _, _ in items] == [
        ("/planner/status", "ltl_locomotion_msgs/msg/PlannerStatus"),
        ("/task", "std_msgs/msg/String"),
    ] * 2
    assert items[1][3].data == "F a"
    assert items[0][2] == T0_NS + 1_000_000


def test_truncated_bag_yields_its_complete_chunks(tmp_path):
    path = tmp_path / "cut.mcap"
    # Small chunks so the file has many; then cut it in the middle of one.
    _write_bag(path, repeats=50, chunk_size_bytes=2048)
    full = list(iter_raw_messages(str(path)))
    data = path.read_bytes()
    cut = tmp_path / "cut_half.mcap"
    cut.write_bytes(data[: len(data) // 2 + 7])
    partial = list(iter_raw_messages(str(cut)))
    assert 0 < len(partial) < len(full)
    assert [m.sequence for m in partial] == [m.sequence for m in full[: len(partial)]]
    summary = read_summary(str(cut))
    assert summary.complete is False and summary.message_count == len(partial)
    assert read_summary(str(path)).complete is True


def test_not_an_mcap_error_names_path_and_fix(tmp_path):
    path = tmp_path / "notes.txt"
    path.write_text("hello")
    with pytest.raises(BagFileError, match=r"notes.txt': is not an MCAP file .*record it with ltl_record"):
        list(iter_messages(str(path)))
    with pytest.raises(BagFileError, match=r"missing.mcap': no such file"):
        list(iter_messages(os.path.join(str(tmp_path), "missing.mcap")))
