"""Terrain-aware swing (qp_controller.gait.step_swing) and the offline swing check."""

import numpy as np
import pytest

from ltl_locomotion.config_paths import resolve_environment
from ltl_locomotion.walk import build_scenario
from ltl_planner.environment import Environment
from ltl_planner.environment.foothold_model import FootholdModel
from ltl_planner.planner import plan
from ltl_planner.tasks import load_tasks
from qp_controller.controller_config import FOOT_RADIUS_M, ControllerConfig
from qp_controller.gait.robot_paced import ROBOT_PACED_CONTROLLER_CONFIG, RobotFootholds, model_paced_plan
from qp_controller.gait.step_swing import StepSwing
from qp_controller.gait.swing_check import check_swing_clearance
from qp_controller.lip_plan import lip_walking_plan
from qp_controller.plan import FEET
from qp_controller.swing_trajectory import swing_sample_timed


def stair_up(x, y):
    """Ground, then a 0.15 m tread from x = 1.0."""
    return 0.15 if x >= 1.0 else 0.0


def stair_down(x, y):
    """A 0.15 m tread until x = 1.0, then ground."""
    return 0.15 if x < 1.0 else 0.0


def test_without_terrain_the_swing_is_the_timed_profile_over_the_higher_end():
    config = ControllerConfig()
    start, target = np.array([0.0, -0.1, 0.01]), np.array([0.3, -0.1, 0.09])
    swing = StepSwing(config, None, start, target)
    for elapsed in (0.0, 0.05, 0.18, 0.3, 0.39, 0.4, 0.45):
        ours = swing.sample(target, elapsed, 0.4)
        timed = swing_sample_timed(start, target, elapsed, 0.4, config.swing_clearance_m, config.swing_apex_phase,
                                   config.swing_horizontal_end_phase, config.touchdown_speed_m_s)
        assert np.array_equal(ours.position_in_world, timed.position_in_world)
        assert np.array_equal(ours.velocity_in_world, timed.velocity_in_world)
        assert np.array_equal(ours.acceleration_in_world, timed.acceleration_in_world)


def test_next_to_a_riser_the_foot_lifts_before_it_moves_and_clears_the_tread_by_the_margin():
    config = ControllerConfig(swing_clearance_m=0.05)
    settings = config.swing_terrain
    # Lift-off 9.5 cm before the riser, landing on the tread.
    start, target = np.array([0.905, 0.1, 0.01]), np.array([1.25, 0.1, 0.16])
    swing = StepSwing(config, stair_up, start, target)
    assert 0.0 < swing.shape.horizontal_start_phase <= settings.late_start_phase
    # Far from the riser it moves at once.
    assert StepSwing(config, stair_up, np.array([0.6, 0.1, 0.01]), target).shape.horizontal_start_phase == 0.0
    assert swing.shape.apex_z_in_world_m >= 0.15 + FOOT_RADIUS_M + settings.apex_margin_m
    early = swing.sample(target, swing.shape.horizontal_start_phase * 0.45, 0.45)
    assert early.position_in_world[:2] == pytest.approx(start[:2])
    assert early.position_in_world[2] > start[2] + 0.02
    # At the riser the foot sphere's bottom is above the tread.
    for phase in np.linspace(0.0, 1.0, 201):
        x, _, z = swing.sample(target, phase * 0.45, 0.45).position_in_world
        if x >= 1.0 - FOOT_RADIUS_M:
            assert z - FOOT_RADIUS_M >= 0.15 - 1e-9


def test_stepping_down_the_foot_stays_high_until_it_is_past_the_edge():
    config = ControllerConfig(swing_clearance_m=0.05)
    settings = config.swing_terrain
    start, target = np.array([0.8, 0.1, 0.16]), np.array([1.2, 0.1, 0.01])
    swing = StepSwing(config, stair_down, start, target)
    descent = swing.shape.descent_start_phase
    x_at_descent = swing.sample(target, descent * 0.45, 0.45).position_in_world[0]
    assert x_at_descent >= 1.0 + settings.descent_past_m - settings.sample_spacing_m
    # No later than 85 % of the path: the descent keeps some time (here 0.8 of the path is enough).
    assert x_at_descent <= start[0] + settings.max_descent_progress * (target[0] - start[0]) + 1e-9
    landing = swing.sample(target, 0.45, 0.45)
    assert landing.position_in_world == pytest.approx(target)


def test_a_target_moved_mid_swing_never_lowers_the_apex_nor_moves_a_descent_under_way():
    config = ControllerConfig(swing_clearance_m=0.05)
    start, target = np.array([0.8, 0.1, 0.16]), np.array([1.2, 0.1, 0.01])
    swing = StepSwing(config, stair_down, start, target)
    first = swing.shape
    swing.sample(np.array([1.1, 0.1, 0.01]), 0.1, 0.45)
    assert swing.shape.apex_z_in_world_m >= first.apex_z_in_world_m
    assert swing.shape.horizontal_start_phase == first.horizontal_start_phase
    late = 0.95 * 0.45
    swing.sample(target, late, 0.45)
    descent = swing.shape.descent_start_phase
    swing.sample(np.array([1.3, 0.1, 0.01]), late + 0.001, 0.45)
    assert swing.shape.descent_start_phase == descent


def test_the_check_finds_the_swing_through_a_riser_and_passes_the_terrain_aware_one():
    plan = lip_walking_plan([0.2, 0.3, 0.3, 0.3, 0.15], [0.0] * 5, lambda x, y: stair_up(x + 0.4, y))
    blind = check_swing_clearance(plan, ControllerConfig(swing_terrain=None))
    aware = check_swing_clearance(plan, ControllerConfig())
    assert min(c.min_clearance_m for c in blind) < 0.0
    assert min(c.min_clearance_m for c in aware) >= 0.04
    assert all(c.min_foot_clearance_m >= -1e-9 for c in aware)


@pytest.mark.parametrize("name", ["flat10", "stairs4", "turns30"])
def test_every_swing_of_the_shipped_walks_clears_the_terrain(name):
    scenario = build_scenario(name)
    config = scenario.config or ControllerConfig()
    clearances = check_swing_clearance(scenario.plan, config, scenario.terrain.height_at)
    assert len(clearances) == scenario.plan.step_count
    worst = min(clearances, key=lambda c: c.min_clearance_m)
    assert worst.min_clearance_m >= 0.04, worst
    assert min(c.min_foot_clearance_m for c in clearances) >= -1e-9


@pytest.mark.parametrize("environment_name, task",
                         [("env1", "phi1"), ("env1", "phi2"), ("env2", "phi1"), ("env3", "phi1")])
def test_every_swing_and_foothold_of_the_shipped_tasks_planned_for_the_robots_feet_clears(environment_name, task):
    environment = Environment.from_yaml(resolve_environment(environment_name))
    formula = load_tasks()[task]
    result = plan(environment, formula, scenario="scn1", timeout_s=120.0, footholds=FootholdModel())
    assert result.status == "succeeded", result.reason
    footholds = RobotFootholds(environment, FootholdModel())
    walking_plan = model_paced_plan(result.footsteps, FEET[result.steps[0].foot], footholds)
    for step in walking_plan.footsteps:
        x, y, z = step.position_in_world
        assert footholds.admissible(x, y, z - FOOT_RADIUS_M), step
    clearances = check_swing_clearance(walking_plan, ROBOT_PACED_CONTROLLER_CONFIG)
    assert len(clearances) == walking_plan.step_count
    worst = min(clearances, key=lambda c: c.min_clearance_m)
    # Measured: env1 phi1/phi2 and env3 phi1 0.043 m, env2 phi1 0.039 m.
    assert worst.min_clearance_m >= 0.035, worst
    assert min(c.min_foot_clearance_m for c in clearances) >= -1e-9
