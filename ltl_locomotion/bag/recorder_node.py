"""The ``recorder`` node: every selected topic of the graph into one rosbag2-compatible MCAP.

Receiving and writing are split: the main thread only takes serialized messages off the
middleware (graph_subscriber_node) and queues them; a writer thread owns the BagWriter, so
chunk compression never delays a take. The writer flushes a chunk every flush period so a
SIGKILL loses at most that much.
"""

import queue
import threading
import time
from dataclasses import dataclass
from typing import List, Optional

from rclpy.node import Node

from ltl_locomotion.bag.bag_writer import BagWriter, BagWriterConfig
from ltl_locomotion.bag.graph_subscriber_node import RawGraphSubscriber, TopicSelection
from ltl_locomotion.bag.qos_profiles import QosProfile


@dataclass
class RecorderConfig:
    """output_path: the .mcap file; flush_period_s: longest time a message stays in memory [s]."""

    output_path: str
    selection: TopicSelection
    writer: BagWriterConfig
    flush_period_s: float = 0.5
    discovery_period_s: float = 0.25


_STOP = object()


class BagWriterThread:
    """Owns the BagWriter; fed through an unbounded queue by the receiving thread."""

    def __init__(self, writer: BagWriter, flush_period_s: float):
        self._writer = writer
        self._flush_period_s = flush_period_s
        self._queue: "queue.SimpleQueue" = queue.SimpleQueue()
        self._thread = threading.Thread(target=self._run, name="bag_writer", daemon=True)
        self.error: Optional[BaseException] = None

    def start(self) -> None:
        """Start the writer thread."""
        self._thread.start()

    def add_topic(self, topic: str, type_name: str, offers: List[QosProfile]) -> None:
        """Queue a topic registration (it precedes the topic's messages in the queue)."""
        self._queue.put(("topic", topic, type_name, offers))

    def add_message(self, topic: str, data: bytes, receive_time_ns: int, source_time_ns: int) -> None:
        """Queue one message; publish time falls back to receive time without a source stamp."""
        self._queue.put((topic, data, receive_time_ns, source_time_ns or receive_time_ns))

    def _run(self) -> None:
        writer = self._writer
        next_flush = time.monotonic() + self._flush_period_s
        while True:
            try:
                item = self._queue.get(timeout=self._flush_period_s)
            except queue.Empty:
                item = None
            if item is _STOP:
                return
            if item is not None:
                if item[0] == "topic":
                    writer.add_topic(item[1], item[2], item[3])
                else:
                    writer.write(item[0], item[1], item[2], item[3])
            if time.monotonic() >= next_flush:
                writer.flush()
                next_flush = time.monotonic() + self._flush_period_s

    def stop_and_finish(self) -> None:
        """Write everything queued, then the rosbag2 metadata and summary."""
        self._queue.put(_STOP)
        self._thread.join()
        self._writer.finish()


class RecorderNode(Node):
    """Subscribes raw to the graph and records; the caller drives ``spin_until``."""

    def __init__(self, config: RecorderConfig, writer_thread: BagWriterThread, node_name: str = "recorder"):
        super().__init__(node_name)
        self.config = config
        self._writer_thread = writer_thread
        self.subscriber = RawGraphSubscriber(
            self,
            config.selection,
            on_new_topic=self._on_new_topic,
            on_message=writer_thread.add_message,
            discovery_period_s=config.discovery_period_s,
        )

    def _on_new_topic(self, topic: str, type_name: str, offers: List[QosProfile]) -> None:
        self._writer_thread.add_topic(topic, type_name, offers)
        self.get_logger().info(f"recording '{topic}' ({type_name})")
