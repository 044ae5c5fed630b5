"""WalkingController API pieces that need no closed-loop run: stop state, safe command, balance steps."""

from dataclasses import replace

import numpy as np
import pytest

from ltl_locomotion.walk import flat_scenario
from qp_controller.gait.walked_plan import with_balance_steps
from qp_controller.plan import FEET
from qp_controller.robot_model import load_robot_model, standing_posture
from qp_controller.walking_controller import ControllerConfig, WalkingController
from sim_bridge.pybullet_backend import PyBulletBackend


def test_balance_steps_alternate_in_place_beside_the_last_two_feet():
    plan = flat_scenario().plan
    extended = with_balance_steps(plan, 4, 0.4)
    assert len(extended.footsteps) == len(plan.footsteps) + 4
    last, before = plan.footsteps[-1], plan.footsteps[-2]
    middle = 0.5 * (last.position_in_world + before.position_in_world)
    added = extended.footsteps[len(plan.footsteps):]
    assert [step.foot for step in added] == [before.foot, last.foot, before.foot, last.foot]
    for step in added:
        assert step.position_in_world[0] == pytest.approx(middle[0])
        assert abs(step.position_in_world[1] - middle[1]) == pytest.approx(0.1)
    assert added[-1].touchdown_time_s == pytest.approx(last.touchdown_time_s + 1.6)


def test_stop_state_sends_the_safe_command_then_walks_and_never_nan():
    robot = load_robot_model()
    plan = flat_scenario().plan
    controller = WalkingController(robot, ControllerConfig(stop_ticks=3))
    with PyBulletBackend() as backend:
        observation = backend.reset(standing_posture(robot, plan))
        controller.reset(plan, observation)
        statuses = []
        for _ in range(6):
            torques, diagnostics = controller.compute(observation)
            assert set(torques) == set(robot.joint_names)
            assert all(np.isfinite(value) for value in torques.values())
            statuses.append((diagnostics.phase, diagnostics.safe_command_active))
            observation = backend.step(torques)
    # The count reaches zero on the third tick, which already runs the QP.
    assert statuses == [("stop", True)] * 2 + [("double_support", False)] * 4
    assert controller.steps_completed == 0


def test_safe_command_is_zero_for_a_non_finite_state():
    robot = load_robot_model()
    controller = WalkingController(robot)
    plan = flat_scenario().plan
    with PyBulletBackend() as backend:
        observation = backend.reset(standing_posture(robot, plan))
    broken = dict(observation.joint_positions_rad)
    broken[robot.joint_names[0]] = float("nan")
    torques = controller.safe_command(replace(observation, joint_positions_rad=broken))
    assert torques == {name: 0.0 for name in robot.joint_names}
    assert FEET == ("left_foot", "right_foot")
