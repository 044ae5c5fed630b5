"""The simulator's Observation as the tick's messages and back: the one codec of the lockstep.

sim_node encodes each tick's Observation into one ltl_locomotion_msgs/SimState (/sim/state, every
tick), which controller_node decodes into an Observation; from the same SimState it fills the
standard messages /joint_states, /sim/odom, /sim/com and /sim/contacts/{left,right}_foot
(ltl_locomotion.graph_contract), which it publishes every ``state_topics_period_ticks``, and
which decode (observation_from_messages) to the same Observation bit for bit: one arithmetic for
both. Both directions live here, beside the Observation they translate (sim_bridge.observation),
so a field added to one side cannot be forgotten on the other, and
tests/sim_bridge/test_observation_messages.py round-trips real observations through them. It is a
node shell (pyproject.toml, contract ``layers``): it imports message packages, which the
simulator's core may not.

What the messages carry, and so what a decoded Observation holds:

- time and tick: the header stamp, tick k at k ms of simulation time (time_s = stamp in s, tick =
  stamp in ms);
- joints: positions and velocities by name; efforts are the torques applied on the tick that led
  here (an input of the encoder, not part of the Observation);
- base: pose in ``world`` (orientation as a unit quaternion), twist in ``base`` (REP 105), rotated
  back to world on decoding;
- CoM position in ``world``; the CoM velocity is not sent (NaN);
- per foot, the total contact force in ``world``, zero without contact; decoded, a foot is in
  contact when the normal force exceeds CONTACT_FORCE_THRESHOLD_N; foot positions and the non-foot
  contact links are not sent (NaN, empty): the controller reads only the contact flags.
"""

from array import array
from dataclasses import dataclass

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from ltl_locomotion.graph_contract import BASE_FRAME_ID, CONTACT_FEET, WORLD_FRAME_ID
from ltl_locomotion_msgs.msg import SimState
from sim_bridge.observation import BaseState, FootContact, Observation

# A foot touches the ground when its contact wrench carries more than this normal force [N].
CONTACT_FORCE_THRESHOLD_N = 1e-6


def stamp_message(stamp_ns: int) -> Time:
    """builtin_interfaces/Time of a simulation time in [ns]."""
    return Time(sec=stamp_ns // 1_000_000_000, nanosec=stamp_ns % 1_000_000_000)


def stamp_ns(header) -> int:
    """Simulation time of a message header in [ns]."""
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def rotation_from_quaternion(x: float, y: float, z: float, w: float) -> np.ndarray:
    """3x3 rotation matrix of a unit quaternion (x, y, z, w)."""
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


@dataclass(frozen=True)
class TickMessages:
    """The standard messages of one tick, in the order sim_node publishes them (contacts by foot)."""

    clock: Clock
    joint_state: JointState
    odometry: Odometry
    contacts: dict
    com: PointStamped


def foot_force_field(foot: str) -> str:
    """The SimState field carrying the contact force of ``foot`` (one of CONTACT_FEET)."""
    return f"{foot}_force_in_world"


class ObservationEncoder:
    """Encodes Observations into one SimState and one set of standard messages, reused every tick.

    Building the messages anew is a measurable share of a 1 ms tick, so the same objects are
    filled each time: publish (or copy) them before the next ``encode_state``.
    """

    def __init__(self) -> None:
        self._state = SimState()
        self._state.header.frame_id = WORLD_FRAME_ID
        self._joint_state = JointState()
        self._odometry = Odometry()
        self._odometry.header.frame_id = WORLD_FRAME_ID
        self._odometry.child_frame_id = BASE_FRAME_ID
        self._com = PointStamped()
        self._com.header.frame_id = WORLD_FRAME_ID
        self._contacts = {foot: WrenchStamped() for foot in CONTACT_FEET}
        for message in self._contacts.values():
            message.header.frame_id = WORLD_FRAME_ID
        self._names = None

    def encode_state(self, observation: Observation, stamp_ns: int, efforts_nm: dict) -> SimState:
        """The SimState of ``observation``, stamped ``stamp_ns`` [ns].

        ``efforts_nm``: joint torques applied on the tick that led here, by name [N m] (0 for a
        joint without one). Feet of the observation other than CONTACT_FEET are not sent; a foot of
        CONTACT_FEET the observation lacks is sent with zero force.
        """
        state = self._state
        state.header.stamp = stamp_message(stamp_ns)
        names = list(observation.joint_positions_rad)
        if names != self._names:
            state.joint_names = names
            self._names = names
        # array('d') is what the message stores: assigning one skips rclpy's per-element checks.
        state.joint_positions_rad = array("d", [float(observation.joint_positions_rad[n]) for n in names])
        state.joint_velocities_rad_s = array("d", [float(observation.joint_velocities_rad_s[n]) for n in names])
        state.joint_efforts_nm = array("d", [float(efforts_nm.get(n, 0.0)) for n in names])
        base = observation.base
        pose = state.base_pose_in_world
        pose.position.x, pose.position.y, pose.position.z = (float(v) for v in base.position_in_world)
        qx, qy, qz, qw = base.quaternion_xyzw()
        orientation = pose.orientation
        orientation.x, orientation.y, orientation.z, orientation.w = float(qx), float(qy), float(qz), float(qw)
        base_R_world = base.world_R_base.T
        linear_in_base = base_R_world @ base.linear_velocity_base_in_world
        angular_in_base = base_R_world @ base.angular_velocity_base_in_world
        twist = state.base_twist_in_base
        twist.linear.x, twist.linear.y, twist.linear.z = (float(v) for v in linear_in_base)
        twist.angular.x, twist.angular.y, twist.angular.z = (float(v) for v in angular_in_base)
        for foot in CONTACT_FEET:
            contact = observation.foot_contacts.get(foot)
            force = contact.force_in_world if contact is not None and contact.in_contact else (0.0, 0.0, 0.0)
            vector = getattr(state, foot_force_field(foot))
            vector.x, vector.y, vector.z = (float(v) for v in force)
        com = state.com_position_in_world
        com.x, com.y, com.z = (float(v) for v in observation.com_position_in_world)
        return state

    def standard_messages(self, state: SimState) -> TickMessages:
        """The standard messages of the tick ``state`` holds (the same values, nothing recomputed)."""
        stamp = state.header.stamp
        joints = self._joint_state
        joints.header.stamp = stamp
        joints.name = state.joint_names
        joints.position = state.joint_positions_rad
        joints.velocity = state.joint_velocities_rad_s
        joints.effort = state.joint_efforts_nm
        odom = self._odometry
        odom.header.stamp = stamp
        odom.pose.pose = state.base_pose_in_world
        odom.twist.twist = state.base_twist_in_base
        contacts = {}
        for foot, message in self._contacts.items():
            message.header.stamp = stamp
            message.wrench.force = getattr(state, foot_force_field(foot))
            contacts[foot] = message
        com = self._com
        com.header.stamp = stamp
        com.point = state.com_position_in_world
        return TickMessages(Clock(clock=stamp), joints, odom, contacts, com)

    def encode(self, observation: Observation, stamp_ns: int, efforts_nm: dict) -> TickMessages:
        """The standard messages of ``observation`` (encode_state, then standard_messages)."""
        return self.standard_messages(self.encode_state(observation, stamp_ns, efforts_nm))


def observation_of_fields(tick_ns: int, names, positions, velocities, position, orientation_xyzw, linear_in_base,
                          angular_in_base, com_position, forces_by_foot) -> Observation:
    """The Observation of a tick's fields, as floats: the stamp [ns], joint names, positions [rad] and
    velocities [rad/s], base position in world [m], orientation (x, y, z, w), twist in base
    [m/s, rad/s], CoM in world [m] and each CONTACT_FEET foot's force in world [N] (``forces_by_foot``).
    The one arithmetic of every decoder (the messages here, the bytes of sim_bridge.sim_state_wire)."""
    orientation_xyzw = tuple(orientation_xyzw)
    world_R_base = rotation_from_quaternion(*orientation_xyzw)
    world_T_base = np.eye(4)
    world_T_base[:3, :3] = world_R_base
    world_T_base[:3, 3] = position
    linear_in_world = world_R_base @ np.array(linear_in_base)
    angular_in_world = world_R_base @ np.array(angular_in_base)
    foot_contacts = {}
    for foot in CONTACT_FEET:
        force = np.array(forces_by_foot[foot])
        foot_contacts[foot] = FootContact(
            in_contact=bool(force[2] > CONTACT_FORCE_THRESHOLD_N), force_in_world=force,
            position_in_world=np.full(3, np.nan),
        )
    return Observation(
        time_s=tick_ns * 1e-9,
        tick=tick_ns // 1_000_000,
        base=BaseState(world_T_base, linear_in_world, angular_in_world, orientation_xyzw),
        joint_positions_rad=dict(zip(names, positions)),
        joint_velocities_rad_s=dict(zip(names, velocities)),
        com_position_in_world=np.array(com_position, dtype=float),
        com_velocity_in_world=np.full(3, np.nan),
        foot_contacts=foot_contacts,
    )


def _xyz(vector) -> tuple:
    return vector.x, vector.y, vector.z


def _observation(tick_ns: int, names, positions, velocities, pose, twist, com_point, forces_by_foot) -> Observation:
    """The Observation of a tick's messages' fields (geometry_msgs Pose, Twist, Point, Vector3 by foot)."""
    orientation = pose.orientation
    return observation_of_fields(
        tick_ns, names, positions, velocities, _xyz(pose.position),
        (orientation.x, orientation.y, orientation.z, orientation.w), _xyz(twist.linear), _xyz(twist.angular),
        _xyz(com_point), {foot: _xyz(vector) for foot, vector in forces_by_foot.items()},
    )


def observation_from_state(state: SimState) -> Observation:
    """The Observation of one tick's SimState. What it does not carry is NaN or empty (module docstring)."""
    return _observation(stamp_ns(state.header), state.joint_names, state.joint_positions_rad,
                        state.joint_velocities_rad_s, state.base_pose_in_world, state.base_twist_in_base,
                        state.com_position_in_world,
                        {foot: getattr(state, foot_force_field(foot)) for foot in CONTACT_FEET})


def observation_from_messages(joint_state: JointState, odometry: Odometry, com: PointStamped,
                              contacts: dict) -> Observation:
    """The Observation of one tick's standard messages (``contacts``: WrenchStamped by foot, CONTACT_FEET),
    the same as observation_from_state of the SimState they were filled from.
    """
    return _observation(stamp_ns(joint_state.header), joint_state.name, joint_state.position,
                        joint_state.velocity, odometry.pose.pose, odometry.twist.twist, com.point,
                        {foot: contacts[foot].wrench.force for foot in CONTACT_FEET})
