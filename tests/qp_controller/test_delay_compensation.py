"""The state a delayed command acts on: d semi-implicit Euler steps of the measured state, checked by
hand and against PyBullet's next tick."""

import numpy as np
import pinocchio as pin

from qp_controller.delay_compensation import predicted_state
from qp_controller.model_terms import RobotState, state_from_observation
from qp_controller.robot_model import load_robot_model
from sim_bridge.backend import InitialState
from sim_bridge.pybullet_backend import PyBulletBackend

DT_S = 1e-3


def _state(model) -> RobotState:
    q = pin.neutral(model)
    q[:3] = (0.1, -0.2, 0.9)
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.05, -0.1, 0.3)).coeffs()
    q[7:] = np.linspace(-0.3, 0.4, model.nq - 7)
    v = np.linspace(-0.5, 0.7, model.nv)
    return RobotState(q=q, v=v)


def test_no_delay_is_the_measured_state():
    model = load_robot_model().model
    state = _state(model)
    assert predicted_state(model, state, np.ones(model.nv), DT_S, 0) is state


def test_one_tick_is_one_semi_implicit_euler_step():
    model = load_robot_model().model
    state = _state(model)
    accelerations = np.linspace(3.0, -2.0, model.nv)
    predicted = predicted_state(model, state, accelerations, DT_S, 1)
    v_next = state.v + DT_S * accelerations
    assert np.array_equal(predicted.v, v_next)
    assert np.allclose(predicted.q[7:], state.q[7:] + DT_S * v_next[6:], rtol=0, atol=1e-15)
    assert np.array_equal(predicted.q, pin.integrate(model, state.q, DT_S * v_next))
    # Without a previous solution the velocity is carried on unchanged.
    coasting = predicted_state(model, state, None, DT_S, 1)
    assert np.array_equal(coasting.v, state.v)
    assert not np.allclose(coasting.q, state.q)


def test_the_prediction_is_closer_to_pybullets_next_tick_than_the_measured_state():
    robot = load_robot_model()
    torques = {"left_knee": 8.0, "right_knee": -6.0, "left_hip_pitch": -4.0, "right_hip_roll": 3.0}
    with PyBulletBackend() as backend:
        observations = [backend.reset(InitialState(np.array([0.0, 0.0, 1.2]), 0.2, {"left_knee": 0.5}))]
        for _ in range(3):  # in the air: no contact changes the acceleration between the ticks
            observations.append(backend.step(torques))
    states = [state_from_observation(robot, observation) for observation in observations]
    before, now, after = states[1], states[2], states[3]
    accelerations = (now.v - before.v) / DT_S  # what the torques do at this state, by finite difference
    predicted = predicted_state(robot.model, now, accelerations, DT_S, 1)
    joint_error = np.abs(predicted.q[7:] - after.q[7:]).max()
    stale_error = np.abs(now.q[7:] - after.q[7:]).max()
    assert joint_error < 0.05 * stale_error, (joint_error, stale_error)
    assert np.abs(predicted.v - after.v).max() < 0.05 * np.abs(now.v - after.v).max()
