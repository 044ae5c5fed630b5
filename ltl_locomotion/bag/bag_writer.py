"""A single-file MCAP writer that produces what rosbag2's MCAP storage plugin writes.

Profile ``ros2``; one schema per type (``pkg/msg/Type``, ``ros2msg``); one channel per topic
(``cdr``) with ``offered_qos_profiles`` and ``topic_type_hash`` metadata; messages with
log time = receive time and publish time = the publisher's source time; chunked and
compressed; on ``finish()`` the ``rosbag2`` metadata record (``serialized_metadata``: the
bag's metadata.yaml, version 9) and the summary. ``flush()`` ends the current chunk and
pushes it to the OS, so a process killed with SIGKILL leaves every flushed chunk readable.
"""

import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import yaml
from mcap.writer import CompressionType, Writer

from ltl_locomotion.bag.exceptions import PlaybackArgumentError, WriterClosedError
from ltl_locomotion.bag.message_definitions import MESSAGE_ENCODING, SCHEMA_ENCODING, load_message_definition
from ltl_locomotion.bag.qos_profiles import QosProfile, encode_offered_qos_profiles, offered_qos_profiles_as_data

ROSBAG2_METADATA_VERSION = 9
ROS_DISTRO = "jazzy"
COMPRESSIONS = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}


@dataclass
class _Topic:
    name: str
    type_name: str
    type_hash: str
    profiles: List[QosProfile]
    channel_id: int
    message_count: int = 0


@dataclass
class BagWriterConfig:
    """chunk_size_bytes: uncompressed size at which a chunk is closed [B];
    compression: 'zstd', 'lz4' or 'none'."""

    chunk_size_bytes: int = 1024 * 1024
    compression: str = "zstd"
    library: str = "ltl_locomotion.bag"
    custom_data: Dict[str, str] = field(default_factory=dict)


class BagWriter:
    """Write one rosbag2-compatible MCAP file; not thread-safe (one writer thread owns it)."""

    def __init__(self, path: str, config: Optional[BagWriterConfig] = None):
        self.config = config or BagWriterConfig()
        if self.config.compression not in COMPRESSIONS:
            raise PlaybackArgumentError(
                "--compression", self.config.compression, f"must be one of {', '.join(COMPRESSIONS)}",
                "pick one of them"
            )
        self.path = path
        directory = os.path.dirname(os.path.abspath(path))
        os.makedirs(directory, exist_ok=True)
        self._stream = open(path, "wb")
        self._writer = Writer(
            self._stream,
            chunk_size=self.config.chunk_size_bytes,
            compression=COMPRESSIONS[self.config.compression],
        )
        self._writer.start(profile="ros2", library=self.config.library)
        self._schema_ids: Dict[str, int] = {}
        self._topics: Dict[str, _Topic] = {}
        self._sequence = 0
        self._first_log_time_ns: Optional[int] = None
        self._last_log_time_ns: Optional[int] = None
        self._finished = False

    @property
    def message_count(self) -> int:
        """Messages written so far [-]."""
        return self._sequence

    def has_topic(self, topic: str) -> bool:
        """True once add_topic registered ``topic``."""
        return topic in self._topics

    def add_topic(self, topic: str, type_name: str, offered_profiles: List[QosProfile]) -> None:
        """Register a topic: its schema (once per type) and its channel with rosbag2 metadata."""
        if self._finished:
            raise WriterClosedError(self.path)
        if topic in self._topics:
            return
        definition = load_message_definition(type_name)
        schema_id = self._schema_ids.get(type_name)
        if schema_id is None:
            schema_id = self._writer.register_schema(
                name=type_name, encoding=SCHEMA_ENCODING, data=definition.text.encode("utf-8")
            )
            self._schema_ids[type_name] = schema_id
        channel_id = self._writer.register_channel(
            topic=topic,
            message_encoding=MESSAGE_ENCODING,
            schema_id=schema_id,
            metadata={
                "offered_qos_profiles": encode_offered_qos_profiles(offered_profiles),
                "topic_type_hash": definition.type_hash,
            },
        )
        self._topics[topic] = _Topic(topic, type_name, definition.type_hash, list(offered_profiles), channel_id)

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int) -> None:
        """Append one CDR-serialized message of a registered topic (times in [ns] since epoch)."""
        if self._finished:
            raise WriterClosedError(self.path)
        entry = self._topics[topic]
        self._writer.add_message(
            channel_id=entry.channel_id,
            log_time=log_time_ns,
            data=data,
            publish_time=publish_time_ns,
            sequence=self._sequence,
        )
        self._sequence += 1
        entry.message_count += 1
        if self._first_log_time_ns is None or log_time_ns < self._first_log_time_ns:
            self._first_log_time_ns = log_time_ns
        if self._last_log_time_ns is None or log_time_ns > self._last_log_time_ns:
            self._last_log_time_ns = log_time_ns

    def flush(self) -> None:
        """Close the current chunk and hand it to the OS (the price: smaller, less compressed chunks)."""
        if self._finished:
            return
        self._writer.flush()

    def bag_metadata(self) -> dict:
        """The rosbag2 ``metadata.yaml`` content (version 9) for what was written so far."""
        start_ns = self._first_log_time_ns or 0
        duration_ns = (self._last_log_time_ns or start_ns) - start_ns
        file_name = os.path.basename(self.path)
        topics = [
            {
                "topic_metadata": {
                    "name": entry.name,
                    "type": entry.type_name,
                    "serialization_format": MESSAGE_ENCODING,
                    "offered_qos_profiles": offered_qos_profiles_as_data(entry.profiles),
                    "type_description_hash": entry.type_hash,
                },
                "message_count": entry.message_count,
            }
            for entry in self._topics.values()
        ]
        return {
            "rosbag2_bagfile_information": {
                "version": ROSBAG2_METADATA_VERSION,
                "storage_identifier": "mcap",
                "duration": {"nanoseconds": duration_ns},
                "starting_time": {"nanoseconds_since_epoch": start_ns},
                "message_count": self._sequence,
                "topics_with_message_count": topics,
                "compression_format": "",
                "compression_mode": "",
                "relative_file_paths": [file_name],
                "files": [
                    {
                        "path": file_name,
                        "starting_time": {"nanoseconds_since_epoch": start_ns},
                        "duration": {"nanoseconds": duration_ns},
                        "message_count": self._sequence,
                    }
                ],
                "custom_data": dict(self.config.custom_data) or None,
                "ros_distro": ROS_DISTRO,
            }
        }

    def finish(self) -> None:
        """Write the rosbag2 metadata record and the MCAP summary, and close the file."""
        if self._finished:
            return
        serialized = yaml.safe_dump(self.bag_metadata(), sort_keys=False, default_flow_style=False)
        self._writer.add_metadata("rosbag2", {"serialized_metadata": serialized})
        self._writer.finish()
        self._stream.close()
        self._finished = True
