"""The ``foxglove_bridge`` node: every topic of the graph, live, on a Foxglove WebSocket server.

Topics are discovered and taken raw exactly as the recorder does (graph_subscriber_node);
each becomes a foxglove-sdk channel with the ``ros2msg`` schema and ``cdr`` encoding, fed
the serialized bytes as received, so Foxglove decodes them itself and nothing is converted.

Latched topics (a publisher offers transient local durability: /viz/environment, /plan/*,
/planner/status) reach a client whenever it subscribes, as ROS's own foxglove_bridge does: the
bridge keeps each such topic's last samples (the publishers' offered depth, at most
MAX_LATCHED_SAMPLES) and logs them again when a client subscribes to the channel. The SDK has no
per-client send, so a client already subscribed to that channel receives those samples again too;
for state that is latched (a map, a plan, a status) a repeat is harmless.
"""

import queue
from collections import deque
from typing import Deque, Dict, List, Tuple

import foxglove
from rclpy.node import Node

from ltl_locomotion.bag.graph_subscriber_node import RawGraphSubscriber, TopicSelection
from ltl_locomotion.bag.message_definitions import MESSAGE_ENCODING, SCHEMA_ENCODING, load_message_definition
from ltl_locomotion.bag.qos_profiles import QosProfile, encode_offered_qos_profiles

#: The most samples kept per latched topic for late subscribers [-].
MAX_LATCHED_SAMPLES = 100


class SubscribeListener:
    """foxglove ServerListener: queues each subscribed channel's topic (called on the server's thread)."""

    def __init__(self, subscribed_topics: "queue.SimpleQueue[str]"):
        self._subscribed_topics = subscribed_topics

    def on_subscribe(self, _client, channel) -> None:
        """A client subscribed to ``channel``: its latched samples are to be logged again."""
        self._subscribed_topics.put(channel.topic)


class FoxgloveBridgeNode(Node):
    """Subscribes raw to the graph and logs each message to its Foxglove channel."""

    def __init__(self, selection: TopicSelection, context: "foxglove.Context", node_name: str = "foxglove_bridge"):
        super().__init__(node_name)
        self._foxglove_context = context
        self._channels: Dict[str, "foxglove.Channel"] = {}
        # topic -> its last (cdr bytes, log time [ns]) samples, for the latched topics only.
        self._latched: Dict[str, Deque[Tuple[bytes, int]]] = {}
        # Topics a client subscribed to, queued by the server's thread for the spin thread.
        self._subscribed_topics: "queue.SimpleQueue[str]" = queue.SimpleQueue()
        self.subscriber = RawGraphSubscriber(self, selection, self._on_new_topic, self._on_message)

    def server_listener(self) -> "SubscribeListener":
        """The foxglove ServerListener that tells this node which channels clients subscribe to."""
        return SubscribeListener(self._subscribed_topics)

    def replay_latched(self) -> int:
        """Log the latched samples of every channel subscribed to since the last call; returns how many."""
        replayed = 0
        while True:
            try:
                topic = self._subscribed_topics.get_nowait()
            except queue.Empty:
                return replayed
            for data, log_time_ns in self._latched.get(topic, ()):
                self._channels[topic].log(data, log_time=log_time_ns)
                replayed += 1

    def _on_new_topic(self, topic: str, type_name: str, offers: List[QosProfile]) -> None:
        definition = load_message_definition(type_name)
        self._channels[topic] = foxglove.Channel(
            topic,
            schema=foxglove.Schema(name=type_name, encoding=SCHEMA_ENCODING, data=definition.text.encode("utf-8")),
            message_encoding=MESSAGE_ENCODING,
            context=self._foxglove_context,
            metadata={"offered_qos_profiles": encode_offered_qos_profiles(offers),
                      "topic_type_hash": definition.type_hash},
        )
        latched_depths = [offer.depth for offer in offers if offer.durability == "transient_local"]
        if latched_depths:
            self._latched[topic] = deque(maxlen=min(max(max(latched_depths), 1), MAX_LATCHED_SAMPLES))
        self.get_logger().info(f"serving '{topic}' ({type_name}{', latched' if latched_depths else ''})")

    def _on_message(self, topic: str, data: bytes, receive_time_ns: int, _source_time_ns: int) -> None:
        self._channels[topic].log(data, log_time=receive_time_ns)
        latched = self._latched.get(topic)
        if latched is not None:
            latched.append((data, receive_time_ns))
