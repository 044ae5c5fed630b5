"""The one ``main`` of the project's take-loop nodes (sim_node, controller_node, task_monitor).

Each of them runs its own WaitSet take loop instead of an executor, stops on SIGINT/SIGTERM
through a polled flag, and refuses to start on invalid configuration with exit code 2 and one
line naming the problem (never a traceback). Only what differs is passed in.
"""

import sys
import time
from typing import Callable, Optional, Sequence, Tuple, Type

import rclpy
from rclpy.duration import Duration
from rclpy.signals import SignalHandlerOptions

from ltl_locomotion.node_help import exit_if_help_requested
from ltl_locomotion.stop_signals import install_stop_handlers

#: Exit code of a node that refused to start on invalid configuration.
EXIT_INVALID_CONFIGURATION = 2

#: How long a stopping node waits for its subscribers to acknowledge what it published [s].
FLUSH_TIMEOUT_S = 2.0


def flush_publishers(node, timeout_s: float = FLUSH_TIMEOUT_S) -> list:
    """Wait until every subscriber acknowledged every sample of ``node``'s reliable publishers.

    A participant that is destroyed drops what DDS has not delivered yet: on a busy machine the
    controller's last command reached the simulator but not the recorder (a tick stepped with a
    command the bag lacks). Waiting for the acknowledgements before destroy_node closes that gap;
    best-effort publishers return at once. Returns the topics still unacknowledged after
    ``timeout_s`` (each also logged as a warning, so a short bag tail is never silent).
    """
    unacknowledged = []
    # One deadline for all of them: a subscriber that died unnoticed (SIGKILL) must not hold up the
    # stop once per topic, past the launcher's SIGINT grace.
    deadline_s = time.monotonic() + timeout_s
    for publisher in list(node.publishers):
        remaining_ns = max(0, int((deadline_s - time.monotonic()) * 1e9))
        if not publisher.wait_for_all_acked(Duration(nanoseconds=remaining_ns)):
            unacknowledged.append(publisher.topic_name)
    if unacknowledged:
        node.get_logger().warning(
            f"stopping with samples on {', '.join(unacknowledged)} not acknowledged by every subscriber within "
            f"{timeout_s} s: a recorder may lack this node's last messages")
    return unacknowledged


def run_take_loop_node(
    node_name: str,
    build_node: Callable[[], "rclpy.node.Node"],
    startup_errors: Tuple[Type[Exception], ...],
    args: Optional[Sequence[str]] = None,
    summary: str = "",
) -> int:
    """Build the node, run its take loop until a stop is requested, and return the exit code.

    ``build_node`` raising one of ``startup_errors`` (the project's configuration errors) is
    reported as ``NODE: cannot start: MESSAGE`` on stderr with exit code 2. The node's ``run()``
    may return an exit code of its own (the simulator does when the controller falls silent);
    ``None`` means 0. ``--help`` before ``--ros-args`` prints ``summary`` and the node's
    parameters and exits 0 without starting anything.
    """
    exit_if_help_requested(node_name, summary, None if args is None else list(args)[1:])
    stop_requested = install_stop_handlers()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    try:
        try:
            node = build_node()
        except startup_errors as error:
            print(f"{node_name}: cannot start: {error}", file=sys.stderr)
            return EXIT_INVALID_CONFIGURATION
        node.stop_requested = stop_requested
        try:
            return node.run() or 0
        finally:
            flush_publishers(node)
            node.destroy_node()
    finally:
        rclpy.try_shutdown()
