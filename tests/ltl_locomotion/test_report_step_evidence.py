"""ltl_report on a real bag (BagWriter, CDR messages) with /controller/step_report and the leg
distance of /sim/diagnostics: the per-step join, the run's end, steps.json and the plots."""

import json

import numpy as np
import pytest
from geometry_msgs.msg import PointStamped
from rclpy.serialization import serialize_message
from std_msgs.msg import Header, String

from ltl_locomotion import report
from ltl_locomotion.bag.bag_writer import BagWriter, BagWriterConfig
from ltl_locomotion.bag.qos_profiles import QosProfile
from ltl_locomotion.config_paths import resolve_environment
from ltl_locomotion_msgs.msg import ControllerDiagnostics, Footstep, FootstepPlan, PlannerStatus, SimDiagnostics
from ltl_planner.environment.environment import Environment
from qp_controller.step_report import StepEvidence, TouchdownRecord, terrain_geometry_from_environment
from qp_controller.step_report_node import step_report_message

T0_NS = 1_800_000_000_000_000_000
TASK = "F red & G !obs"


def _header(time_s: float) -> Header:
    header = Header(frame_id="world")
    header.stamp.sec, header.stamp.nanosec = divmod(int(round(time_s * 1e9)), 1_000_000_000)
    return header


def _step_reports(environment):
    """Three steps along y = 1.5 on test_small's flat ground, the feet 0.1 m either side."""
    evidence = StepEvidence(terrain_geometry_from_environment(environment))
    messages = []
    for index, (time_s, x) in enumerate(((0.9, 0.8), (1.3, 1.1), (1.7, 1.4)), start=1):
        foot = "right_foot" if index % 2 else "left_foot"
        side = -0.1 if foot == "right_foot" else 0.1
        record = TouchdownRecord(
            touchdown_index=index, time_s=time_s, foot=foot, step_index=index + 1, planned_step=True,
            planned_foothold_in_world=np.array([x, 1.5 + side, 0.01]),
            landed_foothold_in_world=np.array([x + 0.02, 1.5 + side, 0.012]),
            stance_foothold_in_world=np.array([x - 0.3, 1.5 - side, 0.01]),
            lift_off_in_world=np.array([x - 0.6, 1.5 + side, 0.01]), dcm_error_in_world=np.array([0.01 * index, 0.0]),
        )
        messages.append(step_report_message(evidence.on_touchdown(record)))
    return messages


def _write_run(path):
    environment_path = resolve_environment("test_small")
    environment = Environment.from_yaml(environment_path)
    plan = FootstepPlan(header=_header(0.0), task=TASK, footsteps=[Footstep(), Footstep(), Footstep()])
    messages = [
        (0.0, "/planner/environment", "std_msgs/msg/String",
         String(data=json.dumps({"name": "test_small", "path": str(environment_path)}))),
        (0.0, "/planner/status", "ltl_locomotion_msgs/msg/PlannerStatus", PlannerStatus(state="succeeded", task=TASK)),
        (0.0, "/plan/footsteps", "ltl_locomotion_msgs/msg/FootstepPlan", plan),
    ]
    for k in range(20):
        time_s = 0.1 * k
        messages.append((time_s, "/sim/com", "geometry_msgs/msg/PointStamped",
                         PointStamped(header=_header(time_s), point=PointStamped().point.__class__(x=0.5 + 0.05 * k,
                                                                                                   y=1.5, z=0.65))))
        messages.append((time_s, "/controller/diagnostics", "ltl_locomotion_msgs/msg/ControllerDiagnostics",
                         ControllerDiagnostics(header=_header(time_s), solver_status="solved",
                                               phase="single_support_left",
                                               step_index=2 + k // 4)))
        # Closest leg distance of the 0.1 s before each report: 60 mm, 40 mm around the second step, 25 mm last.
        distance = {12: 0.04, 13: 0.045, 19: 0.025}.get(k, 0.06)
        messages.append((time_s, "/sim/diagnostics", "ltl_locomotion_msgs/msg/SimDiagnostics",
                         SimDiagnostics(header=_header(time_s), tick=100 * k, fell=k == 19,
                                        detail="non-foot contact: left_shank" if k == 19 else "",
                                        min_leg_terrain_distance_m=distance, closest_leg_link="left_shank",
                                        closest_leg_time_s=time_s - 0.05)))
    for message in _step_reports(environment):
        time_s = message.header.stamp.sec + 1e-9 * message.header.stamp.nanosec
        messages.append((time_s, "/controller/step_report", "ltl_locomotion_msgs/msg/StepReport", message))
    writer = BagWriter(str(path), BagWriterConfig())
    for time_s, topic, type_name, message in sorted(messages, key=lambda item: item[0]):
        if not writer.has_topic(topic):
            writer.add_topic(topic, type_name, [QosProfile()])
        stamp_ns = T0_NS + int(time_s * 1e9)
        writer.write(topic, serialize_message(message), stamp_ns, stamp_ns)
    writer.finish()


@pytest.fixture(scope="module")
def reported(tmp_path_factory):
    folder = tmp_path_factory.mktemp("report")
    bag = folder / "run.mcap"
    _write_run(bag)
    return bag, folder / "out"


def test_each_step_gets_the_closest_leg_distance_of_the_windows_it_overlaps(reported, capsys):
    bag, out = reported
    assert report.main([str(bag), "--out", str(out)]) == 0
    summary = json.loads(capsys.readouterr().out)
    steps = json.loads((out / "steps.json").read_text())
    assert [step["touchdown_index"] for step in steps] == [1, 2, 3]
    # Step 1: (-inf, 0.9] -> windows stamped up to 0.9 + 0.1; step 2: (0.9, 1.3] -> 0.04 at 1.2;
    # step 3: (1.3, 1.7] -> windows 1.4-1.7 (0.06) and 1.3's 0.045 is the previous step's.
    assert [step["leg_terrain_distance_m"] for step in steps] == pytest.approx([0.06, 0.04, 0.06])
    assert steps[1]["foothold_error_horizontal_m"] == pytest.approx(0.02)
    assert steps[0]["landed_edge_distance_m"] == pytest.approx(0.5)
    # Flat ground: nothing above the lower level near the swing; no samples, so no clearance at all.
    assert steps[0]["swing_min_clearance_m"] is None
    evidence = summary["step_evidence"]
    assert evidence["steps_reported"] == 3
    assert evidence["max_dcm_error_m"]["value"] == pytest.approx(0.03)
    assert evidence["max_dcm_error_m"]["touchdown_index"] == 3
    assert evidence["min_leg_terrain_distance_m"]["value"] == pytest.approx(0.025)
    assert evidence["min_leg_terrain_distance_m"]["link"] == "left_shank"
    assert summary["end"]["how"] == "fell"
    assert summary["end"]["detail"] == "non-foot contact: left_shank"
    assert summary["end"]["time_s"] == pytest.approx(1.9)
    assert summary["end"]["com_in_world"][0] == pytest.approx(0.5 + 0.05 * 19)


def test_the_plots_include_the_world_and_the_step_evidence(reported, capsys):
    bag, out = reported
    assert report.main([str(bag), "--out", str(out)]) == 0
    plots = json.loads(capsys.readouterr().out)["plots"]
    names = [plot.rsplit("/", 1)[-1] for plot in plots]
    assert names[:2] == ["top_view.png", "step_evidence.png"]
    # A world under the paths makes the top view far larger than bare curves on white.
    assert (out / "top_view.png").stat().st_size > 40_000
