"""``task_monitor``: runs the task automaton over the labels of the measured /sim/com trace.

Subscribes /plan/footsteps (the task of the plan being walked; latched), /sim/com (ground-truth
CoM, every sim_node state_topics_period_ticks: 100 Hz of simulated time by default) and
/controller/diagnostics (step boundaries: a change of step_index, or phase ``done``). Publishes
/task/progress (ltl_locomotion_msgs/TaskProgress) for every sample read and whenever the verdict
changes. The pure core is ltl_planner.monitor.TaskMonitor.

Reads with a WaitSet + take loop (ltl_locomotion.take_loop_node): 1.1 kHz of input through an
executor would cost a large share of a core that the lockstep needs.
"""

import sys
import threading
from dataclasses import dataclass

import rclpy
from rclpy.node import Node

from ltl_locomotion import graph_contract as graph
from ltl_locomotion.config_paths import resolve_environment
from ltl_locomotion.exceptions import LtlLocomotionError
from ltl_locomotion.node_main import run_take_loop_node
from ltl_locomotion.parameters_node import declare_default
from ltl_locomotion.take_loop_node import TakeLoop
from ltl_locomotion_msgs.msg import FootstepPlan, TaskProgress
from ltl_planner.automaton import AutomatonError, translate
from ltl_planner.environment.environment import Environment
from ltl_planner.exceptions import LtlPlannerError
from ltl_planner.monitor import PENDING, TaskMonitor

WAIT_TIMEOUT_S = 0.1


@dataclass(frozen=True)
class TaskMonitorDefaults:
    """task_monitor's parameter defaults; config/params/task_monitor.yaml says what each one means, with the
    same values."""

    environment: str = "env1"
    sample_stride: int = 1


DEFAULTS = TaskMonitorDefaults()


def time_ordered(taken: list, subscriptions: tuple) -> list:
    """(subscription, message) pairs as the take loop returns them (grouped by topic) in the order
    the automaton must read them: by header stamp, and at one stamp in the order of ``subscriptions``."""

    def key(item):
        subscription, message = item
        return (message.header.stamp.sec, message.header.stamp.nanosec, subscriptions.index(subscription))

    return sorted(taken, key=key)


class TaskMonitorNode(Node):
    """Feeds a TaskMonitor from the take loop and publishes its state."""

    def __init__(self):
        super().__init__("task_monitor")

        # Typed and range-checked at start: a bad parameter file stops the node naming file and key.
        declare_default(self, DEFAULTS, "environment", "a name in config/environments or a YAML path")
        declare_default(self, DEFAULTS, "sample_stride", "every n-th CoM sample, n >= 1",
                        rule=lambda value: value >= 1, rule_text=">= 1")

        self._environment = Environment.from_yaml(resolve_environment(str(self.get_parameter("environment").value)))
        self._sample_stride = max(1, int(self.get_parameter("sample_stride").value))
        self._progress_publisher = self.create_publisher(graph.TASK_PROGRESS.message_type, graph.TASK_PROGRESS.name,
                                                         graph.TASK_PROGRESS.qos)
        subscription = lambda topic, qos: self.create_subscription(  # noqa: E731
            topic.message_type, topic.name, lambda _m: None, qos)
        self._plan_subscription = subscription(graph.PLAN_FOOTSTEPS, graph.PLAN_FOOTSTEPS.qos)
        # A deep history for the 1 kHz streams: the take loop reads them in bursts.
        self._com_subscription = subscription(graph.SIM_COM, graph.STREAM_QOS)
        self._diagnostics_subscription = subscription(graph.CONTROLLER_DIAGNOSTICS, graph.STREAM_QOS)
        self._take_loop = TakeLoop(self, [self._plan_subscription, self._com_subscription,
                                          self._diagnostics_subscription])
        self._monitor = None
        self._samples_seen = 0
        self._step_index = None
        self._last_stamp = None
        # Replaced by main() with the Event its SIGINT/SIGTERM handlers set.
        self.stop_requested = threading.Event()

    def request_stop(self, *_args) -> None:
        """Leave the loop (SIGINT/SIGTERM)."""
        self.stop_requested.set()

    def _labeller(self, com_position_in_world):
        return self._environment.label(float(com_position_in_world[0]), float(com_position_in_world[1]),
                                       float(com_position_in_world[2]))

    def _start_task(self, plan: FootstepPlan) -> None:
        try:
            dfa = translate(plan.task)
        except AutomatonError as error:
            # The planner only publishes plans of tasks it translated; say so if that ever breaks.
            self.get_logger().error(f"cannot monitor task {plan.task!r}: {error}")
            self._monitor = None
            return
        self._monitor = TaskMonitor(dfa, self._labeller)
        self._step_index = None
        self.get_logger().info(f"monitoring task {plan.task!r} ({dfa.num_states} automaton states)")

    def _publish(self, state) -> None:
        message = TaskProgress(
            task=state.task,
            automaton_state=state.automaton_state,
            level=state.level,
            verdict=state.verdict,
            labels=list(state.labels),
        )
        if self._last_stamp is not None:
            message.header.stamp = self._last_stamp
        message.header.frame_id = graph.WORLD_FRAME_ID
        self._progress_publisher.publish(message)

    def run(self) -> None:
        """Take and process messages until stopped."""
        while not self.stop_requested.is_set() and rclpy.ok():
            self._take_loop.wait(WAIT_TIMEOUT_S)
            taken = self._take_loop.take_all()
            # Tick k's /sim/com is published before the controller's diagnostics answering tick k.
            taken = time_ordered(taken, (self._plan_subscription, self._com_subscription,
                                         self._diagnostics_subscription))
            for subscription, message in taken:
                if subscription is self._plan_subscription:
                    self._start_task(message)
                elif self._monitor is None:
                    continue
                elif subscription is self._com_subscription:
                    self._samples_seen += 1
                    if self._samples_seen % self._sample_stride:
                        continue
                    self._last_stamp = message.header.stamp
                    before = self._monitor.state().verdict
                    state = self._monitor.read_sample((message.point.x, message.point.y, message.point.z))
                    self._publish(state)
                    if state.verdict != before:
                        self.get_logger().info(f"task {state.task!r}: {state.verdict} at q={state.automaton_state}")
                else:
                    boundary = (self._step_index is not None and message.step_index != self._step_index) or (
                        message.phase == "done"
                    )
                    self._step_index = message.step_index
                    if boundary and self._monitor.state().verdict == PENDING:
                        state = self._monitor.step_boundary()
                        if state.verdict != PENDING:
                            self._publish(state)
                            self.get_logger().info(f"task {state.task!r}: {state.verdict} at a step boundary")


def main(args=None) -> int:
    """Run the task monitor until SIGINT/SIGTERM."""

    return run_take_loop_node("task_monitor", TaskMonitorNode, (LtlPlannerError, LtlLocomotionError), args, __doc__)


if __name__ == "__main__":
    sys.exit(main())
