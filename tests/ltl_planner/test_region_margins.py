"""Task regions moved by the robot's CoM margin, by how the task uses each proposition."""

import numpy as np
import pytest

from ltl_planner.automaton import proposition_polarities
from ltl_planner.environment.environment import Environment
from ltl_planner.environment.foothold_model import FootholdModel
from ltl_planner.environment.geometry import AxisBox, Polygon
from ltl_planner.environment.region_margins import offset_region_shape, with_task_region_margins
from ltl_planner.planner import ROBOT_REGION_MARGIN_M, plan
from ltl_planner.tasks import load_tasks


def test_a_box_grows_and_shrinks_and_never_shrinks_past_a_quarter_of_its_width():
    box = AxisBox((0.0, 0.0), (1.0, 2.0))
    assert offset_region_shape(box, 0.1) == AxisBox((-0.1, -0.1), (1.1, 2.1))
    assert offset_region_shape(box, -0.1) == AxisBox((0.1, 0.1), (0.9, 1.9))
    assert offset_region_shape(box, -0.6) == AxisBox((0.25, 0.25), (0.75, 1.75))


@pytest.mark.parametrize("vertices", [((0, 0), (1, 0), (1, 1), (0, 1)), ((0, 0), (0, 1), (1, 1), (1, 0))])
def test_a_convex_polygon_is_offset_edge_by_edge_whatever_its_orientation(vertices):
    grown = offset_region_shape(Polygon(vertices), 0.1)
    assert np.allclose(sorted(grown.vertices), sorted([(-0.1, -0.1), (1.1, -0.1), (1.1, 1.1), (-0.1, 1.1)]))
    assert bool(grown.contains(1.05, 0.5)) and not bool(Polygon(vertices).contains(1.05, 0.5))


def test_regions_move_by_the_signs_their_proposition_occurs_with():
    env = Environment.from_yaml("config/environments/env1.yaml")
    polarities = proposition_polarities(load_tasks()["phi1"])
    assert polarities == {"blue": {True, False}, "red": {True, False}, "yellow": {True}, "obs": {False}}
    moved = {region.name or region.prop + str(i): region for i, region in
             enumerate(with_task_region_margins(env, polarities, 0.15).regions)}
    original = {region.name or region.prop + str(i): region for i, region in enumerate(env.regions)}
    for key, region in original.items():
        if region.prop == "obs":
            assert moved[key].shape == offset_region_shape(region.shape, 0.15), key
        elif region.prop == "yellow":
            assert moved[key].shape == offset_region_shape(region.shape, -0.15), key
        else:
            assert moved[key].shape == region.shape, key


def test_the_robot_plan_of_env1_phi1_keeps_the_margin_from_obs_and_ends_inside_yellow():
    env = Environment.from_yaml("config/environments/env1.yaml")
    result = plan(env, load_tasks()["phi1"], scenario="scn1", footholds=FootholdModel(), timeout_s=120.0)
    assert result.status == "succeeded", result.reason
    com = np.asarray(result.com)  # columns t, x, y, z, ...: CoM samples in world [s, m]
    for region in env.regions_of("obs"):
        near = region.shape.inflated(ROBOT_REGION_MARGIN_M - 1e-6).contains(com[:, 1], com[:, 2])
        assert not near.any(), com[near][:3]
    inside = [offset_region_shape(r.shape, -ROBOT_REGION_MARGIN_M + 1e-6).contains(com[-1, 1], com[-1, 2])
              for r in env.regions_of("yellow")]
    assert any(bool(v) for v in inside), com[-1]
