"""/sim/state as its CDR bytes, written and read without rclpy's message objects.

The lockstep's one state message crosses two processes on every tick. Published as a SimState
object, rclpy converts it field by field into C and serialises it; taken as one, it builds a
Python object per field again. Both are Python-side costs on the critical path of the tick
(docs/graph.md, "Where a tick's time goes"), so sim_node publishes these bytes
(``Publisher.publish`` of ``bytes``) and controller_node takes them raw
(``create_subscription(..., raw=True)``). On the wire and in the bag nothing changes: the bytes
are those rclpy's ``serialize_message`` makes of the SimState that
sim_bridge.observation_messages.ObservationEncoder.encode_state fills from the same Observation
(but for the alignment padding, which Fast CDR leaves uninitialised and this writer zeroes), and
they decode to the same Observation bit for bit (tests/sim_bridge/test_sim_state_wire.py);
SimStateWriter checks the first message it writes against rclpy's deserialisation and refuses to
run on a mismatch.

Layout: plain CDR, little endian (the encapsulation header 00 01 00 00 that rmw_fastrtps writes),
each primitive aligned to its size from the end of that header. With the joint names fixed, every
field sits at a fixed offset: the writer fills a template in place.
"""

import struct

import numpy as np
from rclpy.serialization import deserialize_message

from ltl_locomotion.graph_contract import CONTACT_FEET, WORLD_FRAME_ID
from ltl_locomotion_msgs.msg import SimState
from sim_bridge.exceptions import SimBridgeError
from sim_bridge.observation import Observation
from sim_bridge.observation_messages import ObservationEncoder, observation_of_fields

CDR_LITTLE_ENDIAN_HEADER = b"\x00\x01\x00\x00"
_HEADER_BYTES = len(CDR_LITTLE_ENDIAN_HEADER)
_STAMP = struct.Struct("<iI")
_UINT32 = struct.Struct("<I")
# After the three joint arrays: base position (3) and orientation x, y, z, w (4), base linear and
# angular velocity in base (3 + 3), CoM (3), then the contact force of each CONTACT_FEET foot (3 each).
_TAIL_DOUBLES = 3 + 4 + 3 + 3 + 3 + 3 * len(CONTACT_FEET)


class SimStateWireError(SimBridgeError):
    """Bytes that are not a SimState this codec reads, or a layout that disagrees with rclpy's.

    Attributes:
        detail: what was wrong.
    """

    def __init__(self, detail: str):
        self.detail = detail
        super().__init__(detail)


def _padding(offset: int, alignment: int) -> int:
    """Bytes to add at buffer ``offset`` so the next primitive is aligned to ``alignment`` in CDR."""
    return -(offset - _HEADER_BYTES) % alignment


class _Template:
    """Builds the fixed part of the bytes once, recording where each variable field goes."""

    def __init__(self) -> None:
        self.buffer = bytearray(CDR_LITTLE_ENDIAN_HEADER)
        self.padding_offsets = []

    def align(self, alignment: int) -> None:
        padding = _padding(len(self.buffer), alignment)
        self.padding_offsets.extend(range(len(self.buffer), len(self.buffer) + padding))
        self.buffer += b"\0" * padding

    def uint32(self, value: int) -> int:
        self.align(4)
        offset = len(self.buffer)
        self.buffer += _UINT32.pack(value)
        return offset

    def string(self, text: str) -> None:
        encoded = text.encode()
        self.uint32(len(encoded) + 1)
        self.buffer += encoded + b"\0"

    def doubles(self, count: int) -> int:
        """Room for ``count`` float64 (aligned); returns its offset."""
        self.align(8)
        offset = len(self.buffer)
        self.buffer += bytes(8 * count)
        return offset


class SimStateWriter:
    """The CDR bytes of one tick's SimState from an Observation (one template per set of joint names)."""

    def __init__(self) -> None:
        self._names = None
        self._buffer = None
        self._joint_offsets = ()
        self._tail_offset = 0
        self._checked = False
        # Where the current layout has alignment padding (bytes whose value means nothing).
        self.padding_offsets = ()

    def _layout(self, names: list) -> None:
        template = _Template()
        template.uint32(0)  # stamp.sec, filled per tick (int32 and uint32 share the layout)
        template.uint32(0)  # stamp.nanosec
        template.string(WORLD_FRAME_ID)
        template.uint32(len(names))
        for name in names:
            template.string(name)
        offsets = []
        for _ in range(3):  # positions, velocities, efforts
            template.uint32(len(names))
            offsets.append(template.doubles(len(names)))
        self._tail_offset = template.doubles(_TAIL_DOUBLES)
        self._joint_offsets = tuple(offsets)
        self.padding_offsets = tuple(template.padding_offsets)
        self._buffer = template.buffer
        self._names = names
        self._checked = False

    def write(self, observation: Observation, stamp_ns: int, efforts_nm: dict) -> bytes:
        """The bytes of ObservationEncoder().encode_state(observation, stamp_ns, efforts_nm), serialised.

        Raises:
            SimStateWireError: on the first message of a layout, when rclpy reads the bytes as
                another SimState than the encoder's (a message definition this writer does not know).
        """
        names = list(observation.joint_positions_rad)
        if names != self._names:
            self._layout(names)
        buffer = self._buffer
        _STAMP.pack_into(buffer, _HEADER_BYTES, stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000)
        count = len(names)
        positions, velocities, efforts = (np.frombuffer(buffer, dtype="<f8", count=count, offset=offset)
                                          for offset in self._joint_offsets)
        positions[:] = [observation.joint_positions_rad[n] for n in names]
        velocities[:] = [observation.joint_velocities_rad_s[n] for n in names]
        efforts[:] = [efforts_nm.get(n, 0.0) for n in names]
        tail = np.frombuffer(buffer, dtype="<f8", count=_TAIL_DOUBLES, offset=self._tail_offset)
        base = observation.base
        # The same arithmetic as ObservationEncoder.encode_state, so the values are the same bits.
        base_R_world = base.world_R_base.T
        tail[0:3] = base.position_in_world
        tail[3:7] = base.quaternion_xyzw()
        tail[7:10] = base_R_world @ base.linear_velocity_base_in_world
        tail[10:13] = base_R_world @ base.angular_velocity_base_in_world
        tail[13:16] = observation.com_position_in_world
        for index, foot in enumerate(CONTACT_FEET):
            contact = observation.foot_contacts.get(foot)
            force = contact.force_in_world if contact is not None and contact.in_contact else (0.0, 0.0, 0.0)
            tail[16 + 3 * index:19 + 3 * index] = force
        data = bytes(buffer)
        if not self._checked:
            expected = ObservationEncoder().encode_state(observation, stamp_ns, efforts_nm)
            try:
                read = deserialize_message(data, SimState)
            except RuntimeError as error:  # rclpy's error for bytes it cannot deserialise
                read = error
            if read != expected:
                raise SimStateWireError(
                    f"the SimState bytes written for joints {names} ({len(data)} bytes) are not the encoder's "
                    f"SimState when rclpy reads them ({read!r:.200}); fix: msg_defs/msg/SimState.msg changed, so "
                    "update sim_bridge/sim_state_wire.py's layout to it"
                )
            self._checked = True
        return data


def stamp_ns_of_state_bytes(data: bytes) -> int:
    """Simulation time of a serialised SimState [ns] (its header stamp)."""
    sec, nanosec = _STAMP.unpack_from(data, _HEADER_BYTES)
    return sec * 1_000_000_000 + nanosec


def _read_string(data: bytes, offset: int) -> tuple:
    offset += _padding(offset, 4)
    (length,) = _UINT32.unpack_from(data, offset)
    start = offset + 4
    return data[start:start + length - 1].decode(), start + length


def _read_doubles(data: bytes, offset: int) -> tuple:
    """A float64 sequence at ``offset`` as a tuple of floats, and the offset after it."""
    offset += _padding(offset, 4)
    (count,) = _UINT32.unpack_from(data, offset)
    offset += 4
    offset += _padding(offset, 8)
    return struct.unpack_from(f"<{count}d", data, offset), offset + 8 * count


def _fields(data: bytes) -> tuple:
    """stamp [ns], joint names, positions, velocities, efforts and the tail doubles of a serialised SimState."""
    if data[:_HEADER_BYTES] != CDR_LITTLE_ENDIAN_HEADER:
        raise SimStateWireError(
            f"a SimState must start with the little-endian CDR header {CDR_LITTLE_ENDIAN_HEADER.hex()}, got "
            f"{bytes(data[:_HEADER_BYTES]).hex()}; fix: publish /sim/state with rmw_fastrtps_cpp (as sim_node does)"
        )
    try:
        stamp_ns = stamp_ns_of_state_bytes(data)
        _frame_id, offset = _read_string(data, _HEADER_BYTES + _STAMP.size)
        offset += _padding(offset, 4)
        (count,) = _UINT32.unpack_from(data, offset)
        offset += 4
        names = []
        for _ in range(count):
            name, offset = _read_string(data, offset)
            names.append(name)
        positions, offset = _read_doubles(data, offset)
        velocities, offset = _read_doubles(data, offset)
        efforts, offset = _read_doubles(data, offset)
        offset += _padding(offset, 8)
        tail = struct.unpack_from(f"<{_TAIL_DOUBLES}d", data, offset)
    except (struct.error, UnicodeDecodeError) as error:
        raise SimStateWireError(
            f"{len(data)} bytes are not a whole SimState ({error}); fix: take /sim/state from sim_node, whose "
            "message definition is msg_defs/msg/SimState.msg"
        ) from error
    return stamp_ns, names, positions, velocities, efforts, tail


def observation_from_state_bytes(data: bytes) -> Observation:
    """The Observation of a serialised SimState, equal to observation_from_state of the message.

    Raises:
        SimStateWireError: the bytes are not little-endian CDR or end before the message does.
    """
    stamp_ns, names, positions, velocities, _efforts, tail = _fields(data)
    forces = {foot: tail[16 + 3 * index:19 + 3 * index] for index, foot in enumerate(CONTACT_FEET)}
    return observation_of_fields(stamp_ns, names, positions, velocities, tail[0:3], tail[3:7], tail[7:10],
                                 tail[10:13], tail[13:16], forces)


def applied_efforts_of_state_bytes(data: bytes) -> dict:
    """The torques applied on the step that led to this SimState, by joint name [N m].

    Raises:
        SimStateWireError: as observation_from_state_bytes.
    """
    _stamp_ns, names, _positions, _velocities, efforts, _tail = _fields(data)
    return dict(zip(names, efforts))
