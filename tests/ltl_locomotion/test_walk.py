"""Closed-loop walking in real PyBullet (DIRECT) with the real QP controller."""

import argparse

import numpy as np
import pytest

from ltl_locomotion.walk import build_scenario, flat_scenario, main, parse_scenario_name, run_scenario, stairs_scenario
from qp_controller.gait.robot_paced import _com_rising_with_steps, _flat_at
from qp_controller.plan import Footstep


def test_flat10_walks_ten_steps_without_falling():
    result = run_scenario(flat_scenario())
    assert not result.fell, result.fall_detail
    assert result.steps_completed == 10
    assert result.safe_command_ticks == 0
    # Step-to-step feedback moves the feet off the plan; they must stay near it.
    assert result.foot_error_max_m < 0.2


def test_stairs4_climbs_all_four_stairs_without_falling():
    result = run_scenario(stairs_scenario())
    assert not result.fell, result.fall_detail
    assert result.steps_completed == result.steps_planned == 8
    assert result.safe_command_ticks == 0
    assert result.foot_error_max_m < 0.25


def test_env1_paced_footholds_stand_flat_and_the_com_rises_with_the_stair():
    # A 0.15 m tread for x >= 1.0.
    def height(x, y):
        return 0.15 if x >= 1.0 else 0.0

    assert _flat_at(np.array([0.9, 0.0]), height, 0.06)
    assert not _flat_at(np.array([0.97, 0.0]), height, 0.06)
    assert _flat_at(np.array([1.1, 0.0]), height, 0.06, 0.15) and not _flat_at(np.array([1.1, 0.0]), height, 0.06, 0.0)
    steps = [Footstep("right_foot", np.array([0.0, -0.1, 0.01]), 0.0, 0.0),
             Footstep("left_foot", np.array([0.0, 0.1, 0.01]), 0.0, 0.5),
             Footstep("right_foot", np.array([1.2, -0.1, 0.16]), 0.0, 1.0),
             Footstep("left_foot", np.array([1.4, 0.1, 0.16]), 0.0, 1.5)]
    samples = np.array([[t, 0.0, 0.0, 0.7, 0.0, 0.0, 0.0] for t in np.arange(0.0, 2.0, 0.01)])
    risen = _com_rising_with_steps(samples, steps)
    z = dict(zip(np.round(risen[:, 0], 2), risen[:, 3]))
    assert z[0.5] == 0.7 and abs(z[0.75] - 0.775) < 1e-9 and abs(z[0.99] - 0.7 - 0.15) < 1e-3
    assert z[1.2] == 0.7  # the rows after the step up are not changed again


def test_ltl_walk_takes_env_task_names_checked_against_the_config():
    assert parse_scenario_name("flat10") == "flat10" and parse_scenario_name("env1") == "env1"
    assert parse_scenario_name("env3:phi1") == ("env3", "phi1")
    with pytest.raises(argparse.ArgumentTypeError, match=r"environment 'env9' is not in config/environments"):
        parse_scenario_name("env9:phi1")
    with pytest.raises(argparse.ArgumentTypeError, match=r"task 'phi9' is not in config/tasks.yaml"):
        parse_scenario_name("env3:phi9")
    with pytest.raises(argparse.ArgumentTypeError, match=r"ENV:TASK such as env3:phi1"):
        parse_scenario_name("env3")
    with pytest.raises(SystemExit):
        main(["env3:phi9"])


def test_env3_phi1_scenario_walks_the_foothold_model_plan():
    scenario = build_scenario("env3:phi1")
    assert scenario.name == "env3:phi1"
    # Robot-paced: ~2 robot steps per planner step, every foot admissible for the walk's model.
    assert scenario.plan.step_count > 200
    assert scenario.plan.foothold_admissible is not None
    # The robot-paced defaults: a 0.05 s double support between steps (the base yaw) and the stairs step-to.
    assert scenario.config.step_double_support_s == 0.05
    steps = scenario.plan.footsteps
    swings = [float(np.linalg.norm(np.subtract(steps[i].position_in_world, steps[i - 2].position_in_world)[:2]))
              for i in range(2, len(steps))]
    assert max(swings) < 0.65  # step-over-step swings a foot two 0.6 m treads on (1.2 m)
