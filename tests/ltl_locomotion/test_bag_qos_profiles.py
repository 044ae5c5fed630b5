"""offered_qos_profiles YAML: rosbag2 version-9 strings, legacy integers, playback choice."""

import pytest
import yaml

from ltl_locomotion.bag.exceptions import QosProfileError
from ltl_locomotion.bag.qos_profiles import (
    INFINITE_DURATION_NS,
    QosProfile,
    encode_offered_qos_profiles,
    parse_offered_qos_profiles,
    playback_profile,
)


def test_encoding_matches_rosbag2_layout():
    text = encode_offered_qos_profiles([QosProfile(depth=1, durability="transient_local")])
    assert text.splitlines()[:6] == [
        "- history: keep_last",
        "  depth: 1",
        "  reliability: reliable",
        "  durability: transient_local",
        "  deadline:",
        "    sec: 9223372036",
    ]
    assert text.splitlines()[-1] == "  avoid_ros_namespace_conventions: false"


def test_round_trip_keeps_every_policy():
    profiles = [
        QosProfile(history="keep_all", depth=0, reliability="best_effort", deadline_ns=1_500_000_000),
        QosProfile(liveliness="manual_by_topic", liveliness_lease_duration_ns=2_000_000_001),
    ]
    assert parse_offered_qos_profiles("/t", encode_offered_qos_profiles(profiles)) == profiles


def test_legacy_integer_policies_are_understood():
    legacy = yaml.safe_dump([{"history": 3, "depth": 0, "reliability": 1, "durability": 1, "liveliness": 1,
                              "deadline": {"sec": 2147483647, "nsec": 4294967295}}])
    (profile,) = parse_offered_qos_profiles("/t", legacy)
    assert (profile.reliability, profile.durability, profile.liveliness) == ("reliable", "transient_local", "automatic")
    assert profile.deadline_ns < INFINITE_DURATION_NS


def test_bad_policy_message_names_topic_value_and_allowed():
    with pytest.raises(QosProfileError, match=r"topic '/t': reliability 'sometimes' is not one of .*best_effort"):
        parse_offered_qos_profiles("/t", "- reliability: sometimes\n")


def test_playback_uses_recorded_policies_with_default_history():
    chosen = playback_profile([QosProfile(history="keep_all", depth=0, durability="transient_local")])
    assert (chosen.history, chosen.depth, chosen.durability) == ("keep_last", 10, "transient_local")


def test_playback_falls_back_to_default_for_mixed_offers():
    chosen = playback_profile([QosProfile(reliability="best_effort"), QosProfile(reliability="reliable")])
    assert chosen == QosProfile()
