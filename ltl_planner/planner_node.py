"""``planner_node``: LTL tasks from /task in, plans and status out. A thin shell over the planner.

Subscribes /task (std_msgs/String: reliable, volatile, keep all, so a burst loses no task).
Publishes (reliable + transient local, so late joiners get the latest): /planner/status,
/plan/footsteps, /plan/com_trajectory, /plan/com_path, /viz/environment, /viz/plan, and
/planner/environment (std_msgs/String, JSON {"name", "path"} of the loaded environment).

Planning runs in a worker process (ltl_planner.planning_worker): the /task callback does bounded
work only (a length check, a pipe write, a kill of the preempted worker), so the executor stays
responsive whatever the task; a new task preempts the running one; each task gets exactly one
final status: succeeded, infeasible, rejected, failed or preempted.

A task that arrives while the robot walks (docs/preemption.md) is planned from the controller's
latest /controller/step_boundary (ltl_locomotion_msgs/StepBoundary, latched): p_0 is the foot
that touches down there, so the controller can switch to the new plan at that touchdown. A
boundary whose touchdown time has passed on this node's clock (the walk is over, or no simulation
clock) is ignored and the task is planned from the environment's start pose.
"""

import sys
import threading
from dataclasses import dataclass, fields
from pathlib import Path

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import String

from ltl_locomotion import graph_contract as graph
from ltl_locomotion.config_paths import resolve_environment
from ltl_locomotion.exceptions import ConfigPathError, LtlLocomotionError, ParameterConfigError
from ltl_locomotion.node_help import exit_if_help_requested
from ltl_locomotion.parameters_node import declare, declare_default, params_files
from ltl_locomotion.stop_signals import install_stop_handlers
from ltl_locomotion_msgs.msg import StepBoundary
from ltl_planner import messages
from ltl_planner.environment.environment import Environment
from ltl_planner.environment.foothold_model import DEFAULT_FOOTHOLD_MODEL, FOOTHOLD_FIELD_RULES, FootholdModel
from ltl_planner.environment_markers import environment_markers
from ltl_planner.exceptions import LtlPlannerError
from ltl_planner.plan_outcome import FAILED, PLANNING, PREEMPTED, REJECTED, SUCCEEDED, PlanOutcome
from ltl_planner.planning_worker import PlanningJob, PlanningWorker, ReplanStart, WorkerConfig
from ltl_share.paths import config_directory
from qp_controller.gait.conversion import start_contact_xy

TIMEOUT_CHECK_PERIOD_S = 0.1
# How often the executor loop looks at the stop flag set by SIGINT/SIGTERM [s].
STOP_POLL_PERIOD_S = 0.1


@dataclass(frozen=True)
class PlannerNodeDefaults:
    """planner_node's parameter defaults; config/params/planner_node.yaml says what each one means, with the
    same values. The ``footholds.*`` defaults are FootholdModel's (``_declare_footholds``)."""

    environment: str = "env1"
    scenario: str = "scn1"
    heuristic: str = "levelset"
    timeout_s: float = 60.0
    max_task_chars: int = 65536
    worker_memory_limit_mb: int = 4096
    com_path_stride: int = 10
    late_plan_margin_s: float = 0.02
    max_late_replans: int = 3
    plan_footholds: bool = True


DEFAULTS = PlannerNodeDefaults()


def _scenario_exists(scenario: str) -> bool:
    return Path(scenario).is_file() or (config_directory() / "keyframe_rules" / f"{scenario}.yaml").is_file()


def _declare_footholds(node, declare):
    """The robot's FootholdModel from ``plan_footholds`` and the ``footholds.*`` parameters, or None.

    Defaults are FootholdModel's (the one source of the numbers); a parameter file overrides a field
    with ``footholds: {level_margin_m: 0.08}``. Each value is checked against its range at start.
    """

    enabled = declare_default(node, DEFAULTS, "plan_footholds",
                              "true (plan the robot's feet, ltl_planner/environment/footholds.py) or false (the "
                              "paper's contact point, as Table I)")
    values = {}
    for f in fields(FootholdModel):
        expected, lo, hi, hint = FOOTHOLD_FIELD_RULES[f.name]
        values[f.name] = declare(node, f"footholds.{f.name}", float(getattr(DEFAULT_FOOTHOLD_MODEL, f.name)),
                                 f"{expected}: {hint}", rule=lambda value, lo=lo, hi=hi: lo <= value <= hi,
                                 rule_text=f"in [{lo}, {hi}]")
    return FootholdModel(**values) if enabled else None


class PlannerNode(Node):
    """Declares parameters, publishers and the /task subscription; hands tasks to a PlanningWorker."""

    def __init__(self):
        super().__init__("planner_node")
        # Not at the top: the planner loads scipy (~2 s), and main installs the stop handlers first.
        from ltl_planner.planner import HEURISTICS  # noqa: PLC0415 (start-up: after the stop handlers)

        environment_name = declare_default(self, DEFAULTS, "environment",
                                           "a name in config/environments or a YAML path")
        scenario = declare_default(self, DEFAULTS, "scenario", "scn1, scn2 or a keyframe rule file path",
                                   rule=_scenario_exists, rule_text="naming a file in config/keyframe_rules or a path")
        heuristic = declare_default(self, DEFAULTS, "heuristic", f"one of {', '.join(HEURISTICS)}",
                                    rule=lambda value: value in HEURISTICS, rule_text=f"in {list(HEURISTICS)}")
        self._timeout_s = declare_default(self, DEFAULTS, "timeout_s", "a wall-clock bound in seconds such as 60.0",
                                          rule=lambda value: value > 0.0, rule_text="> 0")
        self._max_task_chars = declare_default(self, DEFAULTS, "max_task_chars", "a positive number of characters",
                                               rule=lambda value: value > 0, rule_text="> 0")
        memory_limit_mb = declare_default(self, DEFAULTS, "worker_memory_limit_mb",
                                          "MiB of address space, 0 for no cap",
                                          rule=lambda value: value >= 0, rule_text=">= 0")
        self._com_path_stride = declare_default(self, DEFAULTS, "com_path_stride", "every n-th CoM sample, n >= 1",
                                                rule=lambda value: value >= 1, rule_text=">= 1")
        self._late_margin_s = declare_default(self, DEFAULTS, "late_plan_margin_s",
                                              "simulation seconds such as 0.02", rule=lambda value: value >= 0.0,
                                              rule_text=">= 0")
        footholds = _declare_footholds(self, declare)
        self._max_replans = declare_default(self, DEFAULTS, "max_late_replans", "a number of re-plans such as 3",
                                            rule=lambda value: value >= 0, rule_text=">= 0")

        try:
            environment_path = resolve_environment(environment_name)
        except ConfigPathError as error:
            raise ParameterConfigError(
                self.get_name(), "environment", "a name in config/environments or an existing YAML path",
                environment_name, params_files(), f"tried {', '.join(str(path) for path in error.searched)}; "
                "pass an existing path or a name such as env1",
            ) from error
        # Loaded here too, not only in the worker: a half-valid world stops the node at start.
        self._environment = Environment.from_yaml(environment_path)

        publisher = lambda topic: self.create_publisher(topic.message_type, topic.name, topic.qos)  # noqa: E731
        self._status_publisher = publisher(graph.PLANNER_STATUS)
        self._footsteps_publisher = publisher(graph.PLAN_FOOTSTEPS)
        self._com_publisher = publisher(graph.PLAN_COM_TRAJECTORY)
        self._path_publisher = publisher(graph.PLAN_COM_PATH)
        self._environment_markers_publisher = publisher(graph.VIZ_ENVIRONMENT)
        self._plan_markers_publisher = publisher(graph.VIZ_PLAN)
        self._environment_markers_publisher.publish(
            environment_markers(self._environment, self.get_clock().now().to_msg())
        )
        # Latched, so a bag of the run names its world and `ltl_report` needs no --env.
        self._environment_publisher = publisher(graph.PLANNER_ENVIRONMENT)
        self._environment_publisher.publish(
            String(data=messages.environment_description(self._environment.name, str(environment_path)))
        )

        self._next_job_id = 1
        self._publish_lock = threading.Lock()
        # Jobs planned from a step boundary: job id -> (boundary touchdown time [s], re-plans so far).
        # The submit lock makes "is this still the newest job? then re-plan it" atomic against /task.
        self._boundary_jobs = {}
        self._submit_lock = threading.Lock()
        self._worker = PlanningWorker(
            WorkerConfig(
                environment_path=str(environment_path),
                scenario=scenario,
                heuristic=heuristic,
                memory_limit_mb=memory_limit_mb,
                footholds=footholds,
            ),
            self._on_outcome,
        )
        # graph.TASK_QOS: KEEP_ALL rides out a burst while the executor catches up instead of silently
        # keeping the last few.
        self.create_subscription(graph.TASK.message_type, graph.TASK.name, self._on_task, graph.TASK.qos)
        self._step_boundary = None
        boundary = graph.CONTROLLER_STEP_BOUNDARY
        self.create_subscription(boundary.message_type, boundary.name, self._on_step_boundary, boundary.qos)
        self.create_timer(TIMEOUT_CHECK_PERIOD_S, self._worker.check_timeout)
        self.get_logger().info(f"planning in {environment_path}; waiting for tasks on {graph.TASK.name}")

    def _now(self):
        return self.get_clock().now().to_msg()

    def _on_step_boundary(self, message: StepBoundary) -> None:
        self._step_boundary = message

    def _replan_start(self) -> ReplanStart | None:
        """Where a task received now is planned from: the walk's next usable step boundary, or None
        (the environment's start pose) when there is none ahead on this node's clock."""
        boundary = self._step_boundary
        if boundary is None:
            return None
        now_s = self.get_clock().now().nanoseconds * 1e-9
        if boundary.touchdown_time_s <= now_s:
            return None
        return replan_start_from_boundary(boundary)

    def _on_task(self, message: String) -> None:
        task = message.data
        job_id = self._next_job_id
        self._next_job_id += 1
        if len(task) > self._max_task_chars:
            # Answered here, not in the worker: copying megabytes through the pipe is wasted work.
            shown = task[:40] + "..."
            self._publish_outcome(
                PlanOutcome(
                    job_id, shown, REJECTED,
                    f"task is {len(task)} characters long, over the limit max_task_chars={self._max_task_chars}; "
                    "fix: send a shorter formula or raise max_task_chars",
                )
            )
            self._worker.preempt(shown)
            return
        self.get_logger().info(f"task {job_id}: {task!r}")
        start = self._replan_start()
        if start is None:
            detail = "translating the task and searching"
        else:
            boundary = self._step_boundary
            # The version's stamp says which of the controller's republished versions was used: the
            # planner's clock (/clock at 100 Hz) cannot, since the two arrive by different writers.
            published_s = boundary.header.stamp.sec + boundary.header.stamp.nanosec * 1e-9
            detail = (f"translating the task and searching from step boundary {start.touchdown_index} of the walk "
                      f"(version published at t = {published_s:.3f} s, touchdown expected at t = "
                      f"{boundary.touchdown_time_s:.3f} s)")
            self.get_logger().info(
                f"task {job_id}: the robot is walking; planning from step boundary {start.touchdown_index}: "
                f"p_0 = ({start.position_xy[0]:.3f}, {start.position_xy[1]:.3f}) m, heading "
                f"{start.heading_rad:.3f} rad, touchdown expected at t = {boundary.touchdown_time_s:.3f} s"
            )
        self._publish_outcome(PlanOutcome(job_id, task, PLANNING, detail))
        with self._submit_lock:
            if start is not None:
                self._boundary_jobs[job_id] = (self._step_boundary.touchdown_time_s, 0)
            self._worker.submit(PlanningJob(job_id, task, start), self._timeout_s)

    def _on_outcome(self, outcome: PlanOutcome) -> None:
        # Runs in a worker reader thread (rclpy publishers are thread-safe). The worker gives each
        # job exactly one final outcome: its answer or `preempted`, whichever comes first.
        if outcome.state == SUCCEEDED and outcome.job_id in self._boundary_jobs:
            outcome = self._replan_if_late(outcome)
            if outcome is None:
                return  # re-planning; this job's final status comes later
        self._boundary_jobs.pop(outcome.job_id, None)
        self._publish_outcome(outcome)

    def _replan_if_late(self, outcome: PlanOutcome) -> PlanOutcome | None:
        """A plan from a step boundary is only useful before that touchdown: the controller switches
        there or never. A late one is not published (the controller would refuse it and the task
        would be lost); the task is planned again from the newest boundary ahead, up to
        ``max_late_replans`` times, under the same job (docs/preemption.md). Returns the outcome to
        publish, or None when re-planning."""
        with self._submit_lock:
            touchdown_s, replans = self._boundary_jobs[outcome.job_id]
            now_s = self.get_clock().now().nanoseconds * 1e-9
            if now_s + self._late_margin_s < touchdown_s:
                return outcome
            late = (f"the plan from the step boundary at t = {touchdown_s:.3f} s was ready at t = {now_s:.3f} s, "
                    f"less than late_plan_margin_s = {self._late_margin_s} s before that touchdown")
            if outcome.job_id != self._next_job_id - 1:
                return PlanOutcome(outcome.job_id, outcome.task, PREEMPTED, f"{late}; a newer task replaces it")
            if replans >= self._max_replans:
                return PlanOutcome(
                    outcome.job_id, outcome.task, FAILED,
                    f"{late}, after {replans} re-plan(s) (max_late_replans = {self._max_replans}); fix: raise "
                    "controller_node's replan_lead_s so that planning fits before the touchdown, or send the "
                    "task again")
            start = self._replan_start()
            if start is None:
                return PlanOutcome(outcome.job_id, outcome.task, FAILED,
                                   f"{late}, and no step boundary is ahead any more (the walk ended); send the "
                                   "task again to plan from where the robot stands")
            boundary = self._step_boundary
            self._boundary_jobs[outcome.job_id] = (boundary.touchdown_time_s, replans + 1)
            self._publish_outcome(PlanOutcome(
                outcome.job_id, outcome.task, PLANNING,
                f"{late}; re-planning from step boundary {start.touchdown_index} of the walk (touchdown expected "
                f"at t = {boundary.touchdown_time_s:.3f} s), re-plan {replans + 1} of {self._max_replans}"))
            self._worker.submit(PlanningJob(outcome.job_id, outcome.task, start), self._timeout_s)
            return None

    def _publish_outcome(self, outcome: PlanOutcome) -> None:
        # Called from the executor and from worker reader threads: one at a time, so statuses go
        # out in the order they were decided.
        with self._publish_lock:
            self._publish_outcome_locked(outcome)

    def _publish_outcome_locked(self, outcome: PlanOutcome) -> None:
        stamp = self._now()
        if outcome.state == SUCCEEDED:
            # Plan before status: whoever waits for `succeeded` finds the plan already latched.
            self._footsteps_publisher.publish(messages.footstep_plan(outcome, stamp))
            self._com_publisher.publish(messages.com_trajectory(outcome, stamp))
            self._path_publisher.publish(messages.com_path(outcome, stamp, self._com_path_stride))
            self._plan_markers_publisher.publish(messages.plan_markers(outcome, stamp))
        self._status_publisher.publish(messages.planner_status(outcome, stamp))
        line = f"task {outcome.job_id} {outcome.state}: {outcome.detail.splitlines()[0] if outcome.detail else ''}"
        # rclpy requires one severity per call site, hence two calls.
        if outcome.state in (PLANNING, SUCCEEDED):
            self.get_logger().info(line)
        else:
            self.get_logger().warning(line)

    def destroy_node(self) -> None:
        """Kill the planning worker processes with the node."""
        self._worker.close()
        super().destroy_node()


def replan_start_from_boundary(boundary: StepBoundary) -> ReplanStart:
    """ReplanStart of a StepBoundary message: p_0 on the CoM line beside the foot that touches down."""

    stance = boundary.stance_position
    return ReplanStart(
        position_xy=start_contact_xy((stance.x, stance.y), boundary.heading_rad, boundary.stance_foot),
        heading_rad=float(boundary.heading_rad),
        com_height_m=float(boundary.com_height_m),
        com_speed_mps=float(boundary.com_speed_mps),
        first_foot=int(boundary.stance_foot),
        touchdown_index=int(boundary.touchdown_index),
    )


def main(args=None) -> int:
    """Run the planner node until SIGINT/SIGTERM."""

    exit_if_help_requested("planner_node", __doc__, None if args is None else list(args)[1:])
    stop_requested = install_stop_handlers()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    try:
        try:
            node = PlannerNode()
        except (LtlPlannerError, LtlLocomotionError) as error:
            print(f"planner_node: cannot start: {error}", file=sys.stderr)
            return 2
        # Single-threaded on purpose: every callback is bounded (the search runs in a worker
        # process), all share one mutually exclusive group anyway, and MultiThreadedExecutor's
        # spin_once returns before its pool has taken the message, so the loop re-waits on a
        # still-ready subscription and busy-spins (seen: 100 % CPU and 6x slower answers).
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        try:
            while not stop_requested.is_set() and rclpy.ok():
                executor.spin_once(timeout_sec=STOP_POLL_PERIOD_S)
        except ExternalShutdownException:
            pass
        finally:
            node.destroy_node()
            executor.shutdown(timeout_sec=1.0)
    finally:
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
