"""Declare a node's parameters so a wrong type or value stops the node at start, naming file and key.

rclpy raises its own InvalidParameterTypeException with no file and no fix; a node started on a
half-valid parameter file must instead exit non-zero with a message the user can act on.

Defaults: each node keeps its parameters' defaults in one frozen dataclass (``SimNodeDefaults`` in
sim_node.py, ...) and declares each parameter with ``declare_default``, which reads the default
from it; config/params/NODE.yaml writes the same values with their comments (what ``NODE --help``
prints), and tests/ltl_locomotion/test_parameter_defaults.py fails when the two disagree.
"""

import sys
from dataclasses import fields

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node

from ltl_locomotion.exceptions import ParameterConfigError

_TYPE_NAMES = {bool: "a boolean (true/false)", int: "an integer", float: "a number", str: "a string"}


def params_files(argv: list | None = None) -> list:
    """The ``--params-file`` paths of the node's command line (for error messages)."""
    argv = sys.argv if argv is None else argv
    return [argv[i + 1] for i, arg in enumerate(argv[:-1]) if arg == "--params-file"]


def declare(node: Node, name: str, default, fix: str, rule=None, rule_text: str = ""):
    """Declare ``name`` with ``default`` (its type is the parameter's) and return its value.

    Args:
        rule: optional predicate the value must satisfy, described by ``rule_text``.
        fix: what the user should change when the type or the rule is violated.

    Raises:
        ParameterConfigError: wrong type, or ``rule(value)`` is False.
    """
    expected = _TYPE_NAMES[type(default)]
    # Dynamic typing so rclpy accepts any override and we check it here, with the file and a fix.
    node.declare_parameter(name, default, ParameterDescriptor(dynamic_typing=True))
    value = node.get_parameter(name).value
    if not _has_type(value, type(default)):
        raise ParameterConfigError(node.get_name(), name, expected, value, params_files(), fix)
    if type(default) is float:
        value = float(value)
    if rule is not None and not rule(value):
        raise ParameterConfigError(node.get_name(), name, f"{expected} {rule_text}", value, params_files(), fix)
    return value


def declare_default(node: Node, defaults, name: str, fix: str, rule=None, rule_text: str = ""):
    """``declare`` with the default of field ``name`` of the node's defaults dataclass.

    Raises:
        ParameterConfigError: wrong type, or ``rule(value)`` is False.
        AttributeError: ``name`` is no field of ``defaults`` (a parameter without a default in the table).
    """
    if name not in {f.name for f in fields(defaults)}:
        raise AttributeError(f"{type(defaults).__name__} has no field {name!r}: add the parameter's default there")
    return declare(node, name, getattr(defaults, name), fix, rule, rule_text)


def _has_type(value, wanted: type) -> bool:
    if wanted is float:
        # An integer in a YAML file (timeout_s: 60) is a fine number; a boolean is not.
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if wanted is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, wanted)
