"""``sim_node``: the PyBullet backend as a ROS node, in lockstep with the controller at 1 kHz.

Start: it waits (simulation time standing still at 0) for the first plan on /plan/footsteps +
/plan/com_trajectory, resets the robot once, standing on the plan's initial contacts
(qp_controller.gait.conversion.first_plan_from_messages for the ``gait`` parameter, the function
controller_node converts the plan with: set the same gait on both), and from then on only joint
torques move it.

Every tick k (stamp k * 1 ms of simulation time) it publishes /sim/state
(ltl_locomotion_msgs/SimState, written as its CDR bytes by sim_bridge.sim_state_wire: joint
positions, velocities and the efforts applied on the tick that led here, the base pose in
``world`` and twist in ``base``, the ground-truth CoM and the feet's contact forces in
``world``), the one message the controller waits for; every ``state_topics_period_ticks``
ticks the same values in standard types, /joint_states
(sensor_msgs/JointState), /sim/odom (nav_msgs/Odometry, REP 105), /sim/com
(geometry_msgs/PointStamped) and /sim/contacts/{left,right}_foot (geometry_msgs/WrenchStamped,
zero without contact); and /clock (rosgraph_msgs/Clock) every ``clock_period_ticks`` ticks, so
nodes on use_sim_time do not wake 1000 times per simulated second. All are encoded by
sim_bridge.observation_messages (the codec controller_node decodes with). Then it waits for
/controller/effort stamped with tick k and steps. Topic names, types and QoS:
ltl_locomotion.graph_contract. See ltl_locomotion.lockstep for the timeout rule;
/sim/diagnostics reports ticks, misses, the real-time factor and falls every
``diagnostics_period_ticks`` and at once on a fall. With ``actuation_delay_ticks`` = 1 (0 by
default) tick k is stepped with the command stamped k - 1, so the physics step of tick k runs while
the controller computes the command of tick k (ltl_locomotion.lockstep).

The loop is a WaitSet + take loop (ltl_locomotion.take_loop_node), not an executor: this node has
no callbacks to run besides the command it waits for, and the executor's overhead per message is
what limits rclpy's rate.
"""

import sys
import threading
import time
from dataclasses import dataclass

from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header

from ltl_locomotion import graph_contract as graph
from ltl_locomotion.config_paths import resolve_environment
from ltl_locomotion.exceptions import LtlLocomotionError
from ltl_locomotion.lockstep import (
    ACTUATION_DELAY_TICKS,
    CommandQueue,
    ControllerSilentError,
    Lockstep,
    LockstepConfig,
    RealTimeFactor,
    RealTimePacer,
)
from ltl_locomotion.node_main import run_take_loop_node
from ltl_locomotion.parameters_node import declare_default
from ltl_locomotion.take_loop_node import TakeLoop
from ltl_locomotion_msgs.msg import SimDiagnostics
from ltl_planner.environment.environment import Environment
from ltl_planner.exceptions import LtlPlannerError
from qp_controller.gait.conversion import GAITS, ROBOT_PACED, PlanConversionError, first_plan_from_messages
from qp_controller.gait.robot_paced import RobotFootholds
from qp_controller.robot_model import load_robot_model, standing_posture
from sim_bridge.exceptions import SimBridgeError
from sim_bridge.fall_detection import detect_fall
from sim_bridge.leg_clearance import monitor_for
from sim_bridge.leg_clearance_message import leg_clearance_fields
from sim_bridge.observation_messages import ObservationEncoder, stamp_message, stamp_ns
from sim_bridge.pybullet_backend import PyBulletBackend
from sim_bridge.sim_state_wire import SimStateWriter
from sim_bridge.terrain import terrain_from_environment

EXIT_CONTROLLER_SILENT = 3


@dataclass(frozen=True)
class SimNodeDefaults:
    """sim_node's parameter defaults; config/params/sim_node.yaml says what each one means, with the same values."""

    environment: str = "env1"
    gui: bool = False
    real_time: bool = False
    command_timeout_s: float = 1.0
    startup_timeout_s: float = 120.0
    max_consecutive_missed_commands: int = 10
    diagnostics_period_ticks: int = 100
    state_topics_period_ticks: int = 10
    clock_period_ticks: int = 10
    gait: str = ROBOT_PACED
    max_ticks: int = 0
    actuation_delay_ticks: int = ACTUATION_DELAY_TICKS


DEFAULTS = SimNodeDefaults()


class SimNode(Node):
    """Publishers, the effort subscription and the lockstep loop around a SimBackend."""

    def __init__(self, backend_factory):
        """``backend_factory(environment_name_or_path, gui) -> SimBackend``."""
        super().__init__("sim_node")

        # Typed and range-checked at start: a bad parameter file stops the node naming file and key.
        declare_default(self, DEFAULTS, "environment", "a name in config/environments or a YAML path")
        declare_default(self, DEFAULTS, "gui", "true or false")

        self._gait = declare_default(self, DEFAULTS, "gait", f"one of {', '.join(GAITS)}, as controller_node's gait",
                                     rule=lambda value: value in GAITS, rule_text=f"in {{{', '.join(GAITS)}}}")
        declare_default(self, DEFAULTS, "command_timeout_s", "a wall-clock wait per tick in seconds such as 1.0",
                        rule=lambda value: value > 0.0, rule_text="> 0")
        declare_default(self, DEFAULTS, "startup_timeout_s", "seconds to wait for the first plan such as 120.0",
                        rule=lambda value: value > 0.0, rule_text="> 0")
        declare_default(self, DEFAULTS, "max_consecutive_missed_commands", "a number of ticks >= 1 such as 10",
                        rule=lambda value: value >= 1, rule_text=">= 1")
        declare_default(self, DEFAULTS, "real_time", "true or false")
        declare_default(self, DEFAULTS, "diagnostics_period_ticks", "a number of ticks >= 1 such as 100",
                        rule=lambda value: value >= 1, rule_text=">= 1")
        declare_default(self, DEFAULTS, "max_ticks", "a number of ticks, 0 for no limit",
                        rule=lambda value: value >= 0, rule_text=">= 0")
        declare_default(self, DEFAULTS, "state_topics_period_ticks", "a number of ticks >= 1 such as 10",
                        rule=lambda value: value >= 1, rule_text=">= 1")
        declare_default(self, DEFAULTS, "clock_period_ticks", "a number of ticks >= 1 such as 10",
                        rule=lambda value: value >= 1, rule_text=">= 1")
        declare_default(self, DEFAULTS, "actuation_delay_ticks", "0 (at once) or 1 (one tick later)",
                        rule=lambda value: value in (0, 1), rule_text="in {0, 1}")
        parameter = lambda name: self.get_parameter(name).value  # noqa: E731
        self._startup_timeout_s = float(parameter("startup_timeout_s"))
        self._diagnostics_period = max(1, int(parameter("diagnostics_period_ticks")))
        # Paced: tick k is stepped no earlier than k time steps of wall time after the first, so
        # a person watching (--gui) sees the true speed; unpaced, the lockstep runs flat out.
        self._real_time = bool(parameter("real_time"))
        self._max_ticks = int(parameter("max_ticks"))
        self._state_topics_period = int(parameter("state_topics_period_ticks"))
        self._clock_period = int(parameter("clock_period_ticks"))
        self._backend = backend_factory(str(parameter("environment")), bool(parameter("gui")))
        self._time_step_s = float(self._backend.time_step_s)
        # Closest leg–terrain distance for /sim/diagnostics (adaptive stride, sim_bridge/leg_clearance.py).
        self._leg_clearance = monitor_for(self._backend)
        self._lockstep = Lockstep(
            LockstepConfig(
                time_step_ns=int(round(self._time_step_s * 1e9)),
                command_timeout_s=float(parameter("command_timeout_s")),
                max_consecutive_missed_commands=int(parameter("max_consecutive_missed_commands")),
                actuation_delay_ticks=int(parameter("actuation_delay_ticks")),
            )
        )
        self._real_time_factor = RealTimeFactor(self._time_step_s)
        publisher = lambda topic: self.create_publisher(topic.message_type, topic.name, topic.qos)  # noqa: E731
        noop = lambda _message: None  # noqa: E731 (read by the take loop only)
        subscription = lambda topic: self.create_subscription(topic.message_type, topic.name, noop, topic.qos)  # noqa: E731
        self._state_publisher = publisher(graph.SIM_STATE)
        self._clock_publisher = publisher(graph.CLOCK)
        self._joint_publisher = publisher(graph.JOINT_STATES)
        self._odom_publisher = publisher(graph.SIM_ODOM)
        self._com_publisher = publisher(graph.SIM_COM)
        self._diagnostics_publisher = publisher(graph.SIM_DIAGNOSTICS)
        self._effort_subscription = subscription(graph.CONTROLLER_EFFORT)
        self._take_loop = TakeLoop(self, [self._effort_subscription])
        self._contact_publishers = {foot: publisher(topic) for foot, topic in graph.SIM_CONTACTS.items()}
        self._footsteps_subscription = subscription(graph.PLAN_FOOTSTEPS)
        self._com_subscription = subscription(graph.PLAN_COM_TRAJECTORY)
        self._plan_loop = TakeLoop(self, [self._footsteps_subscription, self._com_subscription])
        self._torques_nm = {}
        self._commands = CommandQueue()
        self._fell = False
        self._fall_detail = ""
        self._encoder = ObservationEncoder()
        self._state_wire = SimStateWriter()
        # Replaced by main() with the Event its SIGINT/SIGTERM handlers set.
        self.stop_requested = threading.Event()

    def request_stop(self, *_args) -> None:
        """Leave the loop after the current tick (SIGINT/SIGTERM)."""
        self.stop_requested.set()

    def _publish_state(self, observation) -> None:
        # The lockstep state first, as its bytes (sim_bridge.sim_state_wire): the controller waits
        # for it; the rest is for other readers.
        stamp_ns = self._lockstep.stamp_ns()
        self._state_publisher.publish(self._state_wire.write(observation, stamp_ns, self._torques_nm))
        tick = self._lockstep.tick
        if tick % self._state_topics_period == 0:
            messages = self._encoder.standard_messages(self._encoder.encode_state(observation, stamp_ns,
                                                                                  self._torques_nm))
            self._joint_publisher.publish(messages.joint_state)
            self._odom_publisher.publish(messages.odometry)
            for foot, message in messages.contacts.items():
                self._contact_publishers[foot].publish(message)
            self._com_publisher.publish(messages.com)
        if tick % self._clock_period == 0:
            self._clock_publisher.publish(Clock(clock=stamp_message(stamp_ns)))

    def _wait_for_command(self, timeout_s: float) -> bool:
        """Take commands until the one the current tick applies has come or ``timeout_s`` passes."""
        deadline = time.perf_counter() + timeout_s
        wanted_ns = self._lockstep.command_stamp_ns()
        while not self.stop_requested.is_set():
            for _, command in self._take_loop.take_all():
                self._commands.add(stamp_ns(command.header), command)
            command = self._commands.take(wanted_ns)
            if command is not None:
                self._torques_nm = dict(zip(command.name, command.effort))
                return True
            remaining_s = deadline - time.perf_counter()
            if remaining_s <= 0.0:
                return False
            self._take_loop.wait(remaining_s)
        return False

    def _wait_for_first_plan(self):
        """Block (simulation time stands still) until a plan arrives; return the standing InitialState.

        The robot is reset once, standing on the plan's initial contacts; later plans are the
        controller's business: nothing is moved during a run.
        """

        environment = Environment.from_yaml(resolve_environment(str(self.get_parameter("environment").value)))
        terrain = environment.terrain
        # The same foothold model controller_node converts with: both stand the robot on the same contacts.
        footholds = RobotFootholds(environment)

        self.get_logger().info(
            f"waiting for a plan on {graph.PLAN_FOOTSTEPS.name} and {graph.PLAN_COM_TRAJECTORY.name}")
        footsteps = com = None
        while not self.stop_requested.is_set():
            self._plan_loop.wait(0.1)
            for subscription, message in self._plan_loop.take_all():
                if subscription is self._footsteps_subscription:
                    footsteps = message
                else:
                    com = message
            if footsteps is None or com is None or footsteps.header.stamp != com.header.stamp:
                continue
            try:
                plan = first_plan_from_messages(footsteps, com, self._gait, terrain.height_scalar, footholds=footholds)
            except PlanConversionError as error:
                self.get_logger().error(f"ignoring the plan for {footsteps.task!r}: {error}")
                footsteps = com = None
                continue
            return standing_posture(load_robot_model(), plan)
        return None

    def _publish_diagnostics(self, detail: str = "") -> None:
        self._diagnostics_publisher.publish(
            SimDiagnostics(
                **leg_clearance_fields(self._leg_clearance),
                header=Header(stamp=stamp_message(self._lockstep.stamp_ns()), frame_id=graph.WORLD_FRAME_ID),
                tick=self._lockstep.tick,
                missed_commands=self._lockstep.missed_commands,
                real_time_factor=float(self._real_time_factor.value),
                fell=self._fell,
                detail=detail or self._fall_detail,
            )
        )

    def run(self) -> int:
        """Reset, wait for the controller, then step in lockstep until stopped; return the exit code."""

        initial_state = self._wait_for_first_plan()
        if initial_state is None:
            return 0
        observation = self._backend.reset(initial_state)
        self._publish_state(observation)
        self.get_logger().info(
            "reset standing on the plan's initial contacts; waiting for the controller's first command")
        # The first command may take long (the controller builds its model); republish tick 0 so a
        # controller that subscribes late still gets it.
        deadline = time.perf_counter() + self._startup_timeout_s
        while not self._wait_for_command(0.5):
            if self.stop_requested.is_set():
                return 0
            if time.perf_counter() > deadline:
                message = f"no controller command within startup_timeout_s={self._startup_timeout_s:g} s"
                self._publish_diagnostics(message)
                self.get_logger().error(f"{message}; fix: start controller_node")
                return EXIT_CONTROLLER_SILENT
            self._publish_state(observation)
        self.get_logger().info("controller answered; stepping in lockstep at 1 kHz")
        self._real_time_factor.update(self._lockstep.tick)
        pacer = RealTimePacer(self._time_step_s, self._lockstep.tick, time.perf_counter()) if self._real_time else None
        try:
            while not self.stop_requested.is_set():
                if pacer is not None:
                    time.sleep(pacer.wait_s(self._lockstep.tick, time.perf_counter()))
                observation = self._backend.step(self._torques_nm)
                self._lockstep.advance()
                # The state first: the leg query and the fall check run while the controller computes.
                self._publish_state(observation)
                if self._leg_clearance is not None:
                    self._leg_clearance.update(observation.time_s)
                if not self._fell:
                    verdict = detect_fall(observation)
                    if verdict.fell:
                        self._fell, self._fall_detail = True, verdict.detail
                        self.get_logger().error(f"robot fell at tick {self._lockstep.tick}: {verdict.detail}")
                        self._publish_diagnostics()
                if self._lockstep.tick % self._diagnostics_period == 0:
                    self._real_time_factor.update(self._lockstep.tick)
                    self._publish_diagnostics()
                if self._max_ticks and self._lockstep.tick >= self._max_ticks:
                    break
                if self._wait_for_command(self._lockstep.config.command_timeout_s):
                    self._lockstep.command_received()
                elif not self.stop_requested.is_set():
                    self._lockstep.command_missed()
        except ControllerSilentError as error:
            self._publish_diagnostics(str(error))
            self.get_logger().error(str(error))
            return EXIT_CONTROLLER_SILENT
        self._publish_diagnostics()
        self.get_logger().info(
            f"stopped at tick {self._lockstep.tick}, {self._lockstep.missed_commands} missed commands"
        )
        return 0

    def destroy_node(self) -> None:
        """Close the simulator with the node."""
        self._backend.close()
        super().destroy_node()


def build_pybullet_backend(environment: str, gui: bool):
    """The PyBullet backend on the environment's terrain and obstacles."""

    world = Environment.from_yaml(resolve_environment(environment))
    return PyBulletBackend(terrain=terrain_from_environment(world), gui=gui)


def main(args=None) -> int:
    """Run the simulator node until SIGINT/SIGTERM, or until the controller stops answering."""

    return run_take_loop_node(
        "sim_node",
        lambda: SimNode(build_pybullet_backend),
        (LtlLocomotionError, LtlPlannerError, SimBridgeError),
        args,
        __doc__,
    )


if __name__ == "__main__":
    sys.exit(main())
