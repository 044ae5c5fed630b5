"""``controller_node``: the QP walking controller of eq. (15) as a ROS node, in lockstep with sim_node.

Per tick k it takes /sim/state (ltl_locomotion_msgs/SimState) stamped k, the one lockstep state
message, as its bytes, decodes them into an Observation (sim_bridge.sim_state_wire, the codec
sim_node writes with), runs WalkingController.compute, and
publishes /controller/effort (sensor_msgs/JointState with efforts [N m]; header.stamp = tick k,
the tick it answers) and /controller/diagnostics (ltl_locomotion_msgs/ControllerDiagnostics).
The plan comes from /plan/footsteps + /plan/com_trajectory (latched); the controller answers no
tick before it has one, so the simulator holds the robot at its reset until then (simulation
time does not advance), and it starts walking from its stop state.

Preemption mid-walk (docs/preemption.md): the node publishes, latched on /controller/step_boundary
(ltl_locomotion_msgs/StepBoundary), where the robot will stand at the first touchdown at least
``replan_lead_s`` of simulation time ahead, each time that boundary changes: a new touchdown, or
its predicted footholds moved by more than BOUNDARY_REPUBLISH_M (the swing target follows the
step-to-step law until it freezes); it is predicted every BOUNDARY_PERIOD_TICKS ticks. A plan whose p_0 foot
is at one of the boundaries it published (the planner plans a task received mid-walk from the latest
one) is walked from that touchdown on, without stopping (WalkingController.replace_plan); a plan
that arrives after its boundary has passed is not walked, and the node says so.

Gait (parameter ``gait``, qp_controller.gait.conversion.first_plan_from_messages): a plan received
while standing is walked ``as_planned`` (the planner's steps, times and c(t)) or ``robot_paced``
(the planner's contact path in 0.4 s robot steps, as ``ltl_walk env1``; the controller then runs
with qp_controller.gait.robot_paced.ROBOT_PACED_CONTROLLER_CONFIG). sim_node's ``gait`` must be the
same: the first plan is walked only if the measured CoM is where that plan's standing posture puts
it. A replacement mid-walk is converted in the same gait, by the same conversion
(qp_controller.gait.conversion.replacement_plan_from_messages, docs/preemption.md).

A WaitSet + take loop (ltl_locomotion.take_loop_node) is the only reader: at 1 kHz the
executor's per-message overhead would eat the tick.
"""

import sys
import threading
from array import array
from collections import deque
from dataclasses import dataclass, replace

import numpy as np
import rclpy
from geometry_msgs.msg import Point, Vector3
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

from ltl_locomotion import graph_contract as graph
from ltl_locomotion.config_paths import resolve_environment
from ltl_locomotion.exceptions import LtlLocomotionError
from ltl_locomotion.lockstep import ACTUATION_DELAY_TICKS, LockstepConfig
from ltl_locomotion.node_main import run_take_loop_node
from ltl_locomotion.parameters_node import declare_default
from ltl_locomotion.take_loop_node import TakeLoop
from ltl_locomotion_msgs.msg import ControllerDiagnostics, StepBoundary
from ltl_planner.environment.environment import Environment
from ltl_planner.exceptions import LtlPlannerError
from qp_controller.exceptions import PlanError, QpControllerError
from qp_controller.gait.conversion import (
    FOOT_RADIUS_M,
    GAITS,
    LEFT,
    RIGHT,
    ROBOT_PACED,
    STANDING_COM_TOLERANCE_M,
    PlanConversionError,
    first_plan_from_messages,
    initial_stance_position,
    replacement_plan_from_messages,
    standing_com_in_world,
)
from qp_controller.gait.robot_paced import ROBOT_PACED_CONTROLLER_CONFIG, RobotFootholds
from qp_controller.robot_model import load_robot_model
from qp_controller.step_report_node import NodeStepEvidence, step_report_message
from qp_controller.walking_controller import ControllerConfig, WalkingController
from sim_bridge.observation_messages import stamp_message
from sim_bridge.sim_state_wire import (
    applied_efforts_of_state_bytes,
    observation_from_state_bytes,
    stamp_ns_of_state_bytes,
)

WAIT_TIMEOUT_S = 0.1
# One lockstep tick of simulation time, as sim_node stamps its states [ns].
LOCKSTEP_TICK_NS = LockstepConfig().time_step_ns
# A later plan is walked only if its initial contacts are this close to the feet [m].
PLAN_START_TOLERANCE_M = 0.15
# A plan starts at a published step boundary when its p_0 foot is this close to the boundary's
# foothold; the planner copies the boundary, so it matches to rounding [m].
BOUNDARY_MATCH_TOLERANCE_M = 1e-3
# Touchdowns whose published boundaries are remembered for matching plans to (the latest ones) [-].
BOUNDARIES_KEPT = 8
# A boundary is published again when its predicted footholds moved this much [m].
BOUNDARY_REPUBLISH_M = 0.01
# The boundary is predicted every this many ticks (40-110 us each measured under load, against a
# 0.66 ms tick: every tick would cost the lockstep 6-17 %) [-].
BOUNDARY_PERIOD_TICKS = 10


@dataclass(frozen=True)
class ControllerNodeDefaults:
    """controller_node's parameter defaults; config/params/controller_node.yaml says what each one means, with
    the same values."""

    diagnostics_stride: int = 1
    environment: str = "env1"
    replan_lead_s: float = 0.15
    gait: str = ROBOT_PACED
    actuation_delay_ticks: int = ACTUATION_DELAY_TICKS


DEFAULTS = ControllerNodeDefaults()


class ControllerNode(Node):
    """Take loop around a WalkingController."""

    def __init__(self, controller_factory):
        """``controller_factory(gait, actuation_delay_ticks) -> WalkingController`` (``gait`` one of
        gait.conversion.GAITS)."""
        super().__init__("controller_node")

        # Typed and range-checked at start: a bad parameter file stops the node naming file and key.
        declare_default(self, DEFAULTS, "diagnostics_stride", "every n-th tick, n >= 1",
                        rule=lambda value: value >= 1, rule_text=">= 1")
        declare_default(self, DEFAULTS, "environment", "a name in config/environments or a YAML path")
        self._replan_lead_s = float(declare_default(
            self, DEFAULTS, "replan_lead_s", "simulation seconds such as 0.15", rule=lambda value: value >= 0.0,
            rule_text=">= 0",
        ))
        self._gait = declare_default(self, DEFAULTS, "gait", f"one of {', '.join(GAITS)}, as sim_node's gait",
                                     rule=lambda value: value in GAITS, rule_text=f"in {{{', '.join(GAITS)}}}")
        delay_ticks = int(declare_default(
            self, DEFAULTS, "actuation_delay_ticks", "0 or 1, as sim_node's actuation_delay_ticks",
            rule=lambda value: value in (0, 1), rule_text="in {0, 1}",
        ))
        self._diagnostics_stride = max(1, int(self.get_parameter("diagnostics_stride").value))
        self._controller = controller_factory(self._gait, delay_ticks)
        self._delay_ticks = delay_ticks
        # The last few commands sent, by stamp [ns], until the simulator's delay is seen to be this
        # node's (_check_actuation_delay); then None.
        self._sent_commands = {}

        # Terrain heights let the controller keep feedback-moved footholds on the planned level.
        self._environment = Environment.from_yaml(resolve_environment(str(self.get_parameter("environment").value)))

        # The robot's foothold model, as the planner checks it: robot-paced plans walk its contacts.
        self._footholds = RobotFootholds(self._environment)
        publisher = lambda topic: self.create_publisher(topic.message_type, topic.name, topic.qos)  # noqa: E731
        noop = lambda _message: None  # noqa: E731 (the take loop reads; no callback ever runs)
        subscription = lambda topic: self.create_subscription(topic.message_type, topic.name, noop, topic.qos)  # noqa: E731
        self._effort_publisher = publisher(graph.CONTROLLER_EFFORT)
        self._diagnostics_publisher = publisher(graph.CONTROLLER_DIAGNOSTICS)
        self._boundary_publisher = publisher(graph.CONTROLLER_STEP_BOUNDARY)
        # One StepReport per touchdown: foothold, edge distances, swing clearance, DCM error.
        self._step_report_publisher = publisher(graph.CONTROLLER_STEP_REPORT)
        self._step_evidence = NodeStepEvidence(self._controller.robot, self._environment)
        # Taken as its bytes and decoded by sim_bridge.sim_state_wire: no message object per tick.
        self._state_subscription = self.create_subscription(graph.SIM_STATE.message_type, graph.SIM_STATE.name, noop,
                                                            graph.SIM_STATE.qos, raw=True)
        self._footsteps_subscription = subscription(graph.PLAN_FOOTSTEPS)
        self._com_subscription = subscription(graph.PLAN_COM_TRAJECTORY)
        # The simulator judges falls on ground truth; the controller then sends its safe command.
        self._sim_diagnostics_subscription = subscription(graph.SIM_DIAGNOSTICS)
        self._take_loop = TakeLoop(self, [
            self._state_subscription, self._footsteps_subscription, self._com_subscription,
            self._sim_diagnostics_subscription,
        ])
        # Every tick's state is answered, in order: with sim_node's actuation delay the state of
        # tick k + 1 can be taken before tick k is answered (ltl_locomotion.lockstep).
        self._states = deque()
        self._footsteps_message = None
        self._com_message = None
        self._pending_messages = None
        self._has_plan = False
        self._walking_task = ""
        # touchdown_index -> the qp_controller StepBoundary versions published for it (the latest touchdowns).
        self._boundaries = {}
        self._published_boundary = None
        self._switches_logged = 0
        self._replacement_task = ""
        self._last_answered_ns = -1
        self._ticks_answered = 0
        self._effort_message = JointState()
        self._effort_names = None
        self.stop_requested = threading.Event()

    def _take(self) -> None:
        for subscription, message in self._take_loop.take_all():
            if subscription is self._footsteps_subscription:
                self._footsteps_message = message
                self._try_plan()
            elif subscription is self._com_subscription:
                self._com_message = message
                self._try_plan()
            elif subscription is self._sim_diagnostics_subscription:
                if message.fell and self._has_plan and self._controller.phase != "fallen":
                    self._controller.mark_fallen()
                    self.get_logger().error(f"simulator reports a fall ({message.detail}); sending the safe command")
            else:
                self._states.append(message)

    def _try_plan(self) -> None:
        footsteps, com = self._footsteps_message, self._com_message
        if footsteps is None or com is None or footsteps.header.stamp != com.header.stamp:
            return
        # Converted at the next tick: whether it is a first plan or a replacement depends on the walk.
        self._pending_messages = (footsteps, com)
        self._footsteps_message = self._com_message = None

    def _take_plan(self, observation) -> None:
        """The plan received since the last tick: the first plan, a replacement from a published step
        boundary, or a new walk once the last one is done (module docstring)."""

        footsteps, com = self._pending_messages
        self._pending_messages = None
        terrain = self._environment.terrain.height_scalar
        log = self.get_logger()
        try:
            boundary = self._matching_boundary(*initial_stance_position(footsteps)) if self._has_plan else None
            if boundary is not None:
                plan = replacement_plan_from_messages(footsteps, com, boundary.other_position_in_world,
                                                      terrain_height_m=terrain, gait=self._gait,
                                                      footholds=self._footholds)
            else:
                plan = first_plan_from_messages(footsteps, com, self._gait, terrain, footholds=self._footholds)
        except PlanConversionError as error:
            log.error(f"ignoring the plan for {footsteps.task!r}: {error}")
            return
        if boundary is not None:
            done = self._controller.touchdown_count
            if boundary.touchdown_index <= done:
                log.error(
                    f"not walking the plan for {footsteps.task!r}: it starts at step boundary "
                    f"{boundary.touchdown_index} (expected at t = {boundary.time_s:.3f} s) but touchdown {done} is "
                    f"past, at t = {observation.time_s:.3f} s; planning took longer than "
                    f"replan_lead_s = {self._replan_lead_s} s of simulation time: raise replan_lead_s"
                )
                return
            try:
                self._controller.replace_plan(plan, touchdown_index=boundary.touchdown_index)
            except PlanError as error:
                log.error(f"not walking the plan for {footsteps.task!r}: {error}")
                return
            self._replacement_task = footsteps.task
            log.info(
                f"plan for {footsteps.task!r}: {plan.step_count} steps, taking over at step boundary "
                f"{boundary.touchdown_index} (touchdown of {boundary.foot} expected at t = {boundary.time_s:.3f} s; "
                f"received at t = {observation.time_s:.3f} s)"
            )
            return
        log.info(f"plan for {footsteps.task!r}: {plan.step_count} steps")
        if self._has_plan and self._controller.phase not in ("stop", "done"):
            log.error(
                f"not walking the plan for {footsteps.task!r}: the robot is walking and the plan's p_0 is at none "
                "of the step boundaries this controller published on /controller/step_boundary (the planner "
                "planned it from the environment's start pose)"
            )
            return
        # A plan starts from the stop state; once a walk is done a new one is walked only if it starts
        # where the robot stands (the robot is never moved).
        if not self._has_plan and not self._stands_on(plan, observation):
            return
        mismatch_m = self._start_mismatch_m(plan)
        if mismatch_m <= PLAN_START_TOLERANCE_M:
            self._controller.reset(plan, observation)
            self._has_plan = True
            self._walking_task = footsteps.task
            self._boundaries.clear()
            self._published_boundary = None
            self._switches_logged = 0
        else:
            log.error(
                f"not walking the new plan: its initial contacts are {mismatch_m:.2f} m from the feet's last "
                f"touchdowns (tolerance {PLAN_START_TOLERANCE_M} m); a plan from the environment's start pose "
                "is walked only from there"
            )

    def _stands_on(self, plan, observation) -> bool:
        """True when the measured CoM is where sim_node's reset for ``plan`` puts it; else say why."""

        expected = standing_com_in_world(plan)
        offset_m = float(np.linalg.norm(observation.com_position_in_world - expected))
        if offset_m <= STANDING_COM_TOLERANCE_M:
            return True
        self.get_logger().error(
            f"not walking the plan: the measured CoM {np.round(observation.com_position_in_world, 3).tolist()} m is "
            f"{offset_m:.3f} m from where the simulator's reset for gait {self._gait!r} puts it "
            f"{np.round(expected, 3).tolist()} m (tolerance {STANDING_COM_TOLERANCE_M} m); fix: give sim_node and "
            "controller_node the same gait parameter (and the same environment)"
        )
        return False

    def _matching_boundary(self, foot: str, position_in_world):
        """The latest published step boundary whose foot and foothold are the plan's p_0, or None."""
        for index in sorted(self._boundaries, reverse=True):
            for boundary in reversed(self._boundaries[index]):
                distance_m = float(np.linalg.norm(boundary.position_in_world[:2] - np.asarray(position_in_world[:2])))
                if boundary.foot == foot and distance_m <= BOUNDARY_MATCH_TOLERANCE_M:
                    return boundary
        return None

    def _publish_step_boundary(self, observation, header) -> None:
        """Publish the first touchdown at least replan_lead_s ahead when it changed (module docstring)."""
        boundary = self._controller.step_boundary_ahead(observation.time_s, self._replan_lead_s)
        if boundary is None:
            return
        last = self._published_boundary
        if (last is not None and last.touchdown_index == boundary.touchdown_index
                and np.linalg.norm(last.position_in_world - boundary.position_in_world) < BOUNDARY_REPUBLISH_M
                and np.linalg.norm(last.other_position_in_world - boundary.other_position_in_world)
                < BOUNDARY_REPUBLISH_M):
            return
        self._published_boundary = boundary
        self._boundaries.setdefault(boundary.touchdown_index, []).append(boundary)
        for index in sorted(self._boundaries)[:-BOUNDARIES_KEPT]:
            del self._boundaries[index]
        self._boundary_publisher.publish(_boundary_message(boundary, self._walking_task, header))

    def _log_switches(self) -> None:
        switches = self._controller.switches
        for switch in switches[self._switches_logged:]:
            self._walking_task = self._replacement_task
            self.get_logger().info(
                f"switched to the plan for {self._replacement_task!r} at touchdown {switch.first_new_touchdown_index} "
                f"(t = {switch.time_s:.3f} s) after {switch.old_plan_steps_completed} steps of the old plan; its "
                f"initial contacts are {switch.stance_offset_m:.3f} m (stance foot) and {switch.other_offset_m:.3f} m "
                "(other foot) from the measured feet"
            )
        self._switches_logged = len(switches)

    def _tick_ready(self):
        """The oldest SimState taken of a tick not answered yet (tick 0 is republished while the
        simulator waits for its first command: answered once); else None."""
        while self._states:
            state = self._states.popleft()
            if stamp_ns_of_state_bytes(state) > self._last_answered_ns:
                return state
        return None

    def _start_mismatch_m(self, plan) -> float:
        """Horizontal distance from the plan's initial contacts to where the feet last touched down [m]."""
        if not self._has_plan:
            return 0.0  # the simulator reset the robot standing on this plan's initial contacts
        touchdowns = self._controller.touchdown_positions_in_world
        if len(touchdowns) < 2:
            return float("inf")
        landed = sorted((np.asarray(p[:2]) for p in touchdowns[-2:]), key=lambda p: (p[0], p[1]))
        planned = sorted((np.asarray(f.position_in_world[:2]) for f in plan.footsteps[:2]), key=lambda p: (p[0], p[1]))
        return float(max(np.linalg.norm(a - b) for a, b in zip(landed, planned)))

    def _answer(self, state: bytes) -> None:
        observation = observation_from_state_bytes(state)
        tick_ns = stamp_ns_of_state_bytes(state)
        header = Header(stamp=stamp_message(tick_ns), frame_id=graph.WORLD_FRAME_ID)
        if self._pending_messages is not None:
            self._take_plan(observation)
        if not self._has_plan:
            return
        torques, diagnostics = self._controller.compute(observation)
        if len(self._controller.switches) > self._switches_logged:
            self._log_switches()
        effort = self._effort_message
        effort.header = header
        names = list(torques)
        if names != self._effort_names:
            effort.name = self._effort_names = names
        # array('d') is what the message stores: assigning one skips rclpy's per-element checks.
        effort.effort = array("d", [float(torques[name]) for name in names])
        self._effort_publisher.publish(effort)
        if self._sent_commands is not None:
            self._check_actuation_delay(state, tick_ns, dict(zip(names, effort.effort)))
        # After the effort, as the rest: the simulator steps while this runs.
        if self._ticks_answered % BOUNDARY_PERIOD_TICKS == 0:
            self._publish_step_boundary(observation, header)
        # After the effort: a touchdown's evidence (~1-2 ms) must not delay the simulator's tick.
        for report in self._step_evidence.after_tick(self._controller, observation, diagnostics):
            self._step_report_publisher.publish(step_report_message(report))
        self._last_answered_ns = tick_ns
        self._ticks_answered += 1
        if self._ticks_answered % self._diagnostics_stride == 0:
            self._diagnostics_publisher.publish(_diagnostics_message(diagnostics, header))

    def _check_actuation_delay(self, state: bytes, tick_ns: int, command: dict) -> None:
        """Say once if sim_node applies the commands with another delay than this node compensates.

        The state of tick t carries the torques applied on step t - 1: the command of tick
        t - 1 - d for sim_node's delay d. Decided on the first tick where the two delays' commands differ.
        """
        sent = self._sent_commands
        sent[tick_ns] = command
        for old_ns in [stamp for stamp in sent if stamp < tick_ns - 3 * LOCKSTEP_TICK_NS]:
            del sent[old_ns]
        expected = sent.get(tick_ns - (1 + self._delay_ticks) * LOCKSTEP_TICK_NS)
        other = sent.get(tick_ns - (2 - self._delay_ticks) * LOCKSTEP_TICK_NS)
        if expected is None or other is None or expected == other:
            return
        applied = applied_efforts_of_state_bytes(state)
        if applied == other:
            self.get_logger().error(
                f"sim_node applies each command {1 - self._delay_ticks} tick(s) after the state it answers, but this "
                f"node's actuation_delay_ticks is {self._delay_ticks}, so it compensates the wrong delay; fix: give "
                "both nodes the same actuation_delay_ticks (ltl_launch --actuation-delay-ticks sets both)"
            )
        self._sent_commands = None

    def run(self) -> None:
        """Answer ticks until stopped."""
        while not self.stop_requested.is_set() and rclpy.ok():
            if not self._states:
                self._take_loop.wait(WAIT_TIMEOUT_S)
            self._take()
            state = self._tick_ready()
            if state is not None:
                self._answer(state)


def _vector3(values):
    x, y, z = (float(v) for v in values)
    return Vector3(x=x, y=y, z=z)


def _point(values):
    x, y, z = (float(v) for v in values)
    return Point(x=x, y=y, z=z)


def _boundary_message(boundary, task: str, header) -> StepBoundary:
    """StepBoundary message of a qp_controller StepBoundary (sphere centres -> ground contact points)."""

    down = np.array([0.0, 0.0, FOOT_RADIUS_M])
    return StepBoundary(
        header=Header(stamp=header.stamp, frame_id=graph.WORLD_FRAME_ID),
        task=task,
        touchdown_index=int(boundary.touchdown_index),
        touchdown_time_s=float(boundary.time_s),
        stance_foot=LEFT if boundary.foot == graph.CONTACT_FEET[0] else RIGHT,
        stance_position=_point(boundary.position_in_world - down),
        other_position=_point(boundary.other_position_in_world - down),
        heading_rad=float(boundary.heading_rad),
        com_height_m=float(boundary.com_height_m),
        com_speed_mps=float(boundary.com_speed_mps),
    )


def _diagnostics_message(diagnostics, header) -> ControllerDiagnostics:
    """ROS message of qp_controller.diagnostics.ControllerDiagnostics, stamped with the tick."""
    return ControllerDiagnostics(
        header=Header(stamp=header.stamp, frame_id=graph.WORLD_FRAME_ID),
        qp_solve_time_s=float(diagnostics.qp_solve_time_s),
        tick_compute_time_s=float(diagnostics.tick_compute_time_s),
        qp_iterations=int(diagnostics.qp_iterations),
        solver_status=str(diagnostics.solver_status),
        safe_command_active=bool(diagnostics.safe_command_active),
        safe_command_count=int(diagnostics.safe_command_count),
        com_position_error=_vector3(diagnostics.com_position_error),
        com_velocity_error=_vector3(diagnostics.com_velocity_error),
        swing_foot_error_m=float(diagnostics.swing_foot_error_m),
        foot_placement_error_m=float(diagnostics.foot_placement_error_m),
        step_index=int(diagnostics.step_index),
        phase=str(diagnostics.phase),
    )


def build_walking_controller(gait: str = "as_planned", actuation_delay_ticks: int = ACTUATION_DELAY_TICKS):
    """The WalkingController of qp_controller on the project's URDF, configured for ``gait``
    (robot_paced: qp_controller.gait.robot_paced.ROBOT_PACED_CONTROLLER_CONFIG, as ltl_walk env1),
    compensating sim_node's ``actuation_delay_ticks`` (qp_controller/delay_compensation.py)."""

    config = ROBOT_PACED_CONTROLLER_CONFIG if gait == ROBOT_PACED else ControllerConfig()
    return WalkingController(load_robot_model(), replace(config, actuation_delay_ticks=actuation_delay_ticks))


def main(args=None) -> int:
    """Run the controller node until SIGINT/SIGTERM."""

    return run_take_loop_node(
        "controller_node",
        lambda: ControllerNode(build_walking_controller),
        (QpControllerError, LtlPlannerError, LtlLocomotionError),
        args,
        __doc__,
    )


if __name__ == "__main__":
    sys.exit(main())
