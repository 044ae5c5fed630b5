"""qp_controller.gait.step_adaptation: the step-to-step law on a hand-made plan, learnt corrections, timing."""

import copy
import dataclasses

import numpy as np
import pytest

from qp_controller import diagnostics as diag
from qp_controller.controller_config import FOOT_RADIUS_M, ControllerConfig
from qp_controller.foot_placement import offset_decay_gain, predict_dcm
from qp_controller.gait.lip_state import LipState
from qp_controller.gait.step_adaptation import (
    LearntCorrections,
    adapt_swing_target,
    corrections_at_touchdown,
    foothold_admissible,
    guarded_step_nominal,
    heading_frame,
    no_corrections,
    place_swing_foot,
    predicted_next_landing,
    shortened_duration_s,
    step_frame,
)
from qp_controller.gait.step_clock import StepClock
from qp_controller.gait.walked_plan import walked_plan
from qp_controller.plan import FEET, Footstep, WalkingPlan

LEFT, RIGHT = FEET
CONFIG = ControllerConfig()
PLAN = WalkingPlan(
    footsteps=(
        Footstep(LEFT, np.array([0.0, 0.1, 0.01]), 0.0, 0.0),
        Footstep(RIGHT, np.array([0.0, -0.1, 0.01]), 0.0, 0.5),
        Footstep(LEFT, np.array([0.3, 0.1, 0.01]), 0.0, 1.0),
        Footstep(RIGHT, np.array([0.6, -0.1, 0.01]), 0.0, 1.5),
        Footstep(LEFT, np.array([0.9, 0.1, 0.01]), 0.0, 2.0),
    ),
    com_samples_in_world=np.array([[0.0, 0.0, 0.0, 0.66, 0.0, 0.0, 0.0], [3.0, 0.9, 0.0, 0.66, 0.3, 0.0, 0.0]]),
    com_height_m=0.65,
)
WALKED = walked_plan(PLAN, 0, 0.4)
# Standing on the right foot (footsteps[1]) from t = 0.5 s, the left heading for footsteps[2].
CLOCK = StepClock(diag.PHASE_SINGLE_SUPPORT_RIGHT, RIGHT, step_index=2, step_start_s=0.5, lift_off_s=0.5)
STANCE_XY = np.array([0.0, -0.1])
NOMINAL = guarded_step_nominal(CONFIG, WALKED, 2, STANCE_XY)


def lip_on_plan(remaining_s: float, forward_error_m: float = 0.0) -> LipState:
    """A measured DCM whose LIP prediction for the touchdown ``remaining_s`` from now is footsteps[2]'s
    nominal DCM, moved forward by ``forward_error_m`` [m] now."""
    w = WALKED.omega_1_s
    dcm = STANCE_XY + (WALKED.nominal_dcm_in_world[2] - STANCE_XY) * np.exp(-w * remaining_s)
    return LipState(np.array([dcm[0] - 0.05, dcm[1], 0.66]), dcm + np.array([forward_error_m, 0.0]), w)


def test_frames_rotate_by_the_heading_and_point_y_outward():
    np.testing.assert_allclose(heading_frame(np.pi / 2) @ [1.0, 0.0], [0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(step_frame(0.0, LEFT) @ [0.0, 1.0], [0.0, 1.0])
    np.testing.assert_allclose(step_frame(0.0, RIGHT) @ [0.0, 1.0], [0.0, -1.0])


def test_an_uncrossed_planned_foothold_is_not_moved():
    assert NOMINAL.found and NOMINAL.moved_m == 0.0
    np.testing.assert_array_equal(NOMINAL.xy, [0.3, 0.1])


def test_on_plan_the_law_lands_on_the_planned_foothold_and_moves_with_the_dcm_error():
    remaining_s = 0.3
    on_plan = place_swing_foot(CONFIG, WALKED, CLOCK, STANCE_XY, NOMINAL, lip_on_plan(remaining_s), no_corrections(),
                               remaining_s)
    np.testing.assert_allclose(on_plan.xy, [0.3, 0.1], atol=1e-12)
    assert on_plan.clamped_m == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(on_plan.predicted_dcm_in_world, WALKED.nominal_dcm_in_world[2], atol=1e-12)
    error_m = 0.01
    ahead = place_swing_foot(CONFIG, WALKED, CLOCK, STANCE_XY, NOMINAL, lip_on_plan(remaining_s, error_m),
                             no_corrections(), remaining_s)
    gain = offset_decay_gain(WALKED.omega_1_s, 0.5, CONFIG.placement_decay_per_step)
    growth = np.exp(WALKED.omega_1_s * remaining_s)
    assert ahead.xy[0] - 0.3 == pytest.approx(gain * growth * error_m)
    assert ahead.xy[1] == pytest.approx(0.1)


def test_a_learnt_bias_is_removed_from_the_prediction():
    remaining_s = 0.3
    bias = {LEFT: np.array([0.02, 0.0]), RIGHT: np.zeros(2)}
    corrected = place_swing_foot(CONFIG, WALKED, CLOCK, STANCE_XY, NOMINAL, lip_on_plan(remaining_s),
                                 LearntCorrections(bias, np.zeros(2)), remaining_s)
    gain = offset_decay_gain(WALKED.omega_1_s, 0.5, CONFIG.placement_decay_per_step)
    assert corrected.xy[0] - 0.3 == pytest.approx(-gain * 0.02)


def test_touchdown_learns_the_bias_and_the_integral_without_changing_its_input():
    dcm = WALKED.nominal_dcm_in_world[2] + np.array([0.01, -0.02])
    before = LearntCorrections({LEFT: np.zeros(2), RIGHT: np.zeros(2)}, np.zeros(2), dcm + np.array([0.04, 0.0]))
    kept = copy.deepcopy(before)
    after = corrections_at_touchdown(CONFIG, WALKED, before, 2, LEFT, dcm)
    rate = CONFIG.prediction_bias_rate
    np.testing.assert_allclose(after.prediction_bias_in_heading[LEFT],
                               np.clip([rate * 0.04, 0.0], -CONFIG.prediction_bias_max_m, CONFIG.prediction_bias_max_m))
    np.testing.assert_array_equal(after.prediction_bias_in_heading[RIGHT], np.zeros(2))
    # Step frame of a left foot at heading 0 is the world frame.
    np.testing.assert_allclose(after.dcm_error_integral_in_step, [0.01, -0.02], atol=1e-12)
    assert after.last_prediction_in_world is None
    np.testing.assert_array_equal(before.last_prediction_in_world, kept.last_prediction_in_world)
    np.testing.assert_array_equal(before.prediction_bias_in_heading[LEFT], kept.prediction_bias_in_heading[LEFT])
    # Without a rate nothing is learnt into the bias and the prediction is kept.
    frozen = corrections_at_touchdown(dataclasses.replace(CONFIG, prediction_bias_rate=0.0), WALKED, before, 2, LEFT,
                                      dcm)
    np.testing.assert_array_equal(frozen.prediction_bias_in_heading[LEFT], np.zeros(2))
    assert frozen.last_prediction_in_world is before.last_prediction_in_world


def test_the_target_moves_until_it_freezes():
    target = np.array([0.25, 0.1, 0.0])
    time_s = 0.5 + 0.2  # 40 % of the 0.5 s step
    moving = adapt_swing_target(CONFIG, WALKED, CLOCK, STANCE_XY, NOMINAL, lip_on_plan(0.3), no_corrections(), time_s,
                                target)
    np.testing.assert_allclose(moving.target_in_world, [0.3, 0.1, 0.01 - CONFIG.touchdown_sink_m], atol=1e-12)
    assert moving.clock == CLOCK
    assert moving.corrections.last_prediction_in_world is not None
    late = 0.5 + CONFIG.swing_target_freeze_phase * 0.5
    frozen = adapt_swing_target(CONFIG, WALKED, CLOCK, STANCE_XY, NOMINAL, lip_on_plan(0.3), no_corrections(), late,
                                target)
    assert frozen.target_in_world is target and frozen.clock is CLOCK


def test_an_out_of_reach_step_touches_down_earlier():
    # 0.33 s into the 0.5 s step, the DCM 0.3 m ahead of plan: the earliest touchdown is 0.45 s.
    elapsed_s = 0.33
    lip = lip_on_plan(0.5 - elapsed_s, forward_error_m=0.3)
    scheduled = place_swing_foot(CONFIG, WALKED, CLOCK, STANCE_XY, NOMINAL, lip, no_corrections(), 0.5 - elapsed_s)
    assert scheduled.clamped_m > CONFIG.timing_clamp_tolerance_m  # the case this test is about
    adapted = adapt_swing_target(CONFIG, WALKED, CLOCK, STANCE_XY, NOMINAL, lip, no_corrections(),
                                 0.5 + elapsed_s, np.zeros(3))
    duration_s = adapted.clock.step_duration_s(WALKED.footsteps)
    assert max(CONFIG.min_step_duration_s, elapsed_s + CONFIG.min_remaining_swing_s) <= duration_s < 0.5
    earlier = place_swing_foot(CONFIG, WALKED, adapted.clock, STANCE_XY, NOMINAL, lip, no_corrections(),
                               duration_s - elapsed_s)
    assert earlier.clamped_m <= CONFIG.timing_clamp_tolerance_m
    # No room left to shorten: None.
    assert shortened_duration_s(CONFIG, WALKED, CLOCK, STANCE_XY, NOMINAL, lip, no_corrections(),
                                0.5 - CONFIG.min_remaining_swing_s, 0.5) is None


def test_foothold_tests_come_from_the_plan():
    assert foothold_admissible(WALKED, 2) is None
    calls = []

    def model(x_m: float, y_m: float, level_m: float) -> bool:
        calls.append((x_m, y_m, level_m))
        return True

    modelled = walked_plan(dataclasses.replace(PLAN, foothold_admissible=model), 0, 0.4)
    assert foothold_admissible(modelled, 2)(np.array([0.3, 0.1]))
    assert calls == [(0.3, 0.1, pytest.approx(0.01 - FOOT_RADIUS_M))]
    # A step 0.2 m up at x = 0.5 m: footsteps[2]'s level (ground) is admissible before it, not on it.
    terrain = walked_plan(dataclasses.replace(PLAN, terrain_height_m=lambda x, y: 0.0 if x < 0.5 else 0.2), 0, 0.4)
    test = foothold_admissible(terrain, 2)
    assert test(np.array([0.3, 0.1]))
    assert not test(np.array([0.8, 0.1]))


def test_the_step_after_the_swing_is_predicted_on_plan():
    remaining_s = 0.3
    landing = np.array([0.3, 0.1, 0.01])
    predicted = predicted_next_landing(CONFIG, WALKED, CLOCK, STANCE_XY, lip_on_plan(remaining_s), no_corrections(),
                                       landing, remaining_s)
    np.testing.assert_allclose(predicted, [0.6, -0.1, 0.01 - CONFIG.touchdown_sink_m], atol=1e-9)
    # Its DCM chain: the touchdown DCM on footsteps[2] carried over the next step is footsteps[3]'s nominal DCM.
    at_first = predict_dcm(STANCE_XY, lip_on_plan(remaining_s).dcm_in_world, remaining_s, WALKED.omega_1_s)
    np.testing.assert_allclose(predict_dcm(landing[:2], at_first, 0.5, WALKED.omega_1_s),
                               WALKED.nominal_dcm_in_world[3], atol=1e-9)
