"""Closest leg–terrain distance: PyBullet query (real, DIRECT) and the adaptive-stride monitor."""

import numpy as np
import pytest

from sim_bridge.backend import InitialState
from sim_bridge.exceptions import RobotModelError
from sim_bridge.leg_clearance import LegClearanceMonitor, LegClearanceSettingsError
from sim_bridge.pybullet_backend import PyBulletBackend
from sim_bridge.terrain import TerrainBox, TerrainDescription, TerrainRegion

# Straight legs under a base at z = 1.0: the shank cylinder (radius 0.02 m) spans z 0.10-0.45 m at x = 0.
STRAIGHT = InitialState(np.array([0.0, 0.0, 1.0]), 0.0, {})
# A wall whose face is at x = 0.1 m, 0.5 m high: 0.08 m from the shank's surface.
WALL = TerrainBox(centre_in_world=(0.3, 0.0, 0.25), half_extents_m=(0.2, 1.0, 0.25))
REGION = TerrainRegion("blue", (0.0, 0.0, 0.002), (0.5, 0.5))


def test_the_closest_leg_point_is_the_shank_facing_the_wall():
    with PyBulletBackend(TerrainDescription(boxes=(WALL,), regions=(REGION,))) as backend:
        backend.reset(STRAIGHT)
        pairs = backend.closest_terrain_distances(("left_thigh", "left_shank", "right_thigh", "right_shank"), 0.1)
    closest = min(pairs, key=lambda pair: pair.distance_m)
    assert closest.link in ("left_shank", "right_shank")
    assert closest.distance_m == pytest.approx(0.08, abs=2e-3)
    assert closest.point_on_terrain_in_world[0] == pytest.approx(0.1, abs=1e-3)
    # The thighs end 0.05 m above the wall's top edge, sqrt(0.08^2 + 0.05^2) m from it.
    thigh = next(pair for pair in pairs if pair.link == "left_thigh")
    assert thigh.distance_m == pytest.approx(np.hypot(0.08, 0.05), abs=2e-3)


def test_links_farther_than_the_search_distance_are_left_out():
    with PyBulletBackend(TerrainDescription(boxes=(WALL,))) as backend:
        backend.reset(STRAIGHT)
        assert backend.closest_terrain_distances(("left_shank",), 0.05) == []


def test_an_unknown_link_names_the_urdf_and_the_links_it_has():
    with PyBulletBackend() as backend:
        with pytest.raises(RobotModelError, match="name 'left_knee_link' not found among .*left_shank"):
            backend.closest_terrain_distances(("left_knee_link",), 0.1)


def test_the_monitor_waits_as_long_as_a_fast_leg_needs_to_close_the_gap():
    with PyBulletBackend(TerrainDescription(boxes=(WALL,))) as backend:
        backend.reset(STRAIGHT)
        monitor = LegClearanceMonitor(backend, max_stride_ticks=20)
        for tick in range(40):
            monitor.update(tick * 1e-3)
        # 0.08 m at 3 m/s is 25 ticks: capped at one query every 20 ticks.
        assert monitor.queries == 2
        assert monitor.overall_minimum.distance_m == pytest.approx(0.08, abs=2e-3)
        assert monitor.window_minimum().distance_m == pytest.approx(0.08, abs=2e-3)
        assert monitor.window_minimum() is None


def test_the_monitor_queries_every_tick_when_a_leg_touches():
    # Wall face at x = 0.01 m: the shank (radius 0.02 m) penetrates by 0.01 m.
    touching = TerrainBox(centre_in_world=(0.21, 0.0, 0.25), half_extents_m=(0.2, 1.0, 0.25))
    with PyBulletBackend(TerrainDescription(boxes=(touching,))) as backend:
        backend.reset(STRAIGHT)
        monitor = LegClearanceMonitor(backend)
        for tick in range(5):
            monitor.update(tick * 1e-3)
        assert monitor.queries == 5
        assert monitor.overall_minimum.distance_m < 0.0


def test_a_bad_setting_names_value_and_rule():
    with PyBulletBackend() as backend:
        with pytest.raises(LegClearanceSettingsError, match=r"max_leg_speed_m_s = 0.0: must be > 0"):
            LegClearanceMonitor(backend, max_leg_speed_m_s=0.0)
