"""Schemas as rosbag2 writes them: .msg text plus every dependency, and the RIHS01 type hash."""

import json
import os
import sys

import pytest

from ltl_locomotion.bag.exceptions import InvalidTypeNameError, MessageDefinitionNotFoundError
from ltl_locomotion.bag.message_definitions import DEFINITION_SEPARATOR, load_message_definition

SHARE = os.path.join(sys.prefix, "share")


def _sections(text):
    return text.split(DEFINITION_SEPARATOR + "\n")


def test_joint_state_definition_lists_header_and_time_once_each():
    definition = load_message_definition("sensor_msgs/msg/JointState")
    sections = _sections(definition.text)
    with open(os.path.join(SHARE, "sensor_msgs", "msg", "JointState.msg"), encoding="utf-8") as handle:
        assert sections[0].rstrip("\n") == handle.read().rstrip("\n")
    headers = sorted(section.split("\n", 1)[0] for section in sections[1:])
    assert headers == ["MSG: builtin_interfaces/Time", "MSG: std_msgs/Header"]


def test_type_hash_matches_rosidl_type_description():
    definition = load_message_definition("ltl_locomotion_msgs/msg/ControllerDiagnostics")
    with open(os.path.join(SHARE, "ltl_locomotion_msgs", "msg", "ControllerDiagnostics.json"),
              encoding="utf-8") as handle:
        hashes = {entry["type_name"]: entry["hash_string"] for entry in json.load(handle)["type_hashes"]}
    assert definition.type_hash == hashes["ltl_locomotion_msgs/msg/ControllerDiagnostics"]
    assert definition.type_hash.startswith("RIHS01_")


def test_nested_custom_message_includes_its_own_package_dependency():
    sections = _sections(load_message_definition("ltl_locomotion_msgs/msg/FootstepPlan").text)
    assert "MSG: ltl_locomotion_msgs/Footstep" in [section.split("\n", 1)[0] for section in sections[1:]]


def test_marker_array_closure_has_every_referenced_type():
    sections = _sections(load_message_definition("visualization_msgs/msg/MarkerArray").text)
    names = {section.split("\n", 1)[0] for section in sections[1:]}
    assert {"MSG: visualization_msgs/Marker", "MSG: geometry_msgs/Pose", "MSG: std_msgs/ColorRGBA"} <= names


def test_bad_type_name_message_names_value_and_form():
    with pytest.raises(InvalidTypeNameError, match=r"'JointState' is not of the form 'pkg/msg/Type'"):
        load_message_definition("JointState")


def test_unknown_type_message_names_type_and_fix():
    with pytest.raises(MessageDefinitionNotFoundError, match=r"'nosuch_msgs/msg/Thing'.*install the interface package"):
        load_message_definition("nosuch_msgs/msg/Thing")
