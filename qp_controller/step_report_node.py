"""controller_node's per-step evidence: StepReport messages on /controller/step_report
(ltl_locomotion.graph_contract.CONTROLLER_STEP_REPORT), one per touchdown (the ROS side of
qp_controller.step_report).

The node's observations carry no foot positions (the simulator does not send them), so the swing
foot's centre comes from forward kinematics of the measured joints, every SWING_SAMPLE_PERIOD_TICKS
ticks. The closest leg–terrain distance is the simulator's (/sim/diagnostics); ltl_report joins it.
"""

import numpy as np
import pinocchio as pin
from geometry_msgs.msg import Point, Vector3
from std_msgs.msg import Header

from ltl_locomotion.graph_contract import WORLD_FRAME_ID
from ltl_locomotion_msgs.msg import StepReport as StepReportMessage
from qp_controller.exceptions import StateError
from qp_controller.model_terms import state_from_observation
from qp_controller.step_report import StepEvidence, StepReport, swing_foot_of_phase, terrain_geometry_from_environment

# Swing foot sampled every 4 ticks (4 mm apart at 1 m/s, ~100 samples a swing): rebuilding the
# state and its forward kinematics costs ~40 µs under load, ~10 µs a tick on average this way.
SWING_SAMPLE_PERIOD_TICKS = 4


class NodeStepEvidence:
    """StepEvidence fed from a WalkingController and the node's observations."""

    def __init__(self, robot, environment) -> None:
        """``robot``: the controller's qp_controller RobotModel; ``environment``: the ltl_planner
        Environment the node walks in."""
        self._robot = robot
        self._data = robot.model.createData()
        self._evidence = StepEvidence(terrain_geometry_from_environment(environment))
        self._reported = 0
        self._last_landed: str | None = None
        self._ticks = 0

    def after_tick(self, controller, observation, diagnostics) -> list[StepReport]:
        """Record this tick's swing sample; return the StepReport of each touchdown since the last call."""
        if controller.touchdown_count < self._reported:
            self._reported, self._last_landed = 0, None  # a new walk was reset
        reports = []
        for record in controller.touchdown_records_since(self._reported):
            reports.append(self._evidence.on_touchdown(record))
            self._last_landed = record.foot
        self._reported += len(reports)
        self._ticks += 1
        swing = swing_foot_of_phase(diagnostics.phase, self._last_landed)
        if swing is not None and self._ticks % SWING_SAMPLE_PERIOD_TICKS == 0:
            position = self._foot_position(observation, swing)
            if position is not None:
                self._evidence.add_swing_sample(observation.time_s, swing, position)
        return reports

    def _foot_position(self, observation, foot: str):
        try:
            state = state_from_observation(self._robot, observation)
        except StateError:
            return None  # a non-finite state: the controller sends its safe command this tick
        frame = self._robot.foot_frame_ids[foot]
        pin.forwardKinematics(self._robot.model, self._data, state.q)
        pin.updateFramePlacement(self._robot.model, self._data, frame)
        return np.array(self._data.oMf[frame].translation)


def _point(values) -> Point:
    x, y, z = (float(v) for v in values)
    return Point(x=x, y=y, z=z)


def step_report_message(report: StepReport, frame_id: str = WORLD_FRAME_ID) -> StepReportMessage:
    """The StepReport message of ``report``, stamped with its touchdown's simulation time."""
    stamp_ns = int(round(report.time_s * 1e9))
    header = Header(frame_id=frame_id)
    header.stamp.sec, header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    dx, dy = report.dcm_error_in_world
    return StepReportMessage(
        header=header,
        touchdown_index=report.touchdown_index,
        step_index=report.step_index,
        planned_step=report.planned_step,
        foot=report.foot,
        planned_foothold=_point(report.planned_foothold_in_world),
        landed_foothold=_point(report.landed_foothold_in_world),
        foothold_error_horizontal_m=report.foothold_error_horizontal_m,
        foothold_error_vertical_m=report.foothold_error_vertical_m,
        landed_height_above_terrain_m=report.landed_height_above_terrain_m,
        landed_edge_distance_m=report.landed_edge_distance_m,
        stance_edge_distance_m=report.stance_edge_distance_m,
        edge_search_radius_m=report.edge_search_radius_m,
        swing_min_clearance_m=report.swing_min_clearance_m,
        swing_min_clearance_phase=report.swing_min_clearance_phase,
        dcm_error=Vector3(x=float(dx), y=float(dy), z=0.0),
        dcm_error_m=report.dcm_error_m,
    )
