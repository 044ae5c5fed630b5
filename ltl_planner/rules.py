"""Keyframe selection rules varpi of paper Sec. III-C (Example 3), loaded from YAML.

A rule is ``when -> theta = pattern``: ``when`` is a propositional formula over the environment
actions of eq. (6) (operators ``! & | -> ( )``), ``pattern`` gives each of the five keyframe
dimensions as s/m/h (small, medium, high) or * (free: every allowed value is a successor).
"""

import itertools
import re
from dataclasses import dataclass
from pathlib import Path

from ltl_planner.exceptions import KeyframeRuleConfigError, KeyframeRuleError
from ltl_planner.primitives.keyframe import DIMENSIONS, LEVEL_SYMBOLS, Keyframe, KeyframeValues
from ltl_planner.yaml_reader import YamlReader, load_yaml_mapping

_TOKEN = re.compile(r"\s*(->|[!~&|()]|[A-Za-z_][A-Za-z0-9_]*)")
PATTERN_SYMBOLS = ("*", *LEVEL_SYMBOLS)


class ConditionSyntaxError(ValueError):
    """Raised by parse_condition; the loader turns it into a KeyframeRuleConfigError."""


def parse_condition(text: str):
    """Parse a propositional formula into nested tuples: ('var', n), ('not', a), ('and'|'or'|'imp', a, b)."""
    tokens, pos = [], 0
    text = text.strip()
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None:
            raise ConditionSyntaxError(f"unexpected character {text[pos]!r} at column {pos + 1}")
        tokens.append(match.group(1))
        pos = match.end()
        while pos < len(text) and text[pos].isspace():
            pos += 1
    node, rest = _parse_implication(tokens)
    if rest:
        raise ConditionSyntaxError(f"unexpected {rest[0]!r} after a complete formula")
    return node


def _parse_implication(tokens):
    left, tokens = _parse_binary(tokens, "|", "or", _parse_and)
    if tokens and tokens[0] == "->":
        right, tokens = _parse_implication(tokens[1:])
        return ("imp", left, right), tokens
    return left, tokens


def _parse_and(tokens):
    return _parse_binary(tokens, "&", "and", _parse_unary)


def _parse_binary(tokens, symbol, name, operand):
    left, tokens = operand(tokens)
    while tokens and tokens[0] == symbol:
        right, tokens = operand(tokens[1:])
        left = (name, left, right)
    return left, tokens


def _parse_unary(tokens):
    if not tokens:
        raise ConditionSyntaxError("formula ends where an operand was expected")
    head = tokens[0]
    if head in ("!", "~"):
        operand, tokens = _parse_unary(tokens[1:])
        return ("not", operand), tokens
    if head == "(":
        node, tokens = _parse_implication(tokens[1:])
        if not tokens or tokens[0] != ")":
            raise ConditionSyntaxError("missing ')'")
        return node, tokens[1:]
    if head in ("&", "|", "->", ")"):
        raise ConditionSyntaxError(f"unexpected {head!r} where an operand was expected")
    if head in ("true", "false"):
        return ("const", head == "true"), tokens[1:]
    return ("var", head), tokens[1:]


def evaluate_condition(node, actions) -> bool:
    """Truth of a parsed condition given the set of true environment actions."""
    kind = node[0]
    if kind == "var":
        return node[1] in actions
    if kind == "const":
        return node[1]
    if kind == "not":
        return not evaluate_condition(node[1], actions)
    if kind == "and":
        return evaluate_condition(node[1], actions) and evaluate_condition(node[2], actions)
    if kind == "or":
        return evaluate_condition(node[1], actions) or evaluate_condition(node[2], actions)
    return (not evaluate_condition(node[1], actions)) or evaluate_condition(node[2], actions)


def condition_variables(node) -> set:
    """Action names used by a parsed condition."""
    if node[0] == "var":
        return {node[1]}
    if node[0] == "const":
        return set()
    return set().union(*(condition_variables(child) for child in node[1:]))


@dataclass(frozen=True)
class KeyframeRule:
    """varpi_i = (when => theta = pattern)."""

    name: str
    when_text: str
    when: tuple
    pattern: tuple

    def describe(self) -> str:
        return f"{self.name}: ({self.when_text}) -> ({', '.join(self.pattern)})"


@dataclass(frozen=True)
class KeyframeRules:
    """The combined rule varpi = varpi_1 & ... & varpi_n of one scenario."""

    name: str
    rules: tuple
    source_path: str = ""

    @staticmethod
    def from_yaml(path) -> "KeyframeRules":
        """Load and validate a rule file; raises KeyframeRuleConfigError naming file, key and fix."""
        path = Path(path)
        data = load_yaml_mapping(path, KeyframeRuleConfigError)
        r = YamlReader(path, KeyframeRuleConfigError)
        r.mapping(data, "", "keys name, description, rules", ("name", "description", "rules"))
        entries = r.sequence(r.require(data, "rules", "", "add 'rules:' with a list of {name, when, keyframe}"),
                             "rules", "a list of {name, when, keyframe}", allow_empty=False)
        rules = []
        for i, entry in enumerate(entries):
            key = f"rules[{i}]"
            r.mapping(entry, key, "{name, when, keyframe}", ("name", "when", "keyframe", "comment"))
            name = r.string(entry.get("name", f"varpi_{i + 1}"), f"{key}.name", "a rule name")
            when_text = r.string(r.require(entry, "when", key, "add 'when: \"gd & !st\"'"), f"{key}.when",
                                 "a propositional formula over the environment actions")
            try:
                when = parse_condition(when_text)
            except ConditionSyntaxError as error:
                r.fail(f"{key}.when", "a formula with ! & | -> ( ) over action names", when_text,
                       f"{error}; e.g. '(ul | ll) & !st'")
            pattern = entry.get("keyframe")
            if (not isinstance(pattern, list) or len(pattern) != len(DIMENSIONS)
                    or any(str(p) not in PATTERN_SYMBOLS for p in pattern)):
                r.fail(f"{key}.keyframe", f"a list of {len(DIMENSIONS)} symbols from {'/'.join(PATTERN_SYMBOLS)} "
                       f"for ({', '.join(DIMENSIONS)})", pattern, "e.g. ['*', 'm', 'h', 'm', 'm']")
            rules.append(KeyframeRule(name, when_text, when, tuple(str(p) for p in pattern)))
        return KeyframeRules(str(data.get("name", path.stem)), tuple(rules), str(path))

    def check_actions(self, known_actions) -> None:
        """Raise KeyframeRuleConfigError when a rule names an action the environment never produces."""
        for i, rule in enumerate(self.rules):
            unknown = condition_variables(rule.when) - set(known_actions)
            if unknown:
                raise KeyframeRuleConfigError(
                    self.source_path, f"rules[{i}].when", f"actions among {sorted(known_actions)}",
                    rule.when_text, f"rename {sorted(unknown)} or add that terrain to the environment")

    def pattern_at(self, actions, position_xy) -> tuple:
        """The merged pattern of the rules that fire for ``actions``.

        Raises KeyframeRuleError when no rule fires, or when two firing rules give different
        symbols to one dimension (the position and the rules are in the message).
        """
        fired = [rule for rule in self.rules if evaluate_condition(rule.when, actions)]
        where = f"({position_xy[0]:.3f}, {position_xy[1]:.3f})"
        if not fired:
            raise KeyframeRuleError(
                f"no keyframe rule of '{self.name}' fires at {where} m with environment actions "
                f"{{{', '.join(sorted(actions))}}}; rules: " + "; ".join(r.describe() for r in self.rules)
                + ". Fix: add a rule covering these actions.", position_xy, actions, ())
        merged = list(fired[0].pattern)
        owner = [fired[0].name] * len(merged)
        for rule in fired[1:]:
            for d, symbol in enumerate(rule.pattern):
                if symbol == "*":
                    continue
                if merged[d] == "*":
                    merged[d], owner[d] = symbol, rule.name
                elif merged[d] != symbol:
                    other = next(r for r in fired if r.name == owner[d])
                    raise KeyframeRuleError(
                        f"keyframe rules conflict at {where} m with environment actions "
                        f"{{{', '.join(sorted(actions))}}}: {other.describe()} and {rule.describe()} "
                        f"disagree on {DIMENSIONS[d]} ({merged[d]} vs {symbol}). Fix: make the "
                        f"conditions exclusive or the patterns agree.",
                        position_xy, actions, (other.name, rule.name))
        return tuple(merged)

    def keyframes_at(self, actions, position_xy, values: KeyframeValues) -> tuple:
        """Theta_k: every keyframe matching the merged pattern (Sec. III-C)."""
        return expand_pattern(self.pattern_at(actions, position_xy), values)


def expand_pattern(pattern, values: KeyframeValues) -> tuple:
    """All keyframes of a pattern: '*' dimensions range over their three allowed values."""
    choices = [range(3) if symbol == "*" else (LEVEL_SYMBOLS.index(symbol),) for symbol in pattern]
    keyframes = []
    for indices in itertools.product(*choices):
        v = [values.values(d)[i] for d, i in enumerate(indices)]
        keyframes.append(Keyframe(v[0], v[1], v[2], v[3], v[4], tuple(indices)))
    return tuple(keyframes)
