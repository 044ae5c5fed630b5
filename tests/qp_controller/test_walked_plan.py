"""qp_controller.gait.walked_plan: balance steps and the LIP constants of a loaded plan."""

from dataclasses import replace

import numpy as np
import pytest

from qp_controller.foot_placement import GRAVITY_M_S2
from qp_controller.gait.walked_plan import walked_plan, with_balance_steps
from qp_controller.plan import FEET, Footstep, WalkingPlan

LEFT, RIGHT = FEET
PLAN = WalkingPlan(
    footsteps=(
        Footstep(LEFT, np.array([0.0, 0.1, 0.01]), 0.0, 0.0),
        Footstep(RIGHT, np.array([0.0, -0.1, 0.01]), 0.0, 0.5),
        Footstep(LEFT, np.array([0.3, 0.1, 0.01]), 0.0, 1.0),
        Footstep(RIGHT, np.array([0.6, -0.2, 0.11]), 0.0, 1.4),
    ),
    com_samples_in_world=np.array([[0.0, 0.0, 0.0, 0.66, 0.0, 0.0, 0.0], [2.0, 0.6, 0.0, 0.66, 0.3, 0.0, 0.0]]),
    com_height_m=0.64,
)


def test_balance_steps_step_in_place_at_each_foot_s_last_height():
    extended = with_balance_steps(PLAN, 3, 0.4)
    added = extended.footsteps[len(PLAN.footsteps):]
    assert [step.foot for step in added] == [LEFT, RIGHT, LEFT]
    assert [step.touchdown_time_s for step in added] == pytest.approx([1.8, 2.2, 2.6])
    # Midpoint of the last two feet (0.45, -0.05); half their lateral distance 0.15 m (at the upper clip).
    np.testing.assert_allclose(added[0].position_in_world, [0.45, 0.1, 0.01])
    np.testing.assert_allclose(added[1].position_in_world, [0.45, -0.2, 0.11])
    assert with_balance_steps(PLAN, 0, 0.4) is PLAN


def test_walked_plan_counts_only_the_given_footsteps_and_its_dcms_are_read_only():
    walked = walked_plan(PLAN, 2, 0.4)
    assert walked.planned_footsteps == 4 and len(walked.footsteps) == 6
    assert walked.omega_1_s == pytest.approx(np.sqrt(GRAVITY_M_S2 / 0.64))
    dcm = walked.nominal_dcm_in_world
    assert dcm.shape == (6, 2)
    # A final capture: the last DCM is on the last foot; before it, eq. ξ_k = p_k + (ξ_{k+1} - p_k) e^{-ω T_k}.
    np.testing.assert_allclose(dcm[-1], walked.footsteps[-1].position_in_world[:2])
    p = np.array([step.position_in_world[:2] for step in walked.footsteps])
    durations = [walked.footsteps[k + 1].touchdown_time_s - walked.footsteps[k].touchdown_time_s for k in range(5)]
    for k in range(1, 5):
        np.testing.assert_allclose(dcm[k], p[k] + (dcm[k + 1] - p[k]) * np.exp(-walked.omega_1_s * durations[k]))
    with pytest.raises(ValueError, match="read-only"):
        dcm[0, 0] = 1.0


def test_without_a_final_capture_the_last_dcm_is_not_a_stop():
    walked = walked_plan(replace(PLAN, final_capture_step=False), 0, 0.4)
    assert walked.nominal_dcm_in_world.shape == (5, 2)
    assert not np.allclose(walked.nominal_dcm_in_world[3], PLAN.footsteps[3].position_in_world[:2])
