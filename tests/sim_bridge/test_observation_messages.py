"""The lockstep codec: Observation -> tick messages -> Observation, on PyBullet's observations
(DIRECT mode, a robot standing and one falling over) and on hand-made ones for the rotations
the quaternion algorithm branches on.

Equality: what the messages carry as float64 (joints, base position, CoM, contact forces, the
stamp) comes back exactly; what goes through the quaternion and the base-frame twist (orientation,
base velocities) comes back within ATOL, a few float64 roundings of values of order 1; what the
messages do not carry comes back NaN or empty (sim_bridge/observation_messages.py).
"""

import math

import numpy as np
import pytest

from ltl_locomotion.graph_contract import CONTACT_FEET
from sim_bridge.backend import InitialState
from sim_bridge.observation import BaseState, FootContact, Observation, quaternion_xyzw_of_rotation
from sim_bridge.observation_messages import (
    CONTACT_FORCE_THRESHOLD_N,
    ObservationEncoder,
    foot_force_field,
    observation_from_messages,
    observation_from_state,
    rotation_from_quaternion,
)
from sim_bridge.pybullet_backend import PyBulletBackend

# Orientation [-] and base velocities [m/s, rad/s] after the quaternion and base-frame round trip.
ATOL = 1e-12
STRAIGHT = InitialState(np.array([0.0, 0.0, 1.01]), 0.0, {})
BENT = InitialState(np.array([0.0, 0.0, 0.9]), 0.0, {"left_knee": 0.9, "right_knee": 0.9,
                                                     "left_hip_pitch": -0.45, "right_hip_pitch": -0.45})


def _pybullet_observations() -> list:
    """Every 50th tick of a robot standing straight (feet loaded) and of one collapsing (the base
    tumbling, feet leaving the ground)."""
    observations = []
    with PyBulletBackend() as backend:
        for initial_state, ticks in ((STRAIGHT, 200), (BENT, 1500)):
            observations.append(backend.reset(initial_state))
            for tick in range(1, ticks + 1):
                observation = backend.step({})
                if tick % 50 == 0:
                    observations.append(observation)
    return observations


@pytest.fixture(scope="module")
def pybullet_observations():
    return _pybullet_observations()


def _rotation(axis, angle_rad: float) -> np.ndarray:
    x, y, z = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    s, c = math.sin(angle_rad / 2.0), math.cos(angle_rad / 2.0)
    return rotation_from_quaternion(x * s, y * s, z * s, c)


def _hand_made(world_R_base: np.ndarray, tick: int = 1234) -> Observation:
    world_T_base = np.eye(4)
    world_T_base[:3, :3] = world_R_base
    world_T_base[:3, 3] = (1.5, -2.25, 0.875)
    return Observation(
        time_s=tick * 1e-3,
        tick=tick,
        base=BaseState(world_T_base, np.array([0.3, -0.1, 0.05]), np.array([0.02, 0.4, -1.5])),
        joint_positions_rad={"left_knee": 0.7, "right_knee": -0.1},
        joint_velocities_rad_s={"left_knee": -1.25, "right_knee": 3.0},
        com_position_in_world=np.array([1.5, -2.2, 0.69]),
        com_velocity_in_world=np.array([0.3, 0.0, 0.0]),
        foot_contacts={
            "left_foot": FootContact(True, np.array([1.0, -2.0, 150.0]), np.array([1.5, -2.1, 0.02])),
            # Not in contact but with a force left over: the message carries zero.
            "right_foot": FootContact(False, np.array([0.0, 0.0, 3.0]), np.array([1.5, -2.3, 0.2])),
        },
        non_foot_contact_links=("left_shank",),
    )


# Rotations about each axis by pi (trace -1: the three largest-diagonal branches), a general one
# (trace > 0) and one near pi about a skew axis (trace < 0).
HAND_MADE_ROTATIONS = {
    "identity": np.eye(3),
    "pi about x": _rotation((1, 0, 0), math.pi),
    "pi about y": _rotation((0, 1, 0), math.pi),
    "pi about z": _rotation((0, 0, 1), math.pi),
    "0.7 rad about (1, 2, 3)": _rotation((1, 2, 3), 0.7),
    "3.0 rad about (-2, 1, 0.5)": _rotation((-2, 1, 0.5), 3.0),
}


def _round_trip(observation: Observation, efforts_nm: dict | None = None):
    stamp_ns = observation.tick * 1_000_000
    messages = ObservationEncoder().encode(observation, stamp_ns, efforts_nm or {})
    return messages, observation_from_messages(messages.joint_state, messages.odometry, messages.com,
                                               messages.contacts)


def _assert_round_trip(observation: Observation, decoded: Observation) -> None:
    assert decoded.tick == observation.tick
    assert decoded.time_s == pytest.approx(observation.time_s, abs=1e-12)
    assert decoded.joint_positions_rad == {n: float(v) for n, v in observation.joint_positions_rad.items()}
    assert decoded.joint_velocities_rad_s == {n: float(v) for n, v in observation.joint_velocities_rad_s.items()}
    np.testing.assert_array_equal(decoded.base.position_in_world, observation.base.position_in_world)
    # The measured quaternion travels as it is (no rotation matrix in between); a hand-made
    # observation's is derived from its rotation once, by the encoder.
    assert decoded.base.orientation_xyzw == observation.base.quaternion_xyzw()
    if observation.base.orientation_xyzw is not None:
        assert decoded.base.orientation_xyzw == observation.base.orientation_xyzw
    np.testing.assert_allclose(decoded.base.world_R_base, observation.base.world_R_base, rtol=0, atol=ATOL)
    np.testing.assert_array_equal(decoded.base.world_T_base[3], [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_allclose(decoded.base.linear_velocity_base_in_world,
                               observation.base.linear_velocity_base_in_world, rtol=0, atol=ATOL)
    np.testing.assert_allclose(decoded.base.angular_velocity_base_in_world,
                               observation.base.angular_velocity_base_in_world, rtol=0, atol=ATOL)
    np.testing.assert_array_equal(decoded.com_position_in_world, observation.com_position_in_world)
    assert set(decoded.foot_contacts) == {"left_foot", "right_foot"}
    for foot, contact in observation.foot_contacts.items():
        got = decoded.foot_contacts[foot]
        sent = np.asarray(contact.force_in_world, dtype=float) if contact.in_contact else np.zeros(3)
        np.testing.assert_array_equal(got.force_in_world, sent)
        assert got.in_contact == bool(contact.in_contact and sent[2] > CONTACT_FORCE_THRESHOLD_N), foot
        assert np.isnan(got.position_in_world).all()
    # Not carried by the messages.
    assert np.isnan(decoded.com_velocity_in_world).all()
    assert decoded.non_foot_contact_links == ()


def test_pybullet_observations_round_trip(pybullet_observations):
    in_contact = [c.in_contact for o in pybullet_observations for c in o.foot_contacts.values()]
    # The sample holds loaded feet and feet in the air, a base upright and one far from it.
    assert any(in_contact) and not all(in_contact)
    tilts = [float(o.base.world_R_base[2, 2]) for o in pybullet_observations]
    assert max(tilts) > 0.99 and min(tilts) < 0.9, tilts
    for observation in pybullet_observations:
        _, decoded = _round_trip(observation)
        _assert_round_trip(observation, decoded)


@pytest.mark.parametrize("name", list(HAND_MADE_ROTATIONS))
def test_hand_made_observations_round_trip_for_every_quaternion_branch(name):
    observation = _hand_made(HAND_MADE_ROTATIONS[name])
    messages, decoded = _round_trip(observation)
    _assert_round_trip(observation, decoded)
    q = messages.odometry.pose.pose.orientation
    assert math.hypot(q.x, q.y, q.z, q.w) == pytest.approx(1.0, abs=1e-15)


def test_messages_carry_frames_stamp_and_the_applied_efforts():
    observation = _hand_made(np.eye(3), tick=61_002)
    messages, _ = _round_trip(observation, {"left_knee": 4.5})
    stamp = messages.joint_state.header.stamp
    assert (stamp.sec, stamp.nanosec) == (61, 2_000_000)
    assert messages.clock.clock == stamp
    assert messages.odometry.header.frame_id == "world" and messages.odometry.child_frame_id == "base"
    assert messages.com.header.frame_id == "world"
    assert [m.header.frame_id for m in messages.contacts.values()] == ["world", "world"]
    assert list(messages.joint_state.name) == ["left_knee", "right_knee"]
    assert list(messages.joint_state.effort) == [4.5, 0.0]
    # The twist is in the base frame (REP 105): for a base turned by pi about z, x and y flip.
    turned = _hand_made(HAND_MADE_ROTATIONS["pi about z"])
    twist = ObservationEncoder().encode(turned, 0, {}).odometry.twist.twist
    np.testing.assert_allclose([twist.linear.x, twist.linear.y, twist.linear.z], [-0.3, 0.1, 0.05], atol=ATOL)


def test_decoded_messages_encode_to_the_same_messages(pybullet_observations):
    for observation in pybullet_observations[::5]:
        messages, decoded = _round_trip(observation)
        again = ObservationEncoder().encode(decoded, observation.tick * 1_000_000, {})
        q, q_again = (m.pose.pose.orientation for m in (messages.odometry, again.odometry))
        sign = 1.0 if q.w * q_again.w + q.x * q_again.x + q.y * q_again.y + q.z * q_again.z >= 0 else -1.0
        np.testing.assert_allclose([q_again.x, q_again.y, q_again.z, q_again.w],
                                   [sign * q.x, sign * q.y, sign * q.z, sign * q.w], rtol=0, atol=ATOL)
        assert list(again.joint_state.position) == list(messages.joint_state.position)
        assert again.com.point == messages.com.point
        for foot in ("left_foot", "right_foot"):
            assert again.contacts[foot].wrench.force == messages.contacts[foot].wrench.force


def test_quaternion_of_a_rotation_is_its_inverse():
    for rotation in HAND_MADE_ROTATIONS.values():
        quaternion = quaternion_xyzw_of_rotation(rotation.tolist())
        np.testing.assert_allclose(rotation_from_quaternion(*quaternion), rotation, rtol=0, atol=ATOL)


def _assert_same_observation(got: Observation, expected: Observation) -> None:
    assert (got.tick, got.time_s) == (expected.tick, expected.time_s)
    assert got.joint_positions_rad == expected.joint_positions_rad
    assert got.joint_velocities_rad_s == expected.joint_velocities_rad_s
    np.testing.assert_array_equal(got.base.world_T_base, expected.base.world_T_base)
    assert got.base.orientation_xyzw == expected.base.orientation_xyzw
    np.testing.assert_array_equal(got.base.linear_velocity_base_in_world, expected.base.linear_velocity_base_in_world)
    np.testing.assert_array_equal(got.base.angular_velocity_base_in_world,
                                  expected.base.angular_velocity_base_in_world)
    np.testing.assert_array_equal(got.com_position_in_world, expected.com_position_in_world)
    assert set(got.foot_contacts) == set(expected.foot_contacts)
    for foot, contact in expected.foot_contacts.items():
        assert got.foot_contacts[foot].in_contact == contact.in_contact
        np.testing.assert_array_equal(got.foot_contacts[foot].force_in_world, contact.force_in_world)


def test_the_sim_state_round_trips(pybullet_observations):
    for observation in [*pybullet_observations, *(_hand_made(r) for r in HAND_MADE_ROTATIONS.values())]:
        state = ObservationEncoder().encode_state(observation, observation.tick * 1_000_000, {})
        _assert_round_trip(observation, observation_from_state(state))


def test_the_sim_state_and_the_standard_messages_decode_to_the_same_observation(pybullet_observations):
    # The controller reads /sim/state; before, it read the five standard messages: bit for bit the same input.
    encoder = ObservationEncoder()
    for observation in [*pybullet_observations, *(_hand_made(r) for r in HAND_MADE_ROTATIONS.values())]:
        state = encoder.encode_state(observation, observation.tick * 1_000_000, {"left_knee": 4.5})
        from_state = observation_from_state(state)
        messages = encoder.standard_messages(state)
        _assert_same_observation(observation_from_messages(messages.joint_state, messages.odometry, messages.com,
                                                           messages.contacts), from_state)
        assert list(messages.joint_state.effort) == list(state.joint_efforts_nm)
        assert messages.joint_state.header.stamp == state.header.stamp == messages.clock.clock


def test_the_sim_state_has_a_force_field_per_contact_foot_and_the_frames():
    state = ObservationEncoder().encode_state(_hand_made(np.eye(3), tick=61_002), 61_002_000_000, {"left_knee": 4.5})
    assert (state.header.stamp.sec, state.header.stamp.nanosec) == (61, 2_000_000)
    assert state.header.frame_id == "world"
    assert list(state.joint_names) == ["left_knee", "right_knee"]
    assert list(state.joint_efforts_nm) == [4.5, 0.0]
    for foot in CONTACT_FEET:
        assert hasattr(state, foot_force_field(foot)), foot
    # The right foot is not in contact: zero force, whatever the observation held.
    assert (state.right_foot_force_in_world.x, state.right_foot_force_in_world.z) == (0.0, 0.0)
    assert state.left_foot_force_in_world.z == 150.0
