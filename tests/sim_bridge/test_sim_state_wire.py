"""/sim/state's bytes written and read without message objects: the same bytes as rclpy's serialisation of
the SimState the encoder fills (alignment padding aside: Fast CDR leaves it uninitialised), and the same
Observation as decoding that message, bit for bit; a layout that disagrees with rclpy's, and bytes that are
not a SimState, are named errors."""

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from ltl_locomotion_msgs.msg import SimState
from sim_bridge import sim_state_wire
from sim_bridge.backend import InitialState
from sim_bridge.observation_messages import ObservationEncoder, observation_from_state
from sim_bridge.pybullet_backend import PyBulletBackend
from sim_bridge.sim_state_wire import (
    SimStateWireError,
    SimStateWriter,
    applied_efforts_of_state_bytes,
    observation_from_state_bytes,
    stamp_ns_of_state_bytes,
)

FALLING = InitialState(np.array([0.0, 0.0, 0.9]), 0.3, {"left_knee": 0.9, "right_knee": 0.9,
                                                       "left_hip_pitch": -0.45, "right_hip_pitch": -0.45})


@pytest.fixture(scope="module")
def observations():
    """Every 100th tick of a robot collapsing from a bent stance: feet loaded, then in the air, base tumbling."""
    taken = []
    with PyBulletBackend() as backend:
        taken.append(backend.reset(FALLING))
        for tick in range(1, 1201):
            observation = backend.step({"left_knee": 3.0, "right_hip_roll": -1.5})
            if tick % 100 == 0:
                taken.append(observation)
    return taken


def _efforts(observation, scale: float) -> dict:
    return {name: scale * (index + 1) for index, name in enumerate(observation.joint_positions_rad)}


def test_the_bytes_are_rclpys_serialisation_of_the_encoded_sim_state(observations):
    writer = SimStateWriter()
    for tick, observation in enumerate(observations):
        stamp_ns = 1_000_000 * (tick * 100) + 3_000_000_000 * tick  # seconds and nanoseconds both vary
        efforts = _efforts(observation, 0.1 * tick)
        expected = serialize_message(ObservationEncoder().encode_state(observation, stamp_ns, efforts))
        data = writer.write(observation, stamp_ns, efforts)
        assert len(data) == len(expected)
        padding = set(writer.padding_offsets)
        assert 0 < len(padding) < 40
        differing = [i for i in range(len(data)) if data[i] != expected[i] and i not in padding]
        assert not differing, (tick, differing[:10])
        assert all(data[i] == 0 for i in padding)
        assert deserialize_message(data, SimState) == deserialize_message(expected, SimState)
        assert stamp_ns_of_state_bytes(data) == stamp_ns


def _assert_same_observation(a, b) -> None:
    assert (a.time_s, a.tick) == (b.time_s, b.tick)
    assert a.joint_positions_rad == b.joint_positions_rad
    assert a.joint_velocities_rad_s == b.joint_velocities_rad_s
    assert a.base.orientation_xyzw == b.base.orientation_xyzw
    for name in ("world_T_base", "linear_velocity_base_in_world", "angular_velocity_base_in_world"):
        assert np.array_equal(getattr(a.base, name), getattr(b.base, name)), name
    assert np.array_equal(a.com_position_in_world, b.com_position_in_world)
    assert a.foot_contacts.keys() == b.foot_contacts.keys()
    for foot, contact in a.foot_contacts.items():
        other = b.foot_contacts[foot]
        assert contact.in_contact == other.in_contact
        assert np.array_equal(contact.force_in_world, other.force_in_world)


def test_the_bytes_decode_to_the_observation_of_the_decoded_message(observations):
    writer = SimStateWriter()
    contacts_seen = set()
    for tick, observation in enumerate(observations):
        data = writer.write(observation, tick * 100_000_000, _efforts(observation, 1.0))
        decoded = observation_from_state_bytes(data)
        _assert_same_observation(decoded, observation_from_state(deserialize_message(data, SimState)))
        assert decoded.joint_positions_rad == {n: float(v) for n, v in observation.joint_positions_rad.items()}
        assert applied_efforts_of_state_bytes(data) == _efforts(observation, 1.0)
        contacts_seen.add(tuple(contact.in_contact for contact in decoded.foot_contacts.values()))
    # Both feet loaded at the start and both in the air later: the force fields are read, not assumed.
    assert (True, True) in contacts_seen and (False, False) in contacts_seen, contacts_seen


def test_a_layout_that_disagrees_with_rclpys_is_refused_on_the_first_message(observations, monkeypatch):
    monkeypatch.setattr(sim_state_wire, "WORLD_FRAME_ID", "map")
    with pytest.raises(SimStateWireError, match=r"are not the encoder's SimState when rclpy reads them .*"
                                                r"fix: msg_defs/msg/SimState.msg changed, so update "
                                                r"sim_bridge/sim_state_wire.py"):
        SimStateWriter().write(observations[0], 0, {})


def test_bytes_that_are_not_a_sim_state_are_named(observations):
    data = SimStateWriter().write(observations[0], 0, {})
    with pytest.raises(SimStateWireError, match=r"little-endian CDR header 00010000, got 00000000"):
        observation_from_state_bytes(b"\0\0\0\0" + data[4:])
    with pytest.raises(SimStateWireError, match=r"^100 bytes are not a whole SimState .*fix: take /sim/state"):
        observation_from_state_bytes(data[:100])
