"""Environment files: loading, terrain, labels and validation errors by message text."""

import textwrap

import numpy as np
import pytest

from ltl_planner.environment import Environment
from ltl_planner.exceptions import EnvironmentConfigError

ENV1 = "config/environments/env1.yaml"


def _write(tmp_path, text):
    path = tmp_path / "world.yaml"
    path.write_text(textwrap.dedent(text))
    return path


MINIMAL = """
    name: tiny
    world: {min: [0, 0], max: [4, 3]}
    start: {position: [0.5, 1.5], heading: 0.0}
    regions:
      - {prop: red, box: {min: [2.0, 1.0], max: [2.6, 2.0]}}
"""


def test_env1_heights_actions_and_labels():
    env = Environment.from_yaml(ENV1)
    assert env.height_at([7.0, 7.6, 9.0, 2.0, 1.0], [8.0, 8.0, 8.0, 6.8, 9.0]).tolist() == pytest.approx(
        [0.15, 0.30, 0.45, -0.15, -0.30])
    assert env.actions_at(6.5, 8.0) == frozenset({"st", "gd"})
    assert env.actions_at(1.0, 1.0) == frozenset({"gd"})
    assert env.actions_at(10.0, 9.0) == frozenset({"ul"})
    assert env.label(1.5, 9.0, 0.0) == frozenset({"blue"})
    assert env.label(5.0, 1.0) == frozenset({"obs"})
    assert env.propositions == ("blue", "obs", "red", "yellow")


def test_env2_keeps_blue_as_a_known_proposition_without_region():
    env = Environment.from_yaml("config/environments/env2.yaml")
    assert "blue" in env.propositions and env.regions_of("blue") == []


def test_terrain_boxes_reproduce_height_at():
    env = Environment.from_yaml(ENV1)
    rng = np.random.default_rng(0)
    points = rng.uniform([0.05, 0.05], [11.95, 9.95], size=(300, 2))
    for x, y in points:
        tops = [b.centre_in_world[2] + b.half_extents_m[2] for b in env.terrain_boxes()
                if abs(x - b.centre_in_world[0]) <= b.half_extents_m[0]
                and abs(y - b.centre_in_world[1]) <= b.half_extents_m[1]]
        assert max(tops) == pytest.approx(float(env.height_at(x, y)))
    assert len(env.obstacle_boxes()) == len(env.obstacles)


def test_minimal_file_loads_with_defaults(tmp_path):
    env = Environment.from_yaml(_write(tmp_path, MINIMAL))
    assert env.keyframe_values.step_length_m == (0.4, 0.5, 0.6)
    assert env.propositions == ("red",)


@pytest.mark.parametrize("replace, message", [
    ("max: [4, 3]", "key 'world.max': expected both coordinates greater than min"),
    ("prop: red", "key 'regions[0].prop': expected a lower-case identifier"),
    ("heading: 0.0", "key 'start.heading': expected a number"),
    ("regions:", "key 'regionz': expected one of the keys"),
])
def test_validation_errors_name_file_key_and_fix(tmp_path, replace, message):
    broken = {"max: [4, 3]": "max: [-1, 3]", "prop: red": "prop: Red!",
              "heading: 0.0": "heading: north", "regions:": "regionz:"}[replace]
    path = _write(tmp_path, MINIMAL.replace(replace, broken))
    with pytest.raises(EnvironmentConfigError) as info:
        Environment.from_yaml(path)
    text = str(info.value)
    assert message in text and str(path) in text and "Fix:" in text


def test_start_inside_an_obstacle_is_rejected(tmp_path):
    text = MINIMAL + "    obstacles:\n      - {box: {min: [0.2, 1.2], max: [0.8, 1.8]}}\n"
    with pytest.raises(EnvironmentConfigError, match="key 'start.position'.*clear of obstacles"):
        Environment.from_yaml(_write(tmp_path, text))
