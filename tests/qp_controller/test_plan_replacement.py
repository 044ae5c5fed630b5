"""A plan replaced mid-walk (real PyBullet DIRECT, real ProxSuite, no ROS): walking flat10, a plan
that turns 0.3 rad is queued after step 3 and taken over at the next touchdown without a fall;
the footsteps after the switch are the new plan's."""

import numpy as np
import pytest

from ltl_locomotion.disturbed_walk import run_disturbed
from ltl_locomotion.walk import flat_scenario
from qp_controller.exceptions import PlanError
from qp_controller.lip_plan_from_stance import lip_plan_from_stance
from qp_controller.plan import FEET, Footstep
from qp_controller.plan_replacement import ReplanningWalkingController
from qp_controller.robot_model import load_robot_model


def test_plan_queued_at_step_3_is_walked_from_the_next_touchdown():
    old = flat_scenario().plan
    # Queued after 3 steps (footsteps 2-4 down, the left foot swinging to footsteps[5]): the new
    # plan starts standing on footsteps[5] and turns 0.3 rad on its second step.
    new = lip_plan_from_stance(old.footsteps[4], old.footsteps[5], [0.3, 0.3, 0.3, 0.15], [0.0, 0.3, 0.0, 0.0])
    controller = ReplanningWalkingController(load_robot_model())

    def on_tick(ctrl, observation, diagnostics):
        if ctrl.pending_plan is None and not ctrl.switches and ctrl.steps_completed == 3:
            ctrl.replace_plan(new)

    result = run_disturbed(controller=controller, end_time_s=4.0, on_tick=on_tick)
    assert not result.fell, result.fall_detail
    assert result.safe_ticks_walking == 0
    assert len(controller.switches) == 1
    switch = controller.switches[0]
    assert switch.old_plan_steps_completed == 4  # at the very next touchdown
    assert controller.steps_completed == new.step_count
    landed = controller.touchdown_positions_in_world[switch.first_new_touchdown_index:]
    planned_new = [f.position_in_world for f in new.footsteps[2:]]
    planned_old = [f.position_in_world for f in old.footsteps[6:]]
    errors_new = [float(np.linalg.norm(a - b)) for a, b in zip(landed, planned_new)]
    errors_old = [float(np.linalg.norm(a - b)) for a, b in zip(landed, planned_old)]
    assert len(errors_new) == new.step_count
    assert max(errors_new) < 0.1, errors_new
    assert errors_old[-1] > 0.2, errors_old  # the turn took the feet off the old straight line


def test_replacement_plan_must_start_on_two_different_feet():
    step = Footstep(FEET[0], np.zeros(3), 0.0, 0.0)
    with pytest.raises(PlanError, match="other.foot = stance.foot = 'left_foot'"):
        lip_plan_from_stance(step, step, [0.3], [0.0])


def test_lip_plan_from_right_stance_is_mirrored_onto_the_given_feet():
    other = Footstep(FEET[0], np.array([1.0, 2.2, 0.01]), 0.5, 0.0)
    stance = Footstep(FEET[1], np.array([1.2, 2.0, 0.01]), 0.5, 0.0)
    plan = lip_plan_from_stance(other, stance, [0.3, 0.3], [0.0, 0.0])
    assert [f.foot for f in plan.footsteps] == [FEET[0], FEET[1], FEET[0], FEET[1]]
    np.testing.assert_allclose(plan.footsteps[1].position_in_world, stance.position_in_world, atol=1e-12)
    step = plan.footsteps[2].position_in_world[:2] - stance.position_in_world[:2]
    # The left foot lands 0.3 m ahead along the heading and 0.2 m to the left of the right foot.
    heading = np.array([np.cos(0.5), np.sin(0.5)])
    left = np.array([-np.sin(0.5), np.cos(0.5)])
    np.testing.assert_allclose([step @ heading, step @ left], [0.3, 0.2], atol=1e-9)
