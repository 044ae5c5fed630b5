"""The launcher's own ROS participant: sends the initial task and listens to the run's verdict topics."""

import threading
import time

from rclpy.node import Node
from std_msgs.msg import String

from ltl_locomotion import graph_contract as graph
from ltl_locomotion.run_outcome import RunObservation
from ltl_locomotion_msgs.msg import FootstepPlan, PlannerStatus, SimDiagnostics, TaskProgress


class LaunchWatchNode(Node):
    """Collects a RunObservation from /sim/diagnostics, /planner/status, /task/progress, /plan/footsteps."""

    def __init__(self, initial_task: str | None, readers: tuple = ((graph.TASK.name, "planner_node"),)):
        """``readers``: (topic, node name) subscriptions that must exist before the task is sent."""
        super().__init__("ltl_launch")
        self._readers = tuple(readers)
        self._lock = threading.Lock()
        self._observation = RunObservation(task=initial_task or "")
        # (simulated time [s], time.monotonic() [s]) of the first stepped tick's diagnostics: the
        # run's real-time factor is taken from there, not from the last report period alone.
        self._first_stepped = None
        self._initial_task = initial_task
        self._task_sent = False
        self._task_publisher = self.create_publisher(graph.TASK.message_type, graph.TASK.name, graph.DEFAULT_QOS)
        # Not /clock nor /controller/diagnostics: at 1 kHz each, their callbacks would take CPU from
        # the lockstep; /sim/diagnostics carries the simulation time ten times a second.
        subscribe = lambda topic, callback, qos: self.create_subscription(  # noqa: E731
            topic.message_type, topic.name, callback, qos)
        subscribe(graph.SIM_DIAGNOSTICS, self._on_sim_diagnostics, graph.DEFAULT_QOS)
        subscribe(graph.PLANNER_STATUS, self._on_planner_status, graph.WATCH_LATCHED_QOS)
        subscribe(graph.TASK_PROGRESS, self._on_progress, graph.DEFAULT_QOS)
        subscribe(graph.PLAN_FOOTSTEPS, self._on_plan, graph.WATCH_LATCHED_QOS)
        if initial_task is not None:
            # /task is volatile: publish only once the planner's subscription has matched ours.
            self._send_timer = self.create_timer(0.1, self._send_initial_task)

    def observation(self) -> RunObservation:
        """Return a copy of what has been heard so far."""
        with self._lock:
            return RunObservation(**vars(self._observation))

    def _readers_subscribed(self) -> bool:
        # Named readers, not a subscriber count: the recorder may subscribe before the planner, and
        # the planner before the recorder has discovered the lockstep topics, whose first ticks
        # (and the task itself) the bag must hold.
        for topic, node_name in self._readers:
            if node_name not in {info.node_name for info in self.get_subscriptions_info_by_topic(topic)}:
                return False
        task_readers = sum(1 for topic, _ in self._readers if topic == graph.TASK.name)
        return self._task_publisher.get_subscription_count() >= task_readers

    def _send_initial_task(self) -> None:
        if self._task_sent or not self._readers_subscribed():
            return
        self._task_publisher.publish(String(data=self._initial_task))
        self._task_sent = True
        self._send_timer.cancel()
        self.get_logger().info(f"sent task {self._initial_task!r} on {graph.TASK.name}")

    def _on_sim_diagnostics(self, message: SimDiagnostics) -> None:
        now_s = time.monotonic()
        with self._lock:
            stamp_s = message.header.stamp.sec + 1e-9 * message.header.stamp.nanosec
            self._observation.sim_time_s = max(self._observation.sim_time_s, stamp_s)
            if self._first_stepped is None and message.tick > 0:
                self._first_stepped = (stamp_s, now_s)
            elif self._first_stepped is not None and now_s > self._first_stepped[1]:
                first_sim_s, first_wall_s = self._first_stepped
                self._observation.real_time_factor = (stamp_s - first_sim_s) / (now_s - first_wall_s)
            self._observation.missed_commands = message.missed_commands
            self._observation.fell = message.fell
            self._observation.fall_detail = message.detail

    def _on_planner_status(self, message: PlannerStatus) -> None:
        with self._lock:
            if self._initial_task is not None and message.task != self._initial_task:
                return
            self._observation.planner_state = message.state
            self._observation.planner_detail = message.detail
            self._observation.task = message.task
            self._observation.num_steps = message.num_steps

    def _on_progress(self, message: TaskProgress) -> None:
        with self._lock:
            if self._initial_task is not None and message.task != self._initial_task:
                return
            self._observation.verdict = message.verdict
            self._observation.automaton_state = message.automaton_state
            self._observation.level = message.level

    def _on_plan(self, message: FootstepPlan) -> None:
        with self._lock:
            self._observation.num_steps = max(0, len(message.footsteps) - 1)
