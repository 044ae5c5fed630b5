"""``ltl_replay``: republish a bag with its original timing and QoS, like ``ros2 bag play``.

    ltl_replay BAG [--rate R] [--loop] [--topics T ...] [--exclude-topics REGEX]
               [--clock [HZ]] [--start-offset S] [--start-paused] [--playback-duration S]
               [--delay S] [--wait-for-subscribers TIMEOUT_S] [--remap FROM:=TO ...]

In a terminal: space pauses and resumes, the right arrow plays the next message while paused.
Bad input (missing file, not an MCAP, bad regex, bad remap, bad number) prints one error line
naming the value and the fix and exits with code 2.
"""

import argparse
import signal
import sys
from typing import List, Optional

import rclpy
from rclpy.signals import SignalHandlerOptions

from ltl_locomotion.bag.command_line import split_ros_args
from ltl_locomotion.bag.exceptions import BagError
from ltl_locomotion.bag.keyboard import TerminalKeyboard
from ltl_locomotion.bag.playback_schedule import (
    PlaybackOptions,
    check_options,
    check_topics_exist,
    parse_remap,
    select_messages,
    topic_selected,
)
from ltl_locomotion.bag.reader import check_bag_path, iter_raw_messages, read_topics
from ltl_locomotion.bag.replay_node import ReplayNode

DEFAULT_CLOCK_HZ = 40.0  # ros2 bag play --clock default


class _OneLineParser(argparse.ArgumentParser):
    """argparse that reports a bad argument on one line, with the fix, and exits 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}; see '{self.prog} --help'\n")


def build_parser() -> argparse.ArgumentParser:
    """The command line of ltl_replay."""
    parser = _OneLineParser(prog="ltl_replay", description=__doc__.split("\n\n")[0])
    parser.add_argument("bag", help="the .mcap file to play")
    parser.add_argument("--rate", "-r", type=float, default=1.0, help="playback rate (2 = twice as fast)")
    parser.add_argument("--loop", "-l", action="store_true", help="play the bag again and again")
    parser.add_argument("--topics", nargs="+", default=[], help="play only these topics")
    parser.add_argument("--exclude-topics", default=None, help="skip topics matching this regular expression")
    parser.add_argument(
        "--clock", nargs="?", type=float, const=DEFAULT_CLOCK_HZ, default=None, metavar="HZ",
        help=f"publish /clock at HZ (default {DEFAULT_CLOCK_HZ:g}) with the bag time",
    )
    parser.add_argument("--start-offset", type=float, default=0.0, help="start this many seconds into the bag")
    parser.add_argument("--start-paused", action="store_true", help="start paused (space resumes)")
    parser.add_argument("--playback-duration", type=float, default=None, help="play only this many bag seconds")
    parser.add_argument("--delay", "-d", type=float, default=0.0,
                        help="wait this many seconds before playing (discovery)")
    parser.add_argument(
        "--wait-for-subscribers", type=float, default=None, metavar="TIMEOUT_S",
        help="before playing, wait up to TIMEOUT_S for every topic to have a matched subscriber",
    )
    parser.add_argument("--remap", "-m", action="append", default=[], metavar="FROM:=TO",
                        help="publish topic FROM on TO")
    return parser


def options_from_args(args: argparse.Namespace):
    """Validated PlaybackOptions from parsed arguments (raises PlaybackArgumentError)."""

    remaps = dict(parse_remap(value) for value in args.remap)
    options = PlaybackOptions(
        rate=args.rate,
        loop=args.loop,
        topics=tuple(args.topics),
        exclude_regex=args.exclude_topics,
        clock_hz=args.clock,
        start_offset_s=args.start_offset,
        start_paused=args.start_paused,
        playback_duration_s=args.playback_duration,
        delay_s=args.delay,
        remaps=remaps,
    )
    check_options(options)
    return options


#: How long the end of a replay waits for reliable subscribers to acknowledge its last messages [s].
ACKNOWLEDGE_TIMEOUT_S = 5.0


def main(argv: Optional[List[str]] = None) -> int:
    """Entry point of ltl_replay; returns the exit code (2 on bad input)."""

    argv = list(sys.argv[1:] if argv is None else argv)

    tool_argv, ros_argv = split_ros_args(argv)
    args = build_parser().parse_args(tool_argv)
    try:
        options = options_from_args(args)
        check_bag_path(args.bag)
        topics = read_topics(args.bag)
        check_topics_exist(options.topics, topics)
        messages, start_time_ns = select_messages(iter_raw_messages(args.bag), options)
    except BagError as error:
        print(f"ltl_replay: error: {error}", file=sys.stderr)
        return 2
    selected_topics = {name: info for name, info in topics.items() if topic_selected(name, options)}

    stop_requested = []
    rclpy.init(args=["ltl_replay", *ros_argv], signal_handler_options=SignalHandlerOptions.NO)
    signal.signal(signal.SIGINT, lambda signum, _frame: stop_requested.append(signum))
    signal.signal(signal.SIGTERM, lambda signum, _frame: stop_requested.append(signum))
    try:
        node = ReplayNode(selected_topics, options)
    except BagError as error:
        print(f"ltl_replay: error: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    logger = node.get_logger()
    logger.info(f"playing {len(messages)} messages on {len(selected_topics)} topics from '{args.bag}' at rate "
                f"{options.rate:g}")
    try:
        with TerminalKeyboard() as keyboard:
            if keyboard.active:
                logger.info("keys: space = pause/resume, right arrow = next message while paused")
            if args.wait_for_subscribers is not None:
                unmatched = node.wait_for_subscribers(args.wait_for_subscribers, lambda: bool(stop_requested))
                if unmatched:
                    logger.warning(f"no subscriber after {args.wait_for_subscribers:g} s on: {', '.join(unmatched)}")
            if options.delay_s > 0:
                keyboard.poll(options.delay_s)
            node.play(messages, start_time_ns, keyboard, lambda: bool(stop_requested), on_state=logger.info)
            # Reliable samples still in flight when the process exits are lost (seen: the last
            # message of a bag missing at the subscriber): wait until every reader acknowledged.
            unacknowledged = node.wait_for_acknowledgements(timeout_s=ACKNOWLEDGE_TIMEOUT_S)
            if unacknowledged:
                logger.warning(f"not acknowledged by every subscriber within {ACKNOWLEDGE_TIMEOUT_S:g} s: "
                               f"{', '.join(unacknowledged)}")
    finally:
        logger.info(f"published {node.published_count} messages")
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
