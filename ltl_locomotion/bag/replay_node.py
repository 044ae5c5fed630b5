"""The ``replay`` node: republish a bag's serialized messages with their recorded timing and QoS.

Publishers are created per topic with the profile ``ros2 bag play`` would offer (recorded
reliability, durability, deadline and liveliness). Messages go out as the CDR bytes stored
in the bag (``publish(bytes)``), never decoded. The play loop runs on the calling thread:
no executor is needed because the node only publishes.
"""

import time
from typing import Callable, Dict, List, Optional

from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from ltl_locomotion import graph_contract as graph
from ltl_locomotion.bag.graph_subscriber_node import message_class
from ltl_locomotion.bag.keyboard import PAUSE_TOGGLE, PLAY_NEXT, TerminalKeyboard
from ltl_locomotion.bag.playback_schedule import PlaybackClock, PlaybackOptions, remapped
from ltl_locomotion.bag.qos_profiles import (
    INFINITE_DURATION_NS,
    QosProfile,
    parse_offered_qos_profiles,
    playback_profile,
)
from ltl_locomotion.bag.reader import BagTopic, RawBagMessage

_POLICIES = {
    "history": {"keep_last": HistoryPolicy.KEEP_LAST, "keep_all": HistoryPolicy.KEEP_ALL},
    "reliability": {"reliable": ReliabilityPolicy.RELIABLE, "best_effort": ReliabilityPolicy.BEST_EFFORT},
    "durability": {"volatile": DurabilityPolicy.VOLATILE, "transient_local": DurabilityPolicy.TRANSIENT_LOCAL},
    "liveliness": {"automatic": LivelinessPolicy.AUTOMATIC, "manual_by_topic": LivelinessPolicy.MANUAL_BY_TOPIC},
}


def _duration(duration_ns: int) -> Duration:
    # rclpy treats a zero Duration as "unset" (infinite), which is what the bag's infinity means.
    return Duration(nanoseconds=0 if duration_ns >= INFINITE_DURATION_NS else duration_ns)


def to_rclpy_qos(profile: QosProfile, recorded: List[QosProfile]) -> QoSProfile:
    """The rclpy QoS for a playback profile.

    The depth is the deepest recorded keep_last depth when deeper than rosbag2's default of
    10, so a reliable 1 kHz replay is not overwritten in the writer history.
    """
    depth = max([profile.depth] + [p.depth for p in recorded if p.history == "keep_last"])
    keep_all = recorded and all(p.history == "keep_all" for p in recorded)
    history = HistoryPolicy.KEEP_ALL if keep_all else HistoryPolicy.KEEP_LAST
    return QoSProfile(
        history=history,
        depth=depth,
        reliability=_POLICIES["reliability"].get(profile.reliability, ReliabilityPolicy.RELIABLE),
        durability=_POLICIES["durability"].get(profile.durability, DurabilityPolicy.VOLATILE),
        deadline=_duration(profile.deadline_ns),
        lifespan=_duration(profile.lifespan_ns),
        liveliness=_POLICIES["liveliness"].get(profile.liveliness, LivelinessPolicy.AUTOMATIC),
        liveliness_lease_duration=_duration(profile.liveliness_lease_duration_ns),
        avoid_ros_namespace_conventions=profile.avoid_ros_namespace_conventions,
    )


class ReplayNode(Node):
    """Publishers for the selected topics of a bag, plus /clock when asked for."""

    def __init__(self, topics: Dict[str, BagTopic], options: PlaybackOptions, node_name: str = "replay"):
        super().__init__(node_name)
        self.options = options
        self.publishers_by_topic = {}
        for topic, info in topics.items():
            recorded = parse_offered_qos_profiles(topic, info.offered_qos_profiles)
            qos = to_rclpy_qos(playback_profile(recorded), recorded)
            self.publishers_by_topic[topic] = self.create_publisher(
                message_class(info.type_name), remapped(topic, options.remaps), qos
            )
        self.clock_publisher = None
        if options.clock_hz is not None:
            self.clock_publisher = self.create_publisher(graph.CLOCK.message_type, graph.CLOCK.name,
                                                         QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
        self.published_count = 0

    #: Extra wait after every publisher has matched [s]. DDS discovery is two-sided: our writer
    #: can match a reader before that reader has matched our writer, and a sample sent in between
    #: can be dropped by the reader (seen on a loaded 2-core machine: the first message lost).
    MATCH_SETTLE_S = 0.3

    def wait_for_subscribers(self, timeout_s: float, should_stop: Callable[[], bool]) -> List[str]:
        """Wait until every publisher has a matched subscription; returns the topics still without."""
        deadline = time.monotonic() + timeout_s
        while True:
            unmatched = [topic for topic, pub in self.publishers_by_topic.items() if pub.get_subscription_count() == 0]
            if not unmatched:
                time.sleep(self.MATCH_SETTLE_S)
                return unmatched
            if time.monotonic() >= deadline or should_stop():
                return unmatched
            time.sleep(0.01)

    def wait_for_acknowledgements(self, timeout_s: float) -> List[str]:
        """Wait until reliable readers acknowledged every sample; returns the topics that did not."""
        deadline = time.monotonic() + timeout_s
        unacknowledged = []
        for topic, publisher in self.publishers_by_topic.items():
            remaining_s = max(deadline - time.monotonic(), 0.0)
            if not publisher.wait_for_all_acked(Duration(nanoseconds=int(remaining_s * 1e9))):
                unacknowledged.append(topic)
        return unacknowledged

    def publish_clock(self, bag_time_ns: int) -> None:
        """Publish /clock at the bag time being played."""
        message = Clock()
        message.clock.sec, message.clock.nanosec = divmod(bag_time_ns, 1_000_000_000)
        self.clock_publisher.publish(message)

    def play(
        self,
        messages: List[RawBagMessage],
        start_time_ns: int,
        keyboard: TerminalKeyboard,
        should_stop: Callable[[], bool],
        on_state: Optional[Callable[[str], None]] = None,
    ) -> None:
        """Publish ``messages`` on schedule until done (or forever with --loop) or should_stop()."""
        options = self.options
        clock = PlaybackClock(options.rate, start_time_ns, time.monotonic(), paused=options.start_paused)
        clock_period_s = 1.0 / options.clock_hz if options.clock_hz else None
        next_clock_s = time.monotonic()
        index = 0
        if on_state and options.start_paused:
            on_state("paused")
        while not should_stop():
            now = time.monotonic()
            if index >= len(messages):
                if not options.loop or not messages:
                    return
                index = 0
                clock.jump_to(start_time_ns, now)
                continue
            if clock_period_s is not None and now >= next_clock_s:
                self.publish_clock(clock.bag_time_ns(now))
                next_clock_s = max(next_clock_s + clock_period_s, now)
            message = messages[index]
            due_s = clock.wall_time_s(message.log_time_ns)
            if now >= due_s:
                self.publishers_by_topic[message.topic].publish(message.data)
                self.published_count += 1
                index += 1
                continue
            wait_s = min(due_s - now, 0.05)
            if clock_period_s is not None:
                wait_s = min(wait_s, next_clock_s - now)
            for command in keyboard.poll(max(wait_s, 0.0)):
                now = time.monotonic()
                if command == PAUSE_TOGGLE:
                    if clock.paused:
                        clock.resume(now)
                    else:
                        clock.pause(now)
                    if on_state:
                        on_state("paused" if clock.paused else "playing")
                elif command == PLAY_NEXT and clock.paused and index < len(messages):
                    step = messages[index]
                    self.publishers_by_topic[step.topic].publish(step.data)
                    self.published_count += 1
                    index += 1
                    clock.jump_to(step.log_time_ns, now)
                    if on_state:
                        on_state(f"stepped to {step.topic}")
