"""``ltl_launch``: start the node graph as processes, like ``ros2 launch`` does, and supervise it.

    ltl_launch --env env1 [--task F] [--record PATH.mcap] [--gui] [--until-done] [--timeout SIM_S] [--foxglove]
               [--domain-id N] [--real-time | --no-real-time] [--gait robot_paced|as_planned]
               [--actuation-delay-ticks 0|1]

Each node runs as ``python -m <module> --ros-args -r __node:=NAME -p use_sim_time:=true
--params-file config/params/NAME.yaml [-p ...]``, so the same command line starts it alone.
A required node that dies stops the others and the launcher exits non-zero naming it and its exit
code; SIGINT/SIGTERM stop everything cleanly (SIGINT to the children, wait, then SIGTERM/SIGKILL),
the recorder last so the bag is finalised.

The graph talks on one ROS domain (``--domain-id``, default ``$ROS_DOMAIN_ID`` or 0) and leases it
(ltl_locomotion.ros_domain) for as long as it runs: a second graph of this project started on the
same domain is refused, naming a free one, since the two would otherwise exchange /task, /plan/*
and /clock as if they were one graph.

``--gait`` sets the ``gait`` parameter of sim_node and controller_node together (the two must
agree, docs/graph.md); a ``--param NODE.gait:=...`` after it still overrides one node's.
``--actuation-delay-ticks`` likewise sets ``actuation_delay_ticks`` of both: the delay sim_node
applies and the one controller_node compensates (ltl_locomotion.lockstep).
"""

import argparse
import os
import signal
import sys
import threading
import time

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from ltl_locomotion import graph_contract as graph
from ltl_locomotion.config_paths import node_params_file, resolve_environment
from ltl_locomotion.exceptions import LtlLocomotionError
from ltl_locomotion.launch_watch_node import LaunchWatchNode
from ltl_locomotion.process_supervisor import ProcessSpec, Supervisor
from ltl_locomotion.ros_domain import check_domain_id, holder_pid, lease_free_domain, try_lease
from ltl_locomotion.run_outcome import EXIT_FAILURE, EXIT_SUCCESS, decide
from qp_controller.gait.conversion import GAITS

# Node name -> module whose main() runs it.
NODE_MODULES = {
    "planner_node": "ltl_planner.planner_node",
    "task_monitor": "ltl_planner.task_monitor_node",
    "sim_node": "sim_bridge.sim_node",
    "controller_node": "qp_controller.controller_node",
}
# The nodes whose gait and actuation delay must agree (--gait and --actuation-delay-ticks set both).
GAIT_NODES = ("sim_node", "controller_node")
RECORDER_MODULE = "ltl_locomotion.bag.record"
FOXGLOVE_MODULE = "ltl_locomotion.bag.foxglove_bridge"
# A dead node must be noticed well within the 2 s bound of issue 7.
POLL_PERIOD_S = 0.1
EXIT_INTERRUPTED = 130


def node_command(node_name: str, parameters: dict, module: str | None = None) -> tuple:
    """Return the argv that starts one node alone, with its name, sim time and parameter file."""
    argv = [
        sys.executable,
        "-m",
        module or NODE_MODULES[node_name],
        "--ros-args",
        "-r",
        f"__node:={node_name}",
        "--params-file",
        str(node_params_file(node_name)),
        "-p",
        "use_sim_time:=true",
    ]
    for name, value in parameters.items():
        argv += ["-p", f"{name}:={_ros_argument_value(value)}"]
    return tuple(argv)


def _ros_argument_value(value) -> str:
    # -p values are parsed as YAML: booleans lower-case, strings quoted so "!" or ":" survive.
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    escaped = str(value).replace("'", "''")
    return f"'{escaped}'"


def _parsed_value(text: str):
    # Numbers and booleans keep their type (a ROS parameter's type is fixed at declaration).
    lowered = text.strip().lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def build_graph(options: argparse.Namespace, domain_id: int = 0) -> list:
    """Return the ProcessSpecs of the graph the options ask for, in start order, on ``domain_id``."""
    environment_path = resolve_environment(options.env)
    child_environment = _child_environment(domain_id)
    per_node_parameters = {
        "planner_node": {"environment": str(environment_path)},
        "task_monitor": {"environment": str(environment_path)},
        "sim_node": {"environment": str(environment_path), "gui": bool(options.gui),
                     "real_time": bool(options.gui if options.real_time is None else options.real_time)},
        "controller_node": {"environment": str(environment_path)},
    }
    for name, value in (("gait", options.gait), ("actuation_delay_ticks", options.actuation_delay_ticks)):
        if value is not None:
            for node_name in GAIT_NODES:
                per_node_parameters[node_name][name] = value
    for override in options.param:
        node_name, _, assignment = override.partition(".")
        name, separator, value = assignment.partition(":=")
        if node_name not in per_node_parameters or not name or not separator:
            raise LtlLocomotionError(
                f"--param {override!r} is not NODE.NAME:=VALUE with NODE one of {sorted(per_node_parameters)}; "
                "fix: e.g. --param sim_node.command_timeout_s:=0.02"
            )
        per_node_parameters[node_name][name] = _parsed_value(value)
    selected = options.nodes.split(",") if options.nodes else list(NODE_MODULES)
    unknown = [name for name in selected if name not in NODE_MODULES]
    if unknown:
        raise LtlLocomotionError(
            f"--nodes names {unknown}, not nodes of the graph; fix: choose among {sorted(NODE_MODULES)}"
        )
    specs = []
    if options.record:
        # Started first and stopped last so it holds every message of the run.
        specs.append(
            ProcessSpec(
                name="recorder",
                argv=(sys.executable, "-m", RECORDER_MODULE, "--output", options.record, "--ros-args",
                      "-r", "__node:=recorder", "-p", "use_sim_time:=true"),
                stop_last=True,
                environment=child_environment,
            )
        )
    if options.foxglove:
        specs.append(
            ProcessSpec(
                name="foxglove_bridge",
                argv=(sys.executable, "-m", FOXGLOVE_MODULE, "--ros-args", "-r", "__node:=foxglove_bridge"),
                required=False,
                environment=child_environment,
            )
        )
    for node_name in NODE_MODULES:
        if node_name in selected:
            specs.append(
                ProcessSpec(
                    name=node_name,
                    argv=node_command(node_name, per_node_parameters[node_name]),
                    environment=child_environment,
                )
            )
    return specs


def _child_environment(domain_id: int) -> dict:
    environment = dict(os.environ)
    environment["ROS_DOMAIN_ID"] = str(domain_id)
    # Children write into pipes; unbuffered output keeps their lines in step with each other.
    environment["PYTHONUNBUFFERED"] = "1"
    # Nodes ask for SIGTERM when this process dies (ltl_locomotion.stop_signals).
    environment["LTL_LAUNCH_PARENT_PID"] = str(os.getpid())
    # One BLAS/OpenMP thread per process: with several numeric processes on few cores, spinning
    # BLAS worker threads starve the 1 kHz lockstep (measured: ~150 ms ticks without this).
    for variable in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        environment.setdefault(variable, "1")
    return environment


def parse_arguments(argv: list | None) -> argparse.Namespace:
    """Parse the ltl_launch command line."""
    parser = argparse.ArgumentParser(prog="ltl_launch", description=__doc__.split("\n\n")[0])
    parser.add_argument("--env", default="env1", help="environment name in config/environments, or a path")
    parser.add_argument("--task", default=None, help="LTL formula sent on /task once the planner is up")
    parser.add_argument("--record", default=None, metavar="PATH.mcap", help="record every topic into this bag")
    parser.add_argument("--gui", action="store_true", help="open the PyBullet GUI (paced to real time)")
    parser.add_argument("--real-time", dest="real_time", action="store_true", default=None,
                        help="pace simulated time to the wall clock (default with --gui)")
    parser.add_argument("--no-real-time", dest="real_time", action="store_false",
                        help="with --gui: run as fast as the machine allows")
    parser.add_argument("--until-done", action="store_true", help="exit when the task is satisfied or fails")
    parser.add_argument("--timeout", type=float, default=0.0, metavar="SIM_SECONDS",
                        help="with --until-done: fail after this much simulation time (0: none)")
    parser.add_argument("--plan-timeout", type=float, default=120.0, metavar="WALL_SECONDS",
                        help="with --until-done: fail when no plan has succeeded after this wall time")
    parser.add_argument("--foxglove", action="store_true", help="serve the graph on ws://127.0.0.1:8765")
    parser.add_argument("--gait", choices=GAITS, default=None,
                        help="the gait of both sim_node and controller_node (default: their parameter files')")
    parser.add_argument("--actuation-delay-ticks", type=int, choices=(0, 1), default=None,
                        help="ticks from a state to the tick that applies its command, for both sim_node and "
                             "controller_node (default: their parameter files', 0)")
    parser.add_argument("--param", action="append", default=[], metavar="NODE.NAME:=VALUE",
                        help="override one node parameter (repeatable), e.g. sim_node.command_timeout_s:=0.02")
    parser.add_argument("--nodes", default=None, help="debugging: start only these nodes, comma-separated")
    parser.add_argument("--sigint-timeout", type=float, default=5.0, help="seconds between SIGINT and SIGTERM")
    parser.add_argument("--domain-id", type=int, default=None, metavar="N",
                        help="ROS domain of the graph (default: $ROS_DOMAIN_ID, else 0); graphs on different "
                             "domains do not hear each other")
    parser.add_argument("--allow-shared-domain", action="store_true",
                        help="start even if another ltl_launch graph holds the domain (to join it on purpose)")
    return parser.parse_args(argv)


def graph_domain_id(options: argparse.Namespace) -> int:
    """The domain the graph talks on: --domain-id, else $ROS_DOMAIN_ID, else 0.

    Raises:
        LtlLocomotionError: the value is not an integer in the usable range.
    """
    if options.domain_id is not None:
        return check_domain_id(options.domain_id)
    text = os.environ.get("ROS_DOMAIN_ID", "").strip()
    if not text:
        return 0
    if not text.isdigit():
        raise LtlLocomotionError(f"ROS_DOMAIN_ID={text!r} is not an integer; fix: unset it or set it to 0..101")
    return check_domain_id(int(text))


def _lease_domain(options: argparse.Namespace, domain_id: int):
    """The lease of the graph's domain, None when shared on purpose; raises when another graph holds it."""
    lease = try_lease(domain_id)
    if lease is not None or options.allow_shared_domain:
        return lease
    pid = holder_pid(domain_id)
    free = lease_free_domain(exclude=[domain_id])
    suggestion = free.domain_id
    free.release()
    raise LtlLocomotionError(
        f"ROS domain {domain_id} is in use by another ltl_launch graph on this machine"
        f"{f' (pid {pid})' if pid else ''}; the two would exchange /task, /plan/* and /clock; "
        f"fix: --domain-id {suggestion} (free now), or --allow-shared-domain to join it on purpose"
    )


def main(argv: list | None = None) -> int:
    """Run the graph until Ctrl-C, a required node's death, or (with --until-done) the task's verdict."""
    options = parse_arguments(argv)
    try:
        domain_id = graph_domain_id(options)
        specs = build_graph(options, domain_id)
        lease = _lease_domain(options, domain_id)
    except LtlLocomotionError as error:
        print(f"ltl_launch: {error}", file=sys.stderr)
        return 2

    stop_requested = threading.Event()
    received_signals = []

    def _on_signal(signal_number, _frame):
        # Set once: a second signal inside the first one's Event.set would wait on its own lock.
        first = not received_signals
        received_signals.append(signal_number)
        if first:
            stop_requested.set()

    signal.signal(signal.SIGINT, _on_signal)
    signal.signal(signal.SIGTERM, _on_signal)

    supervisor = Supervisor(specs)
    started_at = time.monotonic()
    supervisor.start()
    supervisor.log(f"[INFO] [launch]: ROS domain {domain_id}")
    watcher = _start_watcher(options, domain_id) if (options.task is not None or options.until_done) else None
    exit_code = EXIT_SUCCESS
    try:
        while not stop_requested.is_set():
            death = supervisor.first_required_death(supervisor.poll_exits())
            if death is not None:
                print(f"ltl_launch: required node {death.describe()}; stopping the graph", file=sys.stderr)
                exit_code = death.exit_code if death.exit_code > 0 else EXIT_FAILURE
                break
            if watcher is not None and options.until_done:
                outcome = decide(watcher.node.observation(), options.timeout,
                                 plan_wait_s=time.monotonic() - started_at, plan_timeout_s=options.plan_timeout)
                if outcome is not None:
                    print(outcome.summary, flush=True)
                    exit_code = outcome.exit_code
                    break
            stop_requested.wait(POLL_PERIOD_S)
        else:
            supervisor.log(f"[INFO] [launch]: signal {signal.Signals(received_signals[0]).name} received, stopping")
            exit_code = EXIT_INTERRUPTED if received_signals[0] == signal.SIGINT else EXIT_SUCCESS
    finally:
        if watcher is not None:
            watcher.close()
        supervisor.stop(sigint_timeout_s=options.sigint_timeout)
        if lease is not None:
            lease.release()
    return exit_code


class _Watcher:
    """The LaunchWatchNode spinning in a thread of its own rclpy context."""

    def __init__(self, initial_task: str | None, readers: tuple, domain_id: int):
        self._rclpy = rclpy
        # Our own SIGINT handler orders the shutdown; rclpy must not install one.
        rclpy.init(args=[], domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
        self.node = LaunchWatchNode(initial_task, readers)
        self._executor = SingleThreadedExecutor()
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, name="ltl_launch-watch", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            self._executor.spin()
        except ExternalShutdownException:
            pass

    def close(self) -> None:
        """Stop spinning and shut the context down."""
        self._executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self._rclpy.try_shutdown()
        self._thread.join(timeout=2.0)


# With --record, the recorder must hear these before the task starts the run.
RECORDED_BEFORE_START = (
    graph.TASK, graph.SIM_STATE, graph.CLOCK, graph.JOINT_STATES, graph.SIM_ODOM, graph.SIM_COM,
    graph.CONTROLLER_EFFORT, graph.CONTROLLER_DIAGNOSTICS, graph.SIM_DIAGNOSTICS, graph.PLANNER_STATUS,
    graph.PLAN_FOOTSTEPS, graph.PLAN_COM_TRAJECTORY, graph.TASK_PROGRESS, graph.PLANNER_ENVIRONMENT,
)


def watched_readers(options: argparse.Namespace) -> tuple:
    """(topic, node) subscriptions the launcher waits for before it sends the task: the planner's
    /task, and with --record the recorder on every topic of RECORDED_BEFORE_START that a started
    node publishes (/task, published by the launcher itself, always)."""
    readers = [(graph.TASK.name, "planner_node")]
    if options.record:
        selected = options.nodes.split(",") if options.nodes else list(NODE_MODULES)
        readers += [(topic.name, "recorder") for topic in RECORDED_BEFORE_START
                    if topic.publisher is None or topic.publisher in selected]
    return tuple(readers)


def _start_watcher(options: argparse.Namespace, domain_id: int) -> _Watcher:
    return _Watcher(options.task, watched_readers(options), domain_id)


if __name__ == "__main__":
    sys.exit(main())
