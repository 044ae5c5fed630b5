import numpy as np
import pytest

from qp_controller.foot_placement import (
    PlacementLimits,
    angular_momentum_velocity,
    bisect_step_length,
    keep_on_level,
    next_apex_velocity,
    nominal_step_dcms,
    offset_decay_gain,
    omega,
    place_next_foot,
)
from qp_controller.swing_trajectory import swing_sample, swing_sample_timed


def test_swing_profile_has_zero_velocity_at_both_ends_and_reaches_apex():
    start, target = np.array([0.0, -0.1, 0.01]), np.array([0.3, -0.1, 0.09])
    begin = swing_sample(start, target, 0.0, 0.4, 0.08)
    middle = swing_sample(start, target, 0.2, 0.4, 0.08)
    end = swing_sample(start, target, 0.4, 0.4, 0.08)
    assert np.allclose(begin.velocity_in_world, 0.0)
    assert np.allclose(end.velocity_in_world, 0.0)
    assert np.allclose(end.position_in_world, target)
    assert middle.position_in_world[2] == pytest.approx(0.17)
    assert middle.position_in_world[0] == pytest.approx(0.15)


def test_nominal_dcm_gives_the_nominal_footstep():
    feet = np.array([[0.0, 0.1], [0.3, -0.1], [0.6, 0.1], [0.75, -0.1]])
    dcms = nominal_step_dcms(feet, np.full(4, 0.4), 0.65)
    predicted_now = feet[0] + (dcms[1] - feet[0]) * np.exp(-omega(0.65) * 0.4)
    target = place_next_foot(feet[0], 0.0, False, predicted_now, 0.4, feet[1], dcms[1], 0.65)
    assert np.allclose(target, feet[1])


def test_placement_never_crosses_the_stance_foot():
    target = place_next_foot(
        np.zeros(2), 0.0, swing_is_left=False, dcm_xy=np.array([0.0, 0.2]), remaining_s=0.3,
        nominal_next_xy=np.array([0.3, -0.2]), nominal_next_dcm_xy=np.array([0.3, -0.2]), com_height_m=0.65,
        limits=PlacementLimits(min_lateral_m=0.12),
    )
    assert target[1] == pytest.approx(-0.12)


def test_timed_swing_lands_at_the_target_height_at_the_scheduled_time_moving_down():
    start, target = np.array([0.0, -0.1, 0.01]), np.array([0.6, -0.1, 0.09])
    at_end = swing_sample_timed(start, target, 0.4, 0.4, 0.08, touchdown_speed_m_s=0.3)
    assert at_end.position_in_world == pytest.approx(target)
    assert at_end.velocity_in_world[2] == pytest.approx(-0.3)
    # Horizontal motion is over before touchdown: the foot comes down onto the tread from above.
    late = swing_sample_timed(start, target, 0.36, 0.4, 0.08)
    assert late.position_in_world[:2] == pytest.approx(target[:2])
    assert late.position_in_world[2] > target[2] + 0.005
    apex = swing_sample_timed(start, target, 0.18, 0.4, 0.08)
    assert apex.position_in_world[2] == pytest.approx(0.17)
    # Past the schedule the reference keeps descending until contact is detected.
    assert swing_sample_timed(start, target, 0.5, 0.4, 0.08).position_in_world[2] == pytest.approx(0.06)


def test_offset_decay_gain_shrinks_the_dcm_error_by_the_asked_ratio_in_the_lip():
    w, duration, ratio = omega(0.7), 0.4, 0.6
    gain = offset_decay_gain(w, duration, ratio)
    error = 0.05
    # Foot moved by gain * error; the DCM error after the next step is foot offset + (error - foot offset) e^{wT}.
    next_error = gain * error + (error - gain * error) * np.exp(w * duration)
    assert next_error == pytest.approx(ratio * error)
    assert offset_decay_gain(w, duration, 1.0) == pytest.approx(1.0)


def test_keep_on_level_bisects_back_from_a_stair_edge():
    def height(x, y):
        return 0.16 if 1.0 <= x < 1.4 else 0.08

    nominal, target = np.array([1.2, 0.1]), np.array([0.95, 0.1])
    kept = keep_on_level(nominal, target, 0.16, height, edge_margin_m=0.06)
    assert 1.06 <= kept[0] < 1.07
    assert kept[1] == pytest.approx(0.1)
    inside = np.array([1.15, 0.12])
    assert keep_on_level(nominal, inside, 0.16, height) is inside


def test_angular_momentum_velocity_adds_the_centroidal_spin_to_the_com_velocity():
    v = angular_momentum_velocity(np.array([0.3, -0.1, 0.0]), np.array([2.0, 1.0, 0.5]), 20.0, 0.7)
    assert v == pytest.approx([0.3 + 1.0 / 14.0, -0.1 - 2.0 / 14.0])


def test_bisect_step_length_keeps_a_feasible_step_and_fixes_a_too_fast_apex():
    w = omega(0.65)
    # CoM 0.25 m ahead of the stance foot at 1.09 m/s at the switch: a 0.5 m step gives ~0.5 m/s.
    x, v = 0.25, 1.09
    assert 0.4 < next_apex_velocity(x, v, 0.5, w) < 0.6
    assert bisect_step_length(x, v, w, 0.5, (0.4, 0.6), (0.4, 0.6)) == pytest.approx(0.5)
    fast = next_apex_velocity(x, v, 0.4, w)
    assert fast > 0.6
    length = bisect_step_length(x, v, w, 0.4, (0.4, 0.6), (0.4, 0.6))
    assert 0.4 < length < 0.6
    assert next_apex_velocity(x, v, length, w) == pytest.approx(0.6, abs=1e-4)
    # Unreachable bound: the nearest end of the length range.
    assert bisect_step_length(x, 3.0, w, 0.5, (0.4, 0.6), (0.4, 0.6)) == pytest.approx(0.6)
