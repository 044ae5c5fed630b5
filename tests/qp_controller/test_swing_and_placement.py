import numpy as np
import pytest

from qp_controller.foot_placement import PlacementLimits, nominal_step_dcms, omega, place_next_foot
from qp_controller.swing_trajectory import swing_sample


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
