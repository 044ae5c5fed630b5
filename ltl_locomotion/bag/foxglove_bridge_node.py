"""The ``foxglove_bridge`` node: every topic of the graph, live, on a Foxglove WebSocket server.

Topics are discovered and taken raw exactly as the recorder does (graph_subscriber_node);
each becomes a foxglove-sdk channel with the ``ros2msg`` schema and ``cdr`` encoding, fed
the serialized bytes as received, so Foxglove decodes them itself and nothing is converted.
"""

from typing import Dict, List

import foxglove
from rclpy.node import Node

from ltl_locomotion.bag.graph_subscriber_node import RawGraphSubscriber, TopicSelection
from ltl_locomotion.bag.message_definitions import MESSAGE_ENCODING, SCHEMA_ENCODING, load_message_definition
from ltl_locomotion.bag.qos_profiles import QosProfile, encode_offered_qos_profiles


class FoxgloveBridgeNode(Node):
    """Subscribes raw to the graph and logs each message to its Foxglove channel."""

    def __init__(self, selection: TopicSelection, context: "foxglove.Context", node_name: str = "foxglove_bridge"):
        super().__init__(node_name)
        self._foxglove_context = context
        self._channels: Dict[str, "foxglove.Channel"] = {}
        self.subscriber = RawGraphSubscriber(self, selection, self._on_new_topic, self._on_message)

    def _on_new_topic(self, topic: str, type_name: str, offers: List[QosProfile]) -> None:
        definition = load_message_definition(type_name)
        self._channels[topic] = foxglove.Channel(
            topic,
            schema=foxglove.Schema(name=type_name, encoding=SCHEMA_ENCODING, data=definition.text.encode("utf-8")),
            message_encoding=MESSAGE_ENCODING,
            context=self._foxglove_context,
            metadata={"offered_qos_profiles": encode_offered_qos_profiles(offers), "topic_type_hash": definition.type_hash},
        )
        self.get_logger().info(f"serving '{topic}' ({type_name})")

    def _on_message(self, topic: str, data: bytes, receive_time_ns: int, _source_time_ns: int) -> None:
        self._channels[topic].log(data, log_time=receive_time_ns)
