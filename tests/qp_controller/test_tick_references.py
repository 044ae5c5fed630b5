"""qp_controller.tick_references: pure (same input, same output, nothing changed) and the references it builds."""

import copy
import dataclasses

import numpy as np
import pytest

from qp_controller import diagnostics as diag
from qp_controller.controller_config import ControllerConfig
from qp_controller.foot_placement import GRAVITY_M_S2
from qp_controller.gait.lip_state import LipState
from qp_controller.gait.step_clock import StepClock
from qp_controller.gait.walked_plan import walked_plan
from qp_controller.model_terms import ModelTerms
from qp_controller.plan import FEET, Footstep, WalkingPlan
from qp_controller.swing_trajectory import SwingSample
from qp_controller.tick_references import (
    TickState,
    closest_on_segment,
    lip_contact_point,
    tick_references,
    tick_weights,
    yaw_matrix,
)

LEFT, RIGHT = FEET
CONFIG = ControllerConfig()
JOINTS = ("left_hip_yaw", "left_hip_roll", "left_hip_pitch", "left_knee",
          "right_hip_yaw", "right_hip_roll", "right_hip_pitch", "right_knee")
PLAN = WalkingPlan(
    footsteps=(
        Footstep(LEFT, np.array([0.0, 0.1, 0.01]), 0.0, 0.0),
        Footstep(RIGHT, np.array([0.0, -0.1, 0.01]), 0.0, 0.5),
        Footstep(LEFT, np.array([0.3, 0.1, 0.01]), 0.2, 1.0),
        Footstep(RIGHT, np.array([0.6, -0.1, 0.01]), 0.2, 1.4),
    ),
    # t [s], CoM xyz [m], CoM velocity [m/s]
    com_samples_in_world=np.array([[0.0, 0.0, 0.0, 0.66, 0.0, 0.0, 0.0], [2.0, 0.6, 0.0, 0.66, 0.3, 0.0, 0.0]]),
    com_height_m=0.65,
)
WALKED = walked_plan(PLAN, 0, 0.4)
STANCE = np.array([0.0, -0.1, 0.01])
OTHER = np.array([0.0, 0.1, 0.01])
SAMPLE = SwingSample(np.array([0.1, 0.1, 0.06]), np.array([0.5, 0.0, 0.1]), np.array([1.0, 0.0, -2.0]))


def terms(com_in_world=(0.05, -0.1, 0.66), swing_offset=(0.0, 0.0, -0.01)) -> ModelTerms:
    nv = 6 + len(JOINTS)
    com = np.array(com_in_world)
    return ModelTerms(
        mass_matrix=np.eye(nv), bias_forces=np.zeros(nv), com_in_world=com,
        com_velocity_in_world=np.array([0.2, 0.0, 0.01]), com_jacobian=np.zeros((3, nv)), com_drift=np.zeros(3),
        foot_positions_in_world={LEFT: SAMPLE.position_in_world + np.array(swing_offset), RIGHT: STANCE.copy()},
        foot_velocities_in_world={LEFT: SAMPLE.velocity_in_world.copy(), RIGHT: np.zeros(3)},
        foot_jacobians={foot: np.zeros((3, nv)) for foot in FEET}, foot_drifts={foot: np.zeros(3) for foot in FEET},
        world_R_base=yaw_matrix(0.05), base_angular_velocity_in_base=np.array([0.0, 0.1, 0.0]),
        joint_positions_rad=np.linspace(-0.2, 0.5, len(JOINTS)), joint_velocities_rad_s=np.full(len(JOINTS), 0.1),
    )


def single_support_state(time_s: float = 0.7, **changes) -> TickState:
    clock = StepClock(diag.PHASE_SINGLE_SUPPORT_RIGHT, RIGHT, step_index=2, step_start_s=0.5, lift_off_s=0.5)
    state = TickState(time_s, clock, WALKED, LipState(np.array([0.05, -0.1, 0.66]), np.array([0.1, -0.08]), 3.9),
                      STANCE.copy(), OTHER.copy(), 0.64, SAMPLE, 0.5, np.linspace(-1.0, 1.0, len(JOINTS)))
    return dataclasses.replace(state, **changes)


def flatten(result) -> list:
    r = result.references
    return [r.com_acceleration_in_world, *r.foot_acceleration_in_world.values(), r.foot_in_stance,
            r.base_angular_acceleration_in_base, r.joint_acceleration_rad_s2, r.previous_torques_nm,
            r.friction_coefficient, result.weights, result.com_position_error_in_world,
            result.com_velocity_error_in_world, result.swing_foot_error_m]


def assert_same(a, b):
    for x, y in zip(flatten(a), flatten(b), strict=True):
        if isinstance(x, np.ndarray):
            assert np.array_equal(x, y)
        else:
            assert x == y


def assert_terms_equal(a: ModelTerms, b: ModelTerms):
    for field in dataclasses.fields(ModelTerms):
        x, y = getattr(a, field.name), getattr(b, field.name)
        if isinstance(x, dict):
            assert x.keys() == y.keys() and all(np.array_equal(x[k], y[k]) for k in x)
        else:
            assert np.array_equal(x, y)


@pytest.mark.parametrize("phase", ["single_support", "initial_double_support"])
def test_same_input_same_output_and_nothing_changed(phase):
    state = single_support_state()
    if phase == "initial_double_support":
        state = dataclasses.replace(state, clock=StepClock(diag.PHASE_DOUBLE_SUPPORT, RIGHT), swing=None,
                                    com_height_blend_duration_s=None, time_s=0.2)
    model = terms()
    state_before, model_before = copy.deepcopy(state), copy.deepcopy(model)
    first = tick_references(CONFIG, JOINTS, model, state)
    second = tick_references(CONFIG, JOINTS, model, state)
    assert_same(first, second)
    assert_terms_equal(model, model_before)
    for field in dataclasses.fields(TickState):
        x, y = getattr(state, field.name), getattr(state_before, field.name)
        if isinstance(x, np.ndarray):
            assert np.array_equal(x, y)
        elif isinstance(x, (LipState, SwingSample)):
            assert all(np.array_equal(getattr(x, f.name), getattr(y, f.name)) for f in dataclasses.fields(x))
        elif field.name != "walked":
            assert x == y


def test_swing_foot_tracks_the_sample_with_pd_feedback():
    result = tick_references(CONFIG, JOINTS, terms(swing_offset=(0.0, 0.0, -0.01)), single_support_state())
    references = result.references
    assert references.foot_in_stance == {LEFT: False, RIGHT: True}
    # 1 cm below the sample, same velocity: f̈ = f̈_ref + kp * 0.01 m on z.
    np.testing.assert_allclose(references.foot_acceleration_in_world[LEFT],
                               SAMPLE.acceleration_in_world + np.array([0.0, 0.0, CONFIG.swing_kp * 0.01]), atol=1e-9)
    assert np.array_equal(references.foot_acceleration_in_world[RIGHT], np.zeros(3))
    assert result.swing_foot_error_m == pytest.approx(0.01)


def test_com_follows_the_lip_about_the_stance_foot():
    result = tick_references(CONFIG, JOINTS, terms(com_in_world=(0.05, -0.1, 0.66)), single_support_state())
    com_acc = result.references.com_acceleration_in_world
    gain = (GRAVITY_M_S2 + com_acc[2]) / (0.66 - STANCE[2])
    assert com_acc[0] == pytest.approx(gain * 0.05)
    assert com_acc[1] == pytest.approx(0.0, abs=1e-12)
    # At the step's start the height reference is the touchdown height above the stance foot (0.64 m).
    at_start = tick_references(CONFIG, JOINTS, terms(), single_support_state(time_s=0.5))
    expected = CONFIG.com_height_kp * (STANCE[2] + 0.64 - 0.66) - CONFIG.com_height_kd * 0.01
    assert at_start.references.com_acceleration_in_world[2] == pytest.approx(expected)


def test_tracking_errors_are_planned_minus_measured():
    model = terms()
    result = tick_references(CONFIG, JOINTS, model, single_support_state(time_s=0.7))
    planned_position, planned_velocity = PLAN.com_reference_at(0.7)
    np.testing.assert_array_equal(result.com_position_error_in_world, planned_position - model.com_in_world)
    np.testing.assert_array_equal(result.com_velocity_error_in_world, planned_velocity - model.com_velocity_in_world)


def test_a_swing_sample_outside_single_support_is_refused():
    state = single_support_state(clock=StepClock(diag.PHASE_DOUBLE_SUPPORT, RIGHT))
    with pytest.raises(ValueError, match="give one exactly in single support"):
        tick_references(CONFIG, JOINTS, terms(), state)
    with pytest.raises(ValueError, match="'single_support_right'"):
        tick_references(CONFIG, JOINTS, terms(), single_support_state(swing=None))


def test_base_orientation_is_weighted_up_only_between_steps():
    between = StepClock(diag.PHASE_DOUBLE_SUPPORT, LEFT, step_index=3)
    assert tick_weights(CONFIG, between).base_orientation == CONFIG.double_support_base_orientation_weights
    assert tick_weights(CONFIG, StepClock(diag.PHASE_DOUBLE_SUPPORT, RIGHT)) is CONFIG.weights
    assert tick_weights(CONFIG, single_support_state().clock) is CONFIG.weights


def test_initial_double_support_contact_point_lies_between_the_feet():
    state = single_support_state(clock=StepClock(diag.PHASE_DOUBLE_SUPPORT, RIGHT), swing=None,
                                 lip=LipState(np.array([0.0, 0.0, 0.66]), np.array([0.02, 0.03]), 3.9))
    r = lip_contact_point(CONFIG, state)
    assert r[2] == pytest.approx(0.01)
    assert r[0] == pytest.approx(0.0)  # on the segment x = 0 between the feet
    assert -0.1 <= r[1] <= 0.1
    # Between steps it is the stance foot.
    between = dataclasses.replace(state, clock=StepClock(diag.PHASE_DOUBLE_SUPPORT, RIGHT, step_index=3))
    assert np.array_equal(lip_contact_point(CONFIG, between), STANCE)


def test_geometry_helpers():
    np.testing.assert_allclose(yaw_matrix(np.pi / 2) @ np.array([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0], atol=1e-12)
    a, b = np.array([0.0, 0.0]), np.array([1.0, 0.0])
    np.testing.assert_array_equal(closest_on_segment(np.array([0.3, 2.0]), a, b), [0.3, 0.0])
    np.testing.assert_array_equal(closest_on_segment(np.array([-1.0, 0.5]), a, b), a)
    np.testing.assert_array_equal(closest_on_segment(np.array([5.0, 0.5]), a, b), b)
