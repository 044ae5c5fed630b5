"""Keyframe selection rules of Example 3 as data, with errors by message text."""

import textwrap

import pytest

from ltl_planner.exceptions import KeyframeRuleConfigError, KeyframeRuleError
from ltl_planner.primitives.keyframe import KeyframeValues
from ltl_planner.rules import KeyframeRules, evaluate_condition, parse_condition

SCN1 = "config/keyframe_rules/scn1.yaml"
SCN2 = "config/keyframe_rules/scn2.yaml"


def test_example_3_patterns():
    rules = KeyframeRules.from_yaml(SCN1)
    assert rules.pattern_at({"st", "gd"}, (0, 0)) == ("*", "h", "s", "h", "h")
    assert rules.pattern_at({"gd"}, (0, 0)) == ("*", "m", "h", "m", "m")
    assert rules.pattern_at({"ul"}, (0, 0)) == ("*", "s", "m", "m", "m")
    keyframes = rules.keyframes_at({"gd"}, (0, 0), KeyframeValues())
    assert [k.heading_change_rad for k in keyframes] == [-0.3, 0.0, 0.3]
    assert {k.step_length_m for k in keyframes} == {0.5}


def test_scn2_leaves_the_step_length_free():
    rules = KeyframeRules.from_yaml(SCN2)
    keyframes = rules.keyframes_at({"ll"}, (0, 0), KeyframeValues())
    assert len(keyframes) == 9 and {k.step_length_m for k in keyframes} == {0.4, 0.5, 0.6}


def test_condition_parser():
    node = parse_condition("(ul | ll) & !st")
    assert evaluate_condition(node, {"ul"}) and not evaluate_condition(node, {"ul", "st"})
    assert evaluate_condition(parse_condition("st -> gd"), set())


def _rules(tmp_path, body):
    path = tmp_path / "rules.yaml"
    path.write_text(textwrap.dedent(body))
    return KeyframeRules.from_yaml(path)


def test_no_rule_fires_is_an_error_with_position(tmp_path):
    rules = _rules(tmp_path, """
        rules:
          - {name: only_ground, when: "gd", keyframe: ["*", "m", "m", "m", "m"]}
    """)
    with pytest.raises(KeyframeRuleError, match=r"no keyframe rule of 'rules' fires at \(1.500, 2.000\) m"):
        rules.pattern_at({"ul"}, (1.5, 2.0))


def test_conflicting_rules_name_both(tmp_path):
    rules = _rules(tmp_path, """
        rules:
          - {name: a, when: "st", keyframe: ["*", "h", "s", "h", "h"]}
          - {name: b, when: "gd", keyframe: ["*", "m", "*", "*", "*"]}
    """)
    with pytest.raises(KeyframeRuleError) as info:
        rules.pattern_at({"st", "gd"}, (3.0, 4.0))
    assert "a: (st)" in str(info.value) and "b: (gd)" in str(info.value) and "step_length (h vs m)" in str(info.value)
    assert info.value.rules == ("a", "b")


def test_bad_pattern_and_bad_condition_name_the_key(tmp_path):
    with pytest.raises(KeyframeRuleConfigError, match=r"key 'rules\[0\].keyframe'"):
        _rules(tmp_path, 'rules:\n  - {when: "st", keyframe: ["*", "x", "s", "h", "h"]}\n')
    with pytest.raises(KeyframeRuleConfigError, match=r"key 'rules\[0\].when'.*missing '\)'"):
        _rules(tmp_path, 'rules:\n  - {when: "(st", keyframe: ["*", "h", "s", "h", "h"]}\n')
