import numpy as np
import pytest

from ltl_locomotion.config_paths import resolve_environment
from ltl_planner.environment import Environment
from sim_bridge.backend import InitialState
from sim_bridge.exceptions import BackendClosedError, TerrainError
from sim_bridge.fall_detection import detect_fall
from sim_bridge.pybullet_backend import PyBulletBackend
from sim_bridge.terrain import TerrainBox, TerrainDescription, stairs, terrain_from_environment

STRAIGHT = InitialState(np.array([0.0, 0.0, 1.01]), 0.0, {})


def test_straight_legs_carry_the_weight_on_the_feet():
    with PyBulletBackend() as backend:
        observation = backend.reset(STRAIGHT)
        for _ in range(200):
            observation = backend.step({})
    total = sum(c.force_in_world[2] for c in observation.foot_contacts.values())
    assert total == pytest.approx(20.006 * 9.81, rel=0.01)
    assert observation.time_s == pytest.approx(0.2)
    assert set(observation.joint_positions_rad) == {
        f"{s}_{j}" for s in ("left", "right") for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee")
    }
    assert not detect_fall(observation).fell


def test_zero_torque_bent_knees_collapse_and_count_as_fall():
    bent = InitialState(np.array([0.0, 0.0, 0.9]), 0.0, {"left_knee": 0.9, "right_knee": 0.9,
                                                         "left_hip_pitch": -0.45, "right_hip_pitch": -0.45})
    with PyBulletBackend() as backend:
        observation = backend.reset(bent)
        for _ in range(1500):
            observation = backend.step({})
    verdict = detect_fall(observation)
    assert verdict.fell
    assert verdict.detail


def test_stairs_are_collision_boxes():
    terrain = TerrainDescription(boxes=stairs(0.5, 0.1, 0.4, 2))
    assert terrain.height_at(0.7, 0.0) == pytest.approx(0.1)
    assert terrain.height_at(1.5, 0.0) == pytest.approx(0.2)
    with pytest.raises(TerrainError, match="half_extents_m=.*must be > 0"):
        TerrainBox((0.0, 0.0, 0.0), (0.0, 1.0, 1.0))


def test_closed_backend_refuses_to_step():
    backend = PyBulletBackend()
    backend.close()
    with pytest.raises(BackendClosedError, match="closed"):
        backend.step({})


def test_env1_terrain_matches_the_planner_heights_and_builds_in_pybullet():
    environment = Environment.from_yaml(resolve_environment("env1"))
    terrain = terrain_from_environment(environment)
    assert terrain.ground_height_m == pytest.approx(environment.floor_z_m())
    for x, y in ((1.0, 1.0), (7.0, 7.0), (7.7, 7.0), (10.0, 9.0), (2.0, 9.0), (2.5, 6.8)):
        assert terrain.height_at(x, y) == pytest.approx(float(environment.height_at(x, y)))
    assert {region.name for region in terrain.regions} == {"blue", "red", "yellow", "obs"}
    tops = [box.top_z_m for box in terrain.boxes]
    assert max(tops) >= 1.0  # obstacles stand 1 m above the ground
    with PyBulletBackend(terrain) as backend:
        assert backend.joint_names
