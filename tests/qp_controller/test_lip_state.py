"""qp_controller.gait.lip_state: the measured DCM and ω about the stance foot."""

import numpy as np
import pytest

from qp_controller.foot_placement import GRAVITY_M_S2, angular_momentum_velocity
from qp_controller.gait.lip_state import MIN_LIP_HEIGHT_M, measure_lip_state, unmeasured_lip_state

COM = np.array([0.1, -0.05, 0.7])
VELOCITY = np.array([0.3, 0.1, 0.02])
MOMENTUM = np.array([0.4, -0.2, 0.1])


def test_dcm_is_com_plus_velocity_over_omega_of_the_height_above_the_stance_foot():
    lip = measure_lip_state(COM, VELOCITY, MOMENTUM, 30.0, 0.05, use_angular_momentum=False)
    omega = np.sqrt(GRAVITY_M_S2 / 0.65)
    assert lip.omega_1_s == pytest.approx(omega)
    np.testing.assert_allclose(lip.dcm_in_world, COM[:2] + VELOCITY[:2] / omega)
    assert lip.com_in_world is COM


def test_with_angular_momentum_the_dcm_uses_the_alip_velocity():
    lip = measure_lip_state(COM, VELOCITY, MOMENTUM, 30.0, 0.05, use_angular_momentum=True)
    velocity = angular_momentum_velocity(VELOCITY, MOMENTUM, 30.0, 0.65)
    assert not np.allclose(velocity, VELOCITY[:2])
    np.testing.assert_allclose(lip.dcm_in_world, COM[:2] + velocity / lip.omega_1_s)


def test_a_deep_crouch_is_measured_at_the_minimum_height():
    lip = measure_lip_state(COM, VELOCITY, MOMENTUM, 30.0, 0.6, use_angular_momentum=False)
    assert lip.omega_1_s == pytest.approx(np.sqrt(GRAVITY_M_S2 / MIN_LIP_HEIGHT_M))
    assert np.isnan(unmeasured_lip_state().omega_1_s)
