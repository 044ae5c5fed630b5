"""Offline, ROS-free reading of bags, tolerant of bags whose writer was killed.

The reader streams records from the start of the file, so it needs neither the summary
nor the footer: a bag from a recorder killed with SIGKILL yields every complete chunk and
stops quietly at the first truncated record.
"""

import os
from dataclasses import dataclass, field
from typing import Callable, Dict, Iterable, Iterator, List, Optional, Tuple

import yaml
from mcap.exceptions import EndOfFile, InvalidMagic
from mcap.records import Channel, Footer, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory

from ltl_locomotion.bag.exceptions import BagFileError

MCAP_MAGIC = b"\x89MCAP0\r\n"


@dataclass(frozen=True)
class BagTopic:
    """A channel of the bag: topic, type ``pkg/msg/Type`` and its rosbag2 channel metadata."""

    topic: str
    type_name: str
    offered_qos_profiles: str
    topic_type_hash: str


@dataclass(frozen=True)
class RawBagMessage:
    """One recorded message as stored: CDR bytes and its times [ns since epoch]."""

    topic: str
    type_name: str
    log_time_ns: int
    publish_time_ns: int
    sequence: int
    data: bytes


@dataclass
class BagSummary:
    """What a full streaming pass found; complete is False when the bag ends without a footer."""

    topics: Dict[str, BagTopic] = field(default_factory=dict)
    message_count: int = 0
    message_count_by_topic: Dict[str, int] = field(default_factory=dict)
    start_time_ns: Optional[int] = None
    end_time_ns: Optional[int] = None
    rosbag2_metadata: Optional[dict] = None
    complete: bool = False


def check_bag_path(path: str) -> None:
    """Raise BagFileError unless ``path`` is a readable file starting with the MCAP magic."""
    if not os.path.exists(path):
        raise BagFileError(path, "no such file",
                           "give the path of an .mcap file written by ltl_record or ros2 bag record")
    if os.path.isdir(path):
        raise BagFileError(path, "is a directory", "give the .mcap file inside it, not the bag directory")
    try:
        with open(path, "rb") as handle:
            magic = handle.read(len(MCAP_MAGIC))
    except OSError as error:
        raise BagFileError(path, f"cannot be read ({error.strerror})", "check its permissions") from error
    if magic != MCAP_MAGIC:
        raise BagFileError(
            path, f"is not an MCAP file (starts with {magic[:8]!r})",
            "record it with ltl_record or ros2 bag record -s mcap"
        )


class _Stream:
    """Records of a bag with schema/channel bookkeeping, stopping at a truncated tail."""

    def __init__(self, path: str):
        check_bag_path(path)
        self.path = path
        self.schemas: Dict[int, Schema] = {}
        self.channels: Dict[int, Channel] = {}
        self.truncated = False
        self.footer_seen = False
        self.metadata: List[Metadata] = []

    def records(self) -> Iterator[object]:
        with open(self.path, "rb") as handle:
            reader = StreamReader(handle, skip_magic=False)
            iterator = reader.records
            while True:
                try:
                    record = next(iterator)
                except StopIteration:
                    return
                except EndOfFile:
                    # A killed writer leaves a partial record at the end; everything before it is whole.
                    self.truncated = True
                    return
                except InvalidMagic:
                    # The closing magic is missing only when the footer was the last thing written.
                    self.truncated = True
                    return
                if isinstance(record, Schema):
                    self.schemas[record.id] = record
                elif isinstance(record, Channel):
                    self.channels[record.id] = record
                elif isinstance(record, Metadata):
                    self.metadata.append(record)
                elif isinstance(record, Footer):
                    self.footer_seen = True
                yield record


def _bag_topic(channel: Channel, schemas: Dict[int, Schema]) -> BagTopic:
    schema = schemas.get(channel.schema_id)
    return BagTopic(
        topic=channel.topic,
        type_name=schema.name if schema else "",
        offered_qos_profiles=channel.metadata.get("offered_qos_profiles", ""),
        topic_type_hash=channel.metadata.get("topic_type_hash", ""),
    )


def iter_raw_messages(path: str, topics: Optional[Iterable[str]] = None) -> Iterator[RawBagMessage]:
    """Yield the stored messages in file order, optionally only those of ``topics``."""
    wanted = set(topics) if topics is not None else None
    stream = _Stream(path)
    for record in stream.records():
        if not isinstance(record, Message):
            continue
        channel = stream.channels.get(record.channel_id)
        if channel is None or (wanted is not None and channel.topic not in wanted):
            continue
        schema = stream.schemas.get(channel.schema_id)
        yield RawBagMessage(
            topic=channel.topic,
            type_name=schema.name if schema else "",
            log_time_ns=record.log_time,
            publish_time_ns=record.publish_time,
            sequence=record.sequence,
            data=record.data,
        )


def iter_messages(path: str, topics: Optional[Iterable[str]] = None) -> Iterator[Tuple[str, str, int, object]]:
    """Yield (topic, type_name, log_time_ns, decoded_msg) in file order.

    Messages are decoded by mcap_ros2 from the schema in the bag, so no ROS installation is
    needed; fields are attributes (``msg.header.stamp.sec``, ``msg.position``).
    """
    wanted = set(topics) if topics is not None else None
    stream = _Stream(path)
    factory = DecoderFactory()
    decoders: Dict[int, Callable[[bytes], object]] = {}
    for record in stream.records():
        if not isinstance(record, Message):
            continue
        channel = stream.channels.get(record.channel_id)
        if channel is None or (wanted is not None and channel.topic not in wanted):
            continue
        decoder = decoders.get(channel.id)
        schema = stream.schemas.get(channel.schema_id)
        if decoder is None:
            decoder = factory.decoder_for(channel.message_encoding, schema)
            if decoder is None:
                raise BagFileError(
                    path,
                    f"topic '{channel.topic}' has message encoding '{channel.message_encoding}' and schema "
                    f"'{schema.encoding if schema else None}', not cdr/ros2msg",
                    "read it with a decoder for that encoding",
                )
            decoders[channel.id] = decoder
        yield channel.topic, schema.name, record.log_time, decoder(record.data)


def read_summary(path: str) -> BagSummary:
    """One streaming pass over the bag: topics, counts, time range and the rosbag2 metadata."""
    stream = _Stream(path)
    summary = BagSummary()
    for record in stream.records():
        if isinstance(record, Message):
            channel = stream.channels.get(record.channel_id)
            if channel is None:
                continue
            summary.message_count += 1
            summary.message_count_by_topic[channel.topic] = summary.message_count_by_topic.get(channel.topic, 0) + 1
            if summary.start_time_ns is None or record.log_time < summary.start_time_ns:
                summary.start_time_ns = record.log_time
            if summary.end_time_ns is None or record.log_time > summary.end_time_ns:
                summary.end_time_ns = record.log_time
    for channel in stream.channels.values():
        summary.topics[channel.topic] = _bag_topic(channel, stream.schemas)
    for metadata in stream.metadata:
        if metadata.name == "rosbag2" and "serialized_metadata" in metadata.metadata:
            summary.rosbag2_metadata = yaml.safe_load(metadata.metadata["serialized_metadata"])
    summary.complete = stream.footer_seen and not stream.truncated
    return summary


def read_topics(path: str) -> Dict[str, BagTopic]:
    """Topics of the bag (a full streaming pass; channels may appear anywhere in the file)."""
    return read_summary(path).topics


__all__ = [
    "BagTopic",
    "BagSummary",
    "RawBagMessage",
    "check_bag_path",
    "iter_messages",
    "iter_raw_messages",
    "read_summary",
    "read_topics",
]
