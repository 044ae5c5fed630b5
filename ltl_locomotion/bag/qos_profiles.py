"""The ``offered_qos_profiles`` channel metadata of rosbag2 (bag metadata version 9).

rosbag2 writes, per topic, the YAML list of the QoS profiles its publishers offered, with
policies as the strings of rmw's ``rmw_qos_*_policy_to_str`` (``keep_last``, ``reliable``,
``transient_local``...) and durations as ``{sec, nsec}``. This module encodes and parses
that text; it imports no ROS package, so the node shells convert to and from rclpy QoS.
"""

from dataclasses import dataclass
from typing import List

import yaml

from ltl_locomotion.bag.exceptions import QosProfileError

# RMW_DURATION_INFINITE split as rmw_time_t {sec, nsec}.
INFINITE_DURATION_NS = 9223372036854775807
HISTORY_POLICIES = ("system_default", "keep_last", "keep_all", "unknown")
RELIABILITY_POLICIES = ("system_default", "reliable", "best_effort", "unknown", "best_available")
DURABILITY_POLICIES = ("system_default", "transient_local", "volatile", "unknown", "best_available")
LIVELINESS_POLICIES = ("system_default", "automatic", "manual_by_topic", "unknown", "best_available")


@dataclass(frozen=True)
class QosProfile:
    """One offered QoS profile; durations in [ns], INFINITE_DURATION_NS meaning unset."""

    history: str = "keep_last"
    depth: int = 10
    reliability: str = "reliable"
    durability: str = "volatile"
    deadline_ns: int = INFINITE_DURATION_NS
    lifespan_ns: int = INFINITE_DURATION_NS
    liveliness: str = "automatic"
    liveliness_lease_duration_ns: int = INFINITE_DURATION_NS
    avoid_ros_namespace_conventions: bool = False


def _duration_lines(key: str, duration_ns: int) -> List[str]:
    return [f"  {key}:", f"    sec: {duration_ns // 1_000_000_000}", f"    nsec: {duration_ns % 1_000_000_000}"]


def encode_offered_qos_profiles(profiles: List[QosProfile]) -> str:
    """Encode profiles as rosbag2's ``serialize_rclcpp_qos_vector`` does (yaml-cpp block style)."""
    if not profiles:
        return "[]"
    lines: List[str] = []
    for profile in profiles:
        lines.append(f"- history: {profile.history}")
        lines.append(f"  depth: {profile.depth}")
        lines.append(f"  reliability: {profile.reliability}")
        lines.append(f"  durability: {profile.durability}")
        lines += _duration_lines("deadline", profile.deadline_ns)
        lines += _duration_lines("lifespan", profile.lifespan_ns)
        lines.append(f"  liveliness: {profile.liveliness}")
        lines += _duration_lines("liveliness_lease_duration", profile.liveliness_lease_duration_ns)
        avoid = "true" if profile.avoid_ros_namespace_conventions else "false"
        lines.append(f"  avoid_ros_namespace_conventions: {avoid}")
    return "\n".join(lines)


def offered_qos_profiles_as_data(profiles: List[QosProfile]) -> list:
    """The same profiles as plain data, for the nested YAML of the rosbag2 bag metadata."""
    return yaml.safe_load(encode_offered_qos_profiles(profiles)) or []


_HISTORY_BY_NUMBER = dict(enumerate(HISTORY_POLICIES))
_RELIABILITY_BY_NUMBER = dict(enumerate(RELIABILITY_POLICIES))
_DURABILITY_BY_NUMBER = dict(enumerate(DURABILITY_POLICIES))
# Bag versions < 9 wrote rmw enum integers; liveliness skips the deprecated value 2.
_LIVELINESS_BY_NUMBER = {0: "system_default", 1: "automatic", 3: "manual_by_topic", 4: "unknown", 5: "best_available"}


def _policy(topic: str, text: str, entry: dict, key: str, allowed, by_number: dict) -> str:
    value = entry.get(key, "system_default")
    if isinstance(value, int) and not isinstance(value, bool):
        value = by_number.get(value, "unknown")
    if value not in allowed:
        raise QosProfileError(topic, text, f"{key} '{value}' is not one of {', '.join(allowed)}")
    return value


def _duration_ns(topic: str, text: str, entry: dict, key: str) -> int:
    value = entry.get(key)
    if value is None:
        return INFINITE_DURATION_NS
    if not isinstance(value, dict) or not {"sec", "nsec"} <= set(value):
        raise QosProfileError(topic, text, f"{key} '{value}' is not a mapping with sec and nsec")
    total_ns = int(value["sec"]) * 1_000_000_000 + int(value["nsec"])
    return min(total_ns, INFINITE_DURATION_NS)


def parse_offered_qos_profiles(topic: str, text: str) -> List[QosProfile]:
    """Parse the ``offered_qos_profiles`` text of a channel (string or integer policies)."""
    if not text or not text.strip():
        return []
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise QosProfileError(topic, text, f"not YAML ({error})") from error
    if data is None:
        return []
    if not isinstance(data, list):
        raise QosProfileError(topic, text, f"top level is {type(data).__name__}, not a list")
    profiles = []
    for entry in data:
        if not isinstance(entry, dict):
            raise QosProfileError(topic, text, f"entry '{entry}' is not a mapping")
        profiles.append(
            QosProfile(
                history=_policy(topic, text, entry, "history", HISTORY_POLICIES, _HISTORY_BY_NUMBER),
                depth=int(entry.get("depth", 0)),
                reliability=_policy(topic, text, entry, "reliability", RELIABILITY_POLICIES, _RELIABILITY_BY_NUMBER),
                durability=_policy(topic, text, entry, "durability", DURABILITY_POLICIES, _DURABILITY_BY_NUMBER),
                deadline_ns=_duration_ns(topic, text, entry, "deadline"),
                lifespan_ns=_duration_ns(topic, text, entry, "lifespan"),
                liveliness=_policy(topic, text, entry, "liveliness", LIVELINESS_POLICIES, _LIVELINESS_BY_NUMBER),
                liveliness_lease_duration_ns=_duration_ns(topic, text, entry, "liveliness_lease_duration"),
                avoid_ros_namespace_conventions=bool(entry.get("avoid_ros_namespace_conventions", False)),
            )
        )
    return profiles


def playback_profile(profiles: List[QosProfile]) -> QosProfile:
    """The profile ``ros2 bag play`` offers: the recorded one when all publishers agreed on the
    policies that affect compatibility, with the default history (keep_last 10); the rosbag2
    default otherwise (rosbag2_storage ``adapt_offer_to_recorded_offers``)."""
    if not profiles:
        return QosProfile()
    first = profiles[0]
    for other in profiles[1:]:
        if (other.reliability, other.durability, other.deadline_ns, other.liveliness,
            other.liveliness_lease_duration_ns) != (
            first.reliability, first.durability, first.deadline_ns, first.liveliness, first.liveliness_lease_duration_ns
        ):
            return QosProfile()
    return QosProfile(
        history="keep_last",
        depth=10,
        reliability=first.reliability,
        durability=first.durability,
        deadline_ns=first.deadline_ns,
        lifespan_ns=first.lifespan_ns,
        liveliness=first.liveliness,
        liveliness_lease_duration_ns=first.liveliness_lease_duration_ns,
        avoid_ros_namespace_conventions=first.avoid_ros_namespace_conventions,
    )
