"""The fast tick path (state_from_observation, compute_model_terms, build_qp) gives the same numbers
as the slow, obviously-correct reference path in qp_controller.build_reference."""

import numpy as np
import pinocchio as pin
import pytest

from qp_controller.build import build_qp
from qp_controller.build_reference import (
    build_qp_reference,
    compute_model_terms_reference,
    state_from_observation_reference,
)
from qp_controller.model_terms import compute_model_terms, state_from_observation
from qp_controller.plan import FEET
from qp_controller.references import QpWeights, TaskReferences
from qp_controller.robot_model import load_robot_model
from sim_bridge.observation import BaseState, FootContact, Observation

SEEDS = range(12)


@pytest.fixture(scope="module")
def robot():
    return load_robot_model()


def _random_observation(robot, rng: np.random.Generator) -> Observation:
    world_T_base = np.eye(4)
    world_T_base[:3, :3] = pin.exp3(rng.normal(size=3))
    world_T_base[:3, 3] = rng.normal(size=3)
    lower, upper = robot.position_lower_rad, robot.position_upper_rad
    joints = rng.uniform(lower, upper)
    contact = FootContact(False, np.zeros(3), np.zeros(3))
    return Observation(
        time_s=0.0,
        tick=0,
        base=BaseState(world_T_base, rng.normal(size=3), rng.normal(size=3)),
        joint_positions_rad=dict(zip(robot.joint_names, joints)),
        joint_velocities_rad_s=dict(zip(robot.joint_names, rng.normal(scale=2.0, size=robot.n_actuated))),
        com_position_in_world=np.zeros(3),
        com_velocity_in_world=np.zeros(3),
        foot_contacts={foot: contact for foot in FEET},
    )


def _random_references(robot, rng: np.random.Generator, seed: int) -> TaskReferences:
    na = robot.n_actuated
    return TaskReferences(
        com_acceleration_in_world=rng.normal(size=3),
        foot_acceleration_in_world={foot: rng.normal(scale=5.0, size=3) for foot in FEET},
        # Every stance combination is covered by the seeds (the cached H and u depend on it).
        foot_in_stance={FEET[0]: bool(seed & 1), FEET[1]: bool(seed & 2)},
        base_angular_acceleration_in_base=rng.normal(size=3),
        joint_acceleration_rad_s2=rng.normal(scale=10.0, size=na),
        previous_torques_nm=rng.normal(scale=30.0, size=na),
        friction_coefficient=float(rng.uniform(0.4, 1.0)),
        max_normal_force_n=float(rng.uniform(500.0, 2000.0)),
        joint_limit_horizon_s=float(rng.uniform(0.02, 0.1)),
    )


def _assert_close(fast, reference, name):
    fast, reference = np.asarray(fast), np.asarray(reference)
    assert fast.shape == reference.shape, f"{name}: shape {fast.shape} != {reference.shape}"
    scale = max(1.0, float(np.max(np.abs(reference))))
    error = float(np.max(np.abs(fast - reference))) / scale
    assert error <= 1e-9, f"{name}: relative error {error:.3e} > 1e-9"


@pytest.mark.parametrize("seed", SEEDS)
def test_state_and_model_terms_match_reference(robot, seed):
    rng = np.random.default_rng(seed)
    observation = _random_observation(robot, rng)
    fast_state = state_from_observation(robot, observation)
    reference_state = state_from_observation_reference(robot, observation)
    _assert_close(fast_state.q, reference_state.q, "q")
    _assert_close(fast_state.v, reference_state.v, "v")
    fast = compute_model_terms(robot, robot.model.createData(), fast_state)
    reference = compute_model_terms_reference(robot, robot.model.createData(), reference_state)
    for field in reference.__dataclass_fields__:
        fast_value, reference_value = getattr(fast, field), getattr(reference, field)
        if isinstance(reference_value, dict):
            assert fast_value.keys() == reference_value.keys()
            for foot in reference_value:
                _assert_close(fast_value[foot], reference_value[foot], f"{field}[{foot}]")
        else:
            _assert_close(fast_value, reference_value, field)


@pytest.mark.parametrize("seed", SEEDS)
def test_build_qp_matches_reference_builder(robot, seed):
    rng = np.random.default_rng(100 + seed)
    state = state_from_observation_reference(robot, _random_observation(robot, rng))
    terms = compute_model_terms_reference(robot, robot.model.createData(), state)
    references = _random_references(robot, rng, seed)
    # Scalar and per-axis CoM weights are both in use.
    weights = QpWeights() if seed % 3 else QpWeights(com=(1e2, 2e2, 1e5))
    fast = build_qp(robot, terms, references, weights)
    reference = build_qp_reference(robot, terms, references, weights)
    assert fast.layout == reference.layout
    for name in ("H", "g", "A", "b", "C", "lower", "upper"):
        _assert_close(getattr(fast, name), getattr(reference, name), name)


def test_build_qp_is_pure_and_read_only(robot):
    rng = np.random.default_rng(7)
    terms = compute_model_terms(
        robot, robot.model.createData(), state_from_observation(robot, _random_observation(robot, rng))
    )
    references = _random_references(robot, rng, 3)
    first = build_qp(robot, terms, references)
    second = build_qp(robot, terms, _random_references(robot, np.random.default_rng(8), 0))
    again = build_qp(robot, terms, references)
    # A later build never changes an earlier problem (no shared mutable buffers).
    for name in ("H", "g", "A", "b", "C", "lower", "upper"):
        assert np.array_equal(getattr(first, name), getattr(again, name)), name
        assert not getattr(first, name).flags.writeable, name
    assert not np.array_equal(first.g, second.g)


def test_build_qp_sees_a_changed_weight(robot):
    rng = np.random.default_rng(9)
    terms = compute_model_terms(
        robot, robot.model.createData(), state_from_observation(robot, _random_observation(robot, rng))
    )
    references = _random_references(robot, rng, 3)
    default = build_qp(robot, terms, references, QpWeights())
    heavier = build_qp(robot, terms, references, QpWeights(posture=1e3))
    reference = build_qp_reference(robot, terms, references, QpWeights(posture=1e3))
    assert not np.allclose(default.H, heavier.H)
    _assert_close(heavier.H, reference.H, "H")


@pytest.mark.parametrize(
    "axis_angle",
    [(0.0, 0.0, 0.0), (0.3, -0.2, 0.1), (3.1, 0.0, 0.0), (0.0, 3.0, 0.2), (0.1, 0.0, -3.1), (2.0, 2.0, 0.5)],
)
def test_base_quaternion_matches_pinocchio_on_every_branch(robot, axis_angle):
    # Angles near pi make the trace negative, so each largest-diagonal branch is taken.
    rng = np.random.default_rng(3)
    observation = _random_observation(robot, rng)
    observation.base.world_T_base[:3, :3] = pin.exp3(np.array(axis_angle))
    expected = pin.Quaternion(observation.base.world_T_base[:3, :3])
    expected.normalize()
    q = state_from_observation(robot, observation).q
    np.testing.assert_allclose(q[3:7], expected.coeffs(), rtol=0.0, atol=1e-15)


def test_build_qp_accepts_unhashable_array_weights(robot):
    rng = np.random.default_rng(11)
    terms = compute_model_terms(
        robot, robot.model.createData(), state_from_observation(robot, _random_observation(robot, rng))
    )
    references = _random_references(robot, rng, 1)
    weights = QpWeights(com=np.array([1e2, 1e2, 1e5]))
    fast = build_qp(robot, terms, references, weights)
    reference = build_qp_reference(robot, terms, references, weights)
    for name in ("H", "g"):
        _assert_close(getattr(fast, name), getattr(reference, name), name)


def _owns_its_memory(array: np.ndarray) -> bool:
    # An array that neither owns its buffer nor references the owner would dangle once a
    # temporary Pinocchio object (e.g. the Motion behind Motion.linear) is freed.
    while not array.flags.owndata:
        if not isinstance(array.base, np.ndarray):
            return False
        array = array.base
    return True


def test_model_terms_never_alias_pinocchio_data_or_temporaries(robot):
    rng = np.random.default_rng(5)
    data = robot.model.createData()
    state = state_from_observation(robot, _random_observation(robot, rng))
    terms = compute_model_terms(robot, data, state)
    snapshot = {}
    for field in terms.__dataclass_fields__:
        value = getattr(terms, field)
        for key, array in (value.items() if isinstance(value, dict) else [(None, value)]):
            assert _owns_its_memory(array), (field, key)
            snapshot[(field, key)] = array.copy()
    # A second tick on the same data must not change the first tick's terms.
    compute_model_terms(robot, data, state_from_observation(robot, _random_observation(robot, rng)))
    for (field, key), expected in snapshot.items():
        value = getattr(terms, field)
        assert np.array_equal(value[key] if key is not None else value, expected), (field, key)
