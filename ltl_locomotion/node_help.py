"""``--help`` for the node executables: usage, what the node does, and its parameters.

A node's command line belongs to rclpy (``--ros-args ...``), which ignores ``--help`` and starts
the node; a user who types ``planner_node --help`` expects to read how to run it instead. The
parameters are listed from the node's ROS parameter file (config/params/NODE.yaml), where their
units and meaning are written, with the comment above each entry; its values are the node's declared
defaults (its defaults dataclass, checked by tests/ltl_locomotion/test_parameter_defaults.py).
"""

import sys
from pathlib import Path
from typing import Optional, Sequence

import yaml

from ltl_locomotion.config_paths import node_params_file

HELP_FLAGS = ("-h", "--help")


def help_requested(argv: Sequence[str]) -> bool:
    """True when ``-h``/``--help`` stands before ``--ros-args`` (after it, the argument is rclpy's)."""
    for argument in argv:
        if argument == "--ros-args":
            return False
        if argument in HELP_FLAGS:
            return True
    return False


def parameter_lines(params_file: Path, node_name: str) -> list:
    """``name: default  # comment`` for every parameter of ``node_name`` in a ROS parameter file."""
    text = params_file.read_text(encoding="utf-8")
    values = (yaml.safe_load(text) or {}).get(node_name, {}).get("ros__parameters", {})
    comments = {}
    pending = []
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#"):
            pending.append(stripped.lstrip("#").strip())
            continue
        name, separator, _ = stripped.partition(":")
        if separator and name in values:
            comments[name] = " ".join(pending)
        pending = []
    lines = []
    for name, value in values.items():
        lines.append(f"  {name}: {value!r}")
        if comments.get(name):
            lines.append(f"      {comments[name]}")
    return lines


def node_help_text(node_name: str, summary: str) -> str:
    """The text ``NODE --help`` prints."""
    params_file = node_params_file(node_name)
    lines = [
        f"usage: {node_name} [-h] [--ros-args [-r __node:=NAME] [-r FROM:=TO] [-p NAME:=VALUE] "
        "[--params-file FILE] [--log-level LEVEL]]",
        "",
        summary.strip(),
        "",
        f"parameters (defaults from {params_file}):",
        *parameter_lines(params_file, node_name),
        "",
        "Started by `ltl_launch` with `-p use_sim_time:=true --params-file` that file; runs alone the same way.",
    ]
    return "\n".join(lines)


def exit_if_help_requested(node_name: str, summary: str, argv: Optional[Sequence[str]] = None) -> None:
    """Print the node's help and exit 0 when ``--help`` is asked for; return otherwise."""
    arguments = sys.argv[1:] if argv is None else list(argv)
    if help_requested(arguments):
        print(node_help_text(node_name, summary))
        sys.exit(0)
