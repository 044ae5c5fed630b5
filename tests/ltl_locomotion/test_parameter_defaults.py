"""One source for parameter defaults: each node's defaults dataclass (the values it declares) and
config/params/NODE.yaml (the values the launcher passes, with the comments ``NODE --help`` prints)
name the same parameters with the same values and types."""

import ast
import inspect
from dataclasses import asdict, fields
from pathlib import Path

import pytest
import yaml

from ltl_planner import planner_node, task_monitor_node
from ltl_planner.environment.foothold_model import DEFAULT_FOOTHOLD_MODEL
from qp_controller import controller_node
from sim_bridge import sim_node

PARAMS = Path(__file__).resolve().parents[2] / "config" / "params"
NODES = {"planner_node": planner_node, "task_monitor": task_monitor_node, "sim_node": sim_node,
         "controller_node": controller_node}


def _file_values(node_name: str) -> dict:
    """NAME -> value of the node's parameter file, nested sections as ``section.NAME``."""
    parameters = yaml.safe_load((PARAMS / f"{node_name}.yaml").read_text())[node_name]["ros__parameters"]
    flat = {}
    for name, value in parameters.items():
        if isinstance(value, dict):
            flat.update({f"{name}.{key}": inner for key, inner in value.items()})
        else:
            flat[name] = value
    return flat


def _code_values(node_name: str) -> dict:
    values = asdict(NODES[node_name].DEFAULTS)
    if node_name == "planner_node":
        # Declared from FootholdModel (planner_node._declare_footholds): a file may set them only to its values.
        values.update({f"footholds.{f.name}": getattr(DEFAULT_FOOTHOLD_MODEL, f.name)
                       for f in fields(DEFAULT_FOOTHOLD_MODEL)})
    return values


@pytest.mark.parametrize("node_name", list(NODES))
def test_the_parameter_file_and_the_code_give_the_same_defaults(node_name):
    in_file, in_code = _file_values(node_name), _code_values(node_name)
    table = type(NODES[node_name].DEFAULTS).__name__
    path = PARAMS / f"{node_name}.yaml"
    unknown = sorted(set(in_file) - set(in_code))
    assert not unknown, f"{path} sets {unknown}, which {node_name} does not declare ({table})"
    missing = sorted(name for name in set(asdict(NODES[node_name].DEFAULTS)) - set(in_file))
    assert not missing, f"{path} lacks {missing}: write each with its default and a comment ({table})"
    disagree = {name: (value, in_code[name]) for name, value in in_file.items()
                if type(value) is not type(in_code[name]) or value != in_code[name]}
    assert not disagree, "\n".join(
        f"{path}: {name}: {file_value!r} but {table}.{name} = {code_value!r}"
        for name, (file_value, code_value) in disagree.items())


@pytest.mark.parametrize("node_name", list(NODES))
def test_every_default_of_the_table_is_declared_by_the_node(node_name):
    module = NODES[node_name]
    declared = [call.args[2].value for call in ast.walk(ast.parse(inspect.getsource(module)))
                if isinstance(call, ast.Call) and getattr(call.func, "id", None) == "declare_default"]
    assert sorted(declared) == sorted(f.name for f in fields(module.DEFAULTS)), module.__name__


def test_sim_node_and_controller_node_default_to_one_gait():
    assert sim_node.DEFAULTS.gait == controller_node.DEFAULTS.gait
