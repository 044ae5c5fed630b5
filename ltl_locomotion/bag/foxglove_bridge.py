"""``ltl_foxglove_bridge``: serve the live ROS graph to Foxglove over WebSocket.

    ltl_foxglove_bridge [--host 127.0.0.1] [--port 8765] [--topics T ...] [--exclude-topics REGEX]
                        [--ros-args -r __node:=foxglove_bridge -p use_sim_time:=true]

Open Foxglove, "Open connection", Foxglove WebSocket, ws://127.0.0.1:8765. Needs the PyPI
package foxglove-sdk (pinned 0.30.3).
"""

import argparse
import re
import signal
import sys
from typing import List, Optional

import rclpy
from rclpy.signals import SignalHandlerOptions

from ltl_locomotion.bag.command_line import split_ros_args
from ltl_locomotion.bag.graph_subscriber_node import TopicSelection

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8765


def build_parser() -> argparse.ArgumentParser:
    """The command line of ltl_foxglove_bridge."""
    parser = argparse.ArgumentParser(prog="ltl_foxglove_bridge", description=__doc__.split("\n\n")[0])
    parser.add_argument("--host", default=DEFAULT_HOST, help="address to listen on")
    parser.add_argument("--port", type=int, default=DEFAULT_PORT, help="TCP port (0 = any free port)")
    parser.add_argument("--topics", nargs="+", default=[], help="serve only these topics (default: all)")
    parser.add_argument("--exclude-topics", default=None, help="skip topics matching this regular expression")
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    """Entry point of the bridge; returns the exit code (2 on bad arguments or missing package)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        import foxglove  # noqa: PLC0415 (optional: foxglove-sdk, only this command needs it)
    except ImportError:
        print("ltl_foxglove_bridge: error: the Python package 'foxglove' is missing; "
              "install it with: .venv/bin/pip install foxglove-sdk==0.30.3", file=sys.stderr)
        return 2
    # The node module stands on foxglove-sdk too: imported once the package is known to be there.
    from ltl_locomotion.bag.foxglove_bridge_node import FoxgloveBridgeNode  # noqa: PLC0415 (optional: foxglove-sdk)

    tool_argv, ros_argv = split_ros_args(argv)
    args = build_parser().parse_args(tool_argv)
    if args.exclude_topics is not None:
        try:
            re.compile(args.exclude_topics)
        except re.error as error:
            print(f"ltl_foxglove_bridge: error: --exclude-topics '{args.exclude_topics}' is not a valid "
                  f"regular expression ({error}); quote it and fix the pattern", file=sys.stderr)
            return 2
    context = foxglove.Context()
    stop_requested = []
    rclpy.init(args=["ltl_foxglove_bridge", *ros_argv], signal_handler_options=SignalHandlerOptions.NO)
    node = FoxgloveBridgeNode(TopicSelection(topics=tuple(args.topics), exclude_regex=args.exclude_topics), context)
    try:
        server = foxglove.start_server(name="ltl_locomotion", host=args.host, port=args.port, context=context,
                                       server_listener=node.server_listener())
    except RuntimeError as error:
        print(f"ltl_foxglove_bridge: error: cannot listen on {args.host}:{args.port} ({error}); "
              "stop the other server on that port or pass --port", file=sys.stderr)
        node.destroy_node()
        rclpy.try_shutdown()
        return 2
    signal.signal(signal.SIGINT, lambda signum, _frame: stop_requested.append(signum))
    signal.signal(signal.SIGTERM, lambda signum, _frame: stop_requested.append(signum))
    # The port line is parsed by tests and tools started with --port 0.
    print(f"foxglove_bridge: listening on ws://{args.host}:{server.port}", flush=True)
    try:
        node.subscriber.spin_until(lambda: bool(stop_requested), every_loop=node.replay_latched)
    finally:
        server.stop()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
