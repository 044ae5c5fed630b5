"""Raw subscriptions to every topic of the graph, drained by a lean WaitSet + take loop.

Shared by the recorder and the Foxglove bridge. An rclpy executor costs tens of
microseconds of Python per callback and was measured keeping fewer than half of 1 kHz
/joint_states; here one WaitSet holds all subscriptions and every ready subscription is
drained with ``take_message`` until empty, with no callback objects, futures or tasks.
Each subscription requests the QoS its publishers offer, as rosbag2's
``adapt_request_to_offers`` does (reliable / transient local only when all publishers
offer it), with KEEP_ALL history so a reliable publisher is never overwritten before we
take its samples.
"""

import importlib
import re
import time
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Sequence

from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)

from ltl_locomotion.bag.message_definitions import split_type_name
from ltl_locomotion.bag.qos_profiles import INFINITE_DURATION_NS, QosProfile


@dataclass(frozen=True)
class TopicSelection:
    """Which discovered topics to subscribe to.

    topics: exact names (empty = all); exclude_regex: names matching it are skipped;
    include_hidden: also topics whose name has a token starting with '_' (rosbag2 skips them).
    """

    topics: Sequence[str] = ()
    exclude_regex: Optional[str] = None
    include_hidden: bool = False

    def accepts(self, topic: str) -> bool:
        """True when ``topic`` is selected."""
        if self.topics and topic not in self.topics:
            return False
        if self.exclude_regex and re.search(self.exclude_regex, topic):
            return False
        if not self.include_hidden and not self.topics and any(part.startswith("_") for part in topic.split("/")):
            return False
        return True


def message_class(type_name: str):
    """Import the generated Python class of ``pkg/msg/Type``."""
    package, kind, short_name = split_type_name(type_name)
    return getattr(importlib.import_module(f"{package}.{kind}"), short_name)


def _duration_ns(duration) -> int:
    return min(int(duration.nanoseconds), INFINITE_DURATION_NS)


def to_qos_profile(rclpy_qos: QoSProfile) -> QosProfile:
    """Translate an rclpy QoSProfile (as offered by a publisher) to the pure record."""
    return QosProfile(
        history=rclpy_qos.history.name.lower(),
        depth=int(rclpy_qos.depth),
        reliability=rclpy_qos.reliability.name.lower(),
        durability=rclpy_qos.durability.name.lower(),
        deadline_ns=_duration_ns(rclpy_qos.deadline),
        lifespan_ns=_duration_ns(rclpy_qos.lifespan),
        liveliness=rclpy_qos.liveliness.name.lower(),
        liveliness_lease_duration_ns=_duration_ns(rclpy_qos.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(rclpy_qos.avoid_ros_namespace_conventions),
    )


def request_qos_for_offers(offers: List[QosProfile]) -> QoSProfile:
    """The subscription QoS that connects to every publisher and loses nothing."""
    all_reliable = bool(offers) and all(o.reliability == "reliable" for o in offers)
    all_transient_local = bool(offers) and all(o.durability == "transient_local" for o in offers)
    return QoSProfile(
        history=HistoryPolicy.KEEP_ALL,
        depth=1,
        reliability=ReliabilityPolicy.RELIABLE if all_reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if all_transient_local else DurabilityPolicy.VOLATILE,
        liveliness=LivelinessPolicy.AUTOMATIC,
    )


OnNewTopic = Callable[[str, str, List[QosProfile]], None]
OnMessage = Callable[[str, bytes, int, int], None]


class RawGraphSubscriber:
    """Discover topics, subscribe raw, and hand every message to ``on_message``.

    on_new_topic(topic, type_name, offered_profiles) is called once per subscribed topic
    before its first message; on_message(topic, cdr_bytes, receive_time_ns,
    source_time_ns) for each message, source time 0 when the middleware gives none.
    Both run on the thread that calls ``spin_until`` and must be quick (queue the work).
    """

    def __init__(
        self,
        node: Node,
        selection: TopicSelection,
        on_new_topic: OnNewTopic,
        on_message: OnMessage,
        discovery_period_s: float = 0.25,
    ):
        self._node = node
        self._selection = selection
        self._on_new_topic = on_new_topic
        self._on_message = on_message
        self._discovery_period_s = discovery_period_s
        self._subscriptions: Dict[str, object] = {}
        self._skipped: Dict[str, str] = {}
        self._wait_set = None
        self._handles: List[tuple] = []
        self.messages_taken = 0
        # Loss accounting from the DDS publication sequence numbers, per topic with exactly one
        # publisher (with several, their numbers interleave and gaps mean nothing).
        self.messages_lost: Dict[str, int] = {}
        self._last_sequence: Dict[str, int] = {}
        self._single_publisher: Dict[str, bool] = {}

    @property
    def subscribed_topics(self) -> List[str]:
        """Topics subscribed so far."""
        return list(self._subscriptions)

    def discover(self) -> None:
        """Subscribe to every selected topic that has publishers and no subscription yet."""
        own_name = self._node.get_fully_qualified_name()
        for topic, subscription in self._subscriptions.items():
            single = subscription.get_publisher_count() == 1
            if single != self._single_publisher.get(topic):
                # A publisher came or went: its sequence numbers start a new count.
                self._last_sequence.pop(topic, None)
            self._single_publisher[topic] = single
        for topic, types in self._node.get_topic_names_and_types():
            if topic in self._subscriptions or topic in self._skipped or not self._selection.accepts(topic):
                continue
            if len(types) != 1:
                self._skipped[topic] = f"has {len(types)} types {types}"
                self._node.get_logger().warning(f"not subscribing to '{topic}': it {self._skipped[topic]}")
                continue
            publishers = [
                info
                for info in self._node.get_publishers_info_by_topic(topic)
                if f"{info.node_namespace.rstrip('/')}/{info.node_name}" != own_name
            ]
            if not publishers:
                continue  # QoS is adapted to the offers, so wait until a publisher appears.
            offers = [to_qos_profile(info.qos_profile) for info in publishers]
            type_name = types[0]
            try:
                msg_type = message_class(type_name)
            except (ImportError, AttributeError) as error:
                self._skipped[topic] = f"type '{type_name}' cannot be imported ({error})"
                self._node.get_logger().warning(f"not subscribing to '{topic}': {self._skipped[topic]}")
                continue
            self._on_new_topic(topic, type_name, offers)
            subscription = self._node.create_subscription(
                msg_type, topic, lambda _msg: None, request_qos_for_offers(offers), raw=True
            )
            self._subscriptions[topic] = subscription
            self._wait_set = None

    def _rebuild_wait_set(self) -> None:
        self._handles = [(topic, sub.handle, sub.msg_type) for topic, sub in self._subscriptions.items()]
        self._wait_set = _rclpy.WaitSet(len(self._handles), 0, 0, 0, 0, 0, self._node.context.handle)

    def take_ready(self, timeout_s: float) -> int:
        """Wait up to ``timeout_s`` for data, then drain every ready subscription; returns count."""
        if not self._subscriptions:
            time.sleep(timeout_s)
            return 0
        if self._wait_set is None:
            self._rebuild_wait_set()
        wait_set = self._wait_set
        wait_set.clear_entities()
        for _, handle, _ in self._handles:
            wait_set.add_subscription(handle)
        wait_set.wait(int(timeout_s * 1e9))
        ready = wait_set.get_ready_entities("subscription")
        if not ready:
            return 0
        taken = 0
        on_message = self._on_message
        for topic, handle, msg_type in self._handles:
            if handle.pointer not in ready:
                continue
            while True:
                result = handle.take_message(msg_type, True)
                if result is None:
                    break
                data, info = result
                on_message(topic, data, info["received_timestamp"], info.get("source_timestamp", 0))
                taken += 1
                self._count_gap(topic, info.get("publication_sequence_number"))
        self.messages_taken += taken
        return taken

    def _count_gap(self, topic: str, sequence: Optional[int]) -> None:
        # The first sample of a topic may legitimately start late (transient local keeps only the
        # last samples, and the recorder may join mid-run); after it, a skipped number is a loss.
        if sequence is None or not self._single_publisher.get(topic, False):
            return
        last = self._last_sequence.get(topic)
        if last is not None and sequence > last + 1:
            self.messages_lost[topic] = self.messages_lost.get(topic, 0) + (sequence - last - 1)
        if last is None or sequence > last:
            self._last_sequence[topic] = sequence

    def spin_until(self, should_stop: Callable[[], bool], wait_timeout_s: float = 0.05,
                   every_loop: Optional[Callable[[], object]] = None, take_period_s: float = 0.0) -> None:
        """Take messages and rediscover topics every discovery period until should_stop();
        ``every_loop`` (quick) runs once per wait, at most ``wait_timeout_s`` apart.

        ``take_period_s`` > 0: after a take, sleep that long [s] before waiting again, so that one
        wake-up takes what arrived meanwhile (the KEEP_ALL histories keep it) instead of one per
        message; the receive timestamps are DDS's, unchanged by the wait."""
        next_discovery = 0.0
        while not should_stop():
            if every_loop is not None:
                every_loop()
            now = time.monotonic()
            if now >= next_discovery:
                self.discover()
                next_discovery = now + self._discovery_period_s
            taken = self.take_ready(min(wait_timeout_s, max(next_discovery - time.monotonic(), 0.0)))
            if taken and take_period_s > 0.0:
                time.sleep(take_period_s)

    def drain(self) -> int:
        """Take whatever is already queued (used once more at shutdown)."""
        total = 0
        while True:
            taken = self.take_ready(0.0)
            total += taken
            if taken == 0:
                return total
