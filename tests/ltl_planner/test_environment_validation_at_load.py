"""Bad environment and parameter files are rejected at load with file, key and fix;
a node given one exits non-zero with that message, and the launcher names the dead node."""

import copy
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from ltl_planner.environment.environment import Environment
from ltl_planner.exceptions import EnvironmentConfigError

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ltl_locomotion"))
from graph_test_processes import REPOSITORY, launcher, private_domain_id, ros_environment  # noqa: E402

BASE = yaml.safe_load((REPOSITORY / "config/environments/test_small.yaml").read_text())


def _set(path: tuple, value):
    def mutate(data):
        target = data
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
    return mutate


def _pop(key: str):
    return lambda data: data.pop(key)


# (case, mutation of test_small or the file text, key named, fix named)
CASES = [
    ("malformed_yaml", "name: x\nworld: {min: [0, 0], max: [1\n", "'<file>'", "fix the YAML syntax"),
    ("empty_file", "", "'<root>'", "the file must start with 'key: value' lines"),
    ("wrong_type", _set(("start", "heading"), "north"), "'start.heading'", "heading in radians"),
    ("wrong_type_corner", _set(("world", "min"), "zero"), "'world.min'", "a box corner [x, y] in metres"),
    ("missing_world", _pop("world"), "'world'", "add 'world: {min: [x, y], max: [x, y]}'"),
    ("missing_start", _pop("start"), "'start'", "add 'start: {position: [x, y], heading: rad}'"),
    ("unknown_key", _set(("obstacels",), []), "'obstacels'", "remove or rename the key (typo?)"),
    ("inverted_box", _set(("regions", 0, "box"), {"min": [2.2, 2.1], "max": [1.4, 0.9]}), "'regions[0].box.max'",
     "swap min and max"),
    ("obstacle_over_start", _set(("obstacles",), [{"name": "wall", "box": {"min": [0.3, 1.3], "max": [0.7, 1.7]}}]),
     "'start.position'", "move the start or the obstacle"),
    ("stairs_too_steep", _set(("terrain", "stairs", 0, "rise"), 0.5), "'terrain.stairs[0].rise'",
     "lower the rise and add treads"),
    ("stairs_top_meets_no_level", _set(("terrain", "levels", 0, "height"), 0.6), "'terrain.stairs[0].count'",
     "end the stairs at a level of the top tread's height"),
    ("stairs_outside_world", _set(("terrain", "stairs", 0, "start"), [9.0, 9.0]), "'terrain.stairs[0].start'",
     "move the stairs"),
    ("region_outside_world", _set(("regions", 0, "box"), {"min": [10, 10], "max": [11, 11]}), "'regions[0]'",
     "move the region into the world"),
    ("start_outside_world", _set(("start", "position"), [10.0, 10.0]), "'start.position'", "move the start"),
]


def _write(tmp_path: Path, name: str, change) -> Path:
    path = tmp_path / f"{name}.yaml"
    if isinstance(change, str):
        path.write_text(change)
    else:
        data = copy.deepcopy(BASE)
        change(data)
        path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(("name", "change", "key", "fix"), CASES, ids=[case[0] for case in CASES])
def test_a_bad_environment_is_rejected_at_load_naming_file_key_and_fix(tmp_path, name, change, key, fix):
    path = _write(tmp_path, name, change)
    with pytest.raises(EnvironmentConfigError) as raised:
        Environment.from_yaml(str(path))
    message = str(raised.value)
    assert str(path) in message
    assert f"key {key}" in message
    assert fix in message


def test_the_shipped_environments_pass_the_load_checks():
    for path in sorted((REPOSITORY / "config/environments").glob("*.yaml")):
        assert Environment.from_yaml(str(path)).name


def _planner_node(args: list, domain_id: int) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ltl_planner.planner_node", "--ros-args", *args],
                          env=ros_environment(domain_id), cwd=REPOSITORY, capture_output=True, text=True, timeout=60)


def test_planner_node_on_a_half_valid_world_exits_non_zero_with_the_message(tmp_path):
    path = _write(tmp_path, "steep", _set(("terrain", "stairs", 0, "rise"), 0.5))
    result = _planner_node(["-p", f"environment:={path}"], private_domain_id(50))
    assert result.returncode == 2, result.stderr
    assert f"planner_node: cannot start: {path}: key 'terrain.stairs[0].rise'" in result.stderr
    assert "waiting for tasks" not in result.stderr + result.stdout
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize(("parameters", "expected"), [
    ("timeout_s: sixty",
     "key 'planner_node.ros__parameters.timeout_s': expected a number, got 'sixty'; fix: a wall-clock"),
    ("timeout_s: -1.0", "key 'planner_node.ros__parameters.timeout_s': expected a number > 0, got -1.0"),
    ("environment: no_such_world", "key 'planner_node.ros__parameters.environment': expected a name in "
     "config/environments or an existing YAML path, got 'no_such_world'"),
    ("heuristic: fast", "key 'planner_node.ros__parameters.heuristic': expected a string in ['none'"),
], ids=["wrong_type_timeout", "negative_timeout", "unknown_environment", "unknown_heuristic"])
def test_planner_node_with_a_bad_params_file_exits_non_zero_naming_file_and_key(tmp_path, parameters, expected):
    params = tmp_path / "planner_node.yaml"
    params.write_text(f"planner_node:\n  ros__parameters:\n    {parameters}\n")
    result = _planner_node(["--params-file", str(params)], private_domain_id(51))
    assert result.returncode == 2, result.stderr
    assert f"planner_node: cannot start: {params} (or a -p override): {expected}" in result.stderr
    assert "Traceback" not in result.stderr


def test_the_launcher_names_the_planner_that_refused_a_half_valid_world(tmp_path):
    path = _write(tmp_path, "top", _set(("terrain", "levels", 0, "height"), 0.6))
    # The planner alone: task_monitor loads the same world and may refuse it first (a race, seen once).
    process = launcher(["--env", str(path), "--nodes", "planner_node"], private_domain_id(52))
    try:
        code = process.wait(timeout_s=60)
    finally:
        process.kill_tree()
    text = process.text()
    assert code == 2, text
    assert "[planner_node-1] planner_node: cannot start: " + f"{path}: key 'terrain.stairs[0].count'" in text
    assert "waiting for tasks on /task" not in text
    # Whichever node refused first is named; both read the same world.
    assert re.search(r"ltl_launch: required node (planner_node|task_monitor) exited with exit code 2", text), text
