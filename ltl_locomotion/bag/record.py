"""``ltl_record``: record the ROS graph into one rosbag2-compatible MCAP file.

    ltl_record --output runs/run.mcap [--topics /a /b] [--exclude-topics REGEX]
               [--compression zstd|lz4|none] [--ros-args -r __node:=recorder -p use_sim_time:=true]

Without --topics every topic discovered in the graph is recorded, including topics that
appear later. SIGINT and SIGTERM finalise the bag (metadata record and summary); a bag
whose recorder was killed with SIGKILL still holds every chunk flushed before the kill.
"""

import argparse
import re
import signal
import sys
from typing import List, Optional

import rclpy
from rclpy.signals import SignalHandlerOptions

from ltl_locomotion.bag.bag_writer import COMPRESSIONS, BagWriter, BagWriterConfig
from ltl_locomotion.bag.command_line import split_ros_args
from ltl_locomotion.bag.exceptions import BagError, PlaybackArgumentError
from ltl_locomotion.bag.graph_subscriber_node import TopicSelection
from ltl_locomotion.bag.recorder_node import BagWriterThread, RecorderConfig, RecorderNode

# The recorder wakes at most 100 times a second of wall time: at 1 kHz it woke ~15 times per tick.
TAKE_PERIOD_S = 0.01


def build_parser() -> argparse.ArgumentParser:
    """The command line of ltl_record (ROS arguments are stripped before parsing)."""
    parser = argparse.ArgumentParser(prog="ltl_record", description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", "-o", required=True, help="path of the .mcap file to write")
    parser.add_argument("--topics", nargs="+", default=[], help="record only these topics (default: all)")
    parser.add_argument("--exclude-topics", default=None, help="skip topics matching this regular expression")
    parser.add_argument("--compression", default="zstd", choices=sorted(COMPRESSIONS), help="chunk compression")
    parser.add_argument("--chunk-size", type=int, default=1024 * 1024, help="uncompressed chunk size [B]")
    parser.add_argument("--flush-period", type=float, default=0.5, help="chunk flush period [s]")
    parser.add_argument("--take-period", type=_seconds_at_least_zero, default=TAKE_PERIOD_S,
                        help="after taking messages, wait this long before the next take [s]: one wake-up per "
                             f"period instead of one per message (default {TAKE_PERIOD_S}; 0: take each at once)")
    return parser


def _seconds_at_least_zero(text: str) -> float:
    value = float(text)
    if not value >= 0.0:
        raise argparse.ArgumentTypeError(f"{text!r} is not >= 0 s; fix: give a period in seconds such as 0.01")
    return value


def _validated_regex(value: Optional[str]) -> Optional[str]:
    if value is None:
        return None
    try:
        re.compile(value)
    except re.error as error:
        raise PlaybackArgumentError(
            "--exclude-topics", value, f"is not a valid regular expression ({error})", "quote it and fix the pattern"
        ) from error
    return value


def main(argv: Optional[List[str]] = None) -> int:
    """Entry point of ltl_record; returns the exit code (2 on bad arguments)."""

    argv = list(sys.argv[1:] if argv is None else argv)
    tool_argv, ros_argv = split_ros_args(argv)
    args = build_parser().parse_args(tool_argv)
    try:
        selection = TopicSelection(topics=tuple(args.topics), exclude_regex=_validated_regex(args.exclude_topics))
        writer_config = BagWriterConfig(chunk_size_bytes=args.chunk_size, compression=args.compression)
        writer = BagWriter(args.output, writer_config)
    except (BagError, OSError) as error:
        print(f"ltl_record: error: {error}", file=sys.stderr)
        return 2
    config = RecorderConfig(args.output, selection, writer_config, flush_period_s=args.flush_period)
    writer_thread = BagWriterThread(writer, config.flush_period_s)
    stop_requested = []

    def request_stop(signum, _frame):
        stop_requested.append(signum)

    # Our own handlers: rclpy's would shut the context down under the take loop.
    rclpy.init(args=["ltl_record", *ros_argv], signal_handler_options=SignalHandlerOptions.NO)
    signal.signal(signal.SIGINT, request_stop)
    signal.signal(signal.SIGTERM, request_stop)
    node = RecorderNode(config, writer_thread)
    writer_thread.start()
    node.get_logger().info(f"recording to '{args.output}'")
    try:
        node.subscriber.spin_until(lambda: bool(stop_requested), take_period_s=args.take_period)
        node.subscriber.drain()
    finally:
        writer_thread.stop_and_finish()
        lost = node.subscriber.messages_lost
        node.get_logger().info(
            f"bag '{args.output}' finished: {writer.message_count} messages on "
            f"{len(node.subscriber.subscribed_topics)} topics, {sum(lost.values())} lost "
            "(gaps in the publishers' sequence numbers)"
        )
        for topic, count in sorted(lost.items()):
            node.get_logger().warning(f"'{topic}': {count} messages published while recording never reached the bag")
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
