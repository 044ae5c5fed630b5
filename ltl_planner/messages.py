"""Builders of the planner node's ROS messages from a PlanOutcome. Pure: no I/O, no node.

Frame of every stamped message: ``world`` (WORLD_FRAME_ID).
"""

import json
import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion, Vector3
from nav_msgs.msg import Path
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from ltl_locomotion import graph_contract
from ltl_locomotion_msgs.msg import ComSample, ComTrajectory, Footstep, FootstepPlan, PlannerStatus
from ltl_planner.plan_outcome import LEFT, RIGHT, PlanOutcome

WORLD_FRAME_ID = graph_contract.WORLD_FRAME_ID
# Distinct colours for automaton states q = 0, 1, 2, ... so the CoM path shows task progress.
_STATE_PALETTE = (
    (0.12, 0.47, 0.71),
    (1.00, 0.50, 0.05),
    (0.17, 0.63, 0.17),
    (0.84, 0.15, 0.16),
    (0.58, 0.40, 0.74),
    (0.55, 0.34, 0.29),
    (0.89, 0.47, 0.76),
    (0.50, 0.50, 0.50),
)
_FOOT_COLOURS = {LEFT: (0.1, 0.4, 1.0), RIGHT: (1.0, 0.3, 0.1)}
# The planner's feet (plan_outcome) as Footstep.msg names them.
_MESSAGE_FOOT = {LEFT: Footstep.LEFT, RIGHT: Footstep.RIGHT}


def state_colour(automaton_state: int, alpha: float = 1.0) -> ColorRGBA:
    """Colour of an automaton state on the CoM path."""
    r, g, b = _STATE_PALETTE[int(automaton_state) % len(_STATE_PALETTE)]
    return ColorRGBA(r=r, g=g, b=b, a=alpha)


def _header(stamp: Time, frame_id: str = WORLD_FRAME_ID) -> Header:
    return Header(stamp=stamp, frame_id=frame_id)


def _yaw_quaternion(heading_rad: float) -> Quaternion:
    return Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * heading_rad), w=math.cos(0.5 * heading_rad))


def _point(values) -> Point:
    return Point(x=float(values[0]), y=float(values[1]), z=float(values[2]))


def _vector(values) -> Vector3:
    return Vector3(x=float(values[0]), y=float(values[1]), z=float(values[2]))


def planner_status(outcome: PlanOutcome, stamp: Time) -> PlannerStatus:
    """PlannerStatus for an outcome (also used for ``planning`` with an outcome carrying only the task)."""
    return PlannerStatus(
        header=_header(stamp, ""),
        state=outcome.state,
        detail=outcome.detail,
        task=outcome.task,
        cost=float(outcome.cost),
        expanded_nodes=int(outcome.expanded_nodes),
        planning_time_s=float(outcome.planning_time_s),
        num_steps=int(outcome.num_steps),
    )


def footstep_plan(outcome: PlanOutcome, stamp: Time) -> FootstepPlan:
    """FootstepPlan with stance feet p_0 .. p_K (paper eq. (1))."""
    return FootstepPlan(
        header=_header(stamp),
        task=outcome.task,
        footsteps=[
            Footstep(
                position=_point(step.position_in_world),
                heading_rad=float(step.heading_rad),
                foot=_MESSAGE_FOOT[int(step.foot)],
                start_time_s=float(step.start_time_s),
                switch_time_s=float(step.switch_time_s),
                end_time_s=float(step.end_time_s),
                automaton_state=int(step.automaton_state),
            )
            for step in outcome.steps
        ],
    )


def com_trajectory(outcome: PlanOutcome, stamp: Time) -> ComTrajectory:
    """ComTrajectory with the sampled c(t) of paper eqs. (13)-(14)."""
    com = outcome.com
    return ComTrajectory(
        header=_header(stamp),
        task=outcome.task,
        sample_period_s=float(com.sample_period_s),
        samples=[
            ComSample(
                time_s=float(com.time_s[i]),
                position=_point(com.position_in_world[i]),
                velocity=_vector(com.velocity_in_world[i]),
                acceleration=_vector(com.acceleration_in_world[i]),
                step_index=int(com.step_index[i]),
                automaton_state=int(com.automaton_state[i]),
            )
            for i in range(len(com.time_s))
        ],
    )


def com_path(outcome: PlanOutcome, stamp: Time, stride: int = 10) -> Path:
    """nav_msgs/Path of the planned CoM, every ``stride``-th sample (plus the last) to stay light."""
    com = outcome.com
    count = len(com.time_s)
    indices = list(range(0, count, max(1, stride)))
    if count and indices[-1] != count - 1:
        indices.append(count - 1)
    poses = []
    for i in indices:
        poses.append(
            PoseStamped(
                header=_header(stamp),
                pose=Pose(position=_point(com.position_in_world[i]), orientation=Quaternion(w=1.0)),
            )
        )
    return Path(header=_header(stamp), poses=poses)


def plan_markers(outcome: PlanOutcome, stamp: Time, foot_size_m: float = 0.08) -> MarkerArray:
    """Markers of /viz/plan: one cube per footstep and the CoM path coloured by automaton state.

    Starts with a DELETEALL so a new plan replaces the previous one in Foxglove/RViz.
    """
    markers = [Marker(header=_header(stamp), ns="plan", id=0, action=Marker.DELETEALL)]
    for index, step in enumerate(outcome.steps):
        r, g, b = _FOOT_COLOURS.get(int(step.foot), (0.5, 0.5, 0.5))
        position = _point(step.position_in_world)
        position.z += 0.005  # just above the terrain so it is not z-fighting with it
        markers.append(
            Marker(
                header=_header(stamp),
                ns="footsteps",
                id=index,
                type=Marker.CUBE,
                action=Marker.ADD,
                pose=Pose(position=position, orientation=_yaw_quaternion(step.heading_rad)),
                scale=Vector3(x=foot_size_m * 1.5, y=foot_size_m, z=0.01),
                color=ColorRGBA(r=r, g=g, b=b, a=0.9),
            )
        )
    com = outcome.com
    if len(com.time_s):
        stride = max(1, len(com.time_s) // 2000)
        indices = range(0, len(com.time_s), stride)
        markers.append(
            Marker(
                header=_header(stamp),
                ns="com_path",
                id=0,
                type=Marker.LINE_STRIP,
                action=Marker.ADD,
                pose=Pose(orientation=Quaternion(w=1.0)),
                scale=Vector3(x=0.015, y=0.0, z=0.0),
                color=state_colour(0),
                points=[_point(com.position_in_world[i]) for i in indices],
                colors=[state_colour(com.automaton_state[i]) for i in indices],
            )
        )
    return MarkerArray(markers=markers)


def box_marker(
    namespace: str, marker_id: int, stamp: Time, lower_in_world, upper_in_world, rgba, text: str = ""
) -> list:
    """A CUBE marker filling the axis-aligned box [lower, upper] [m], plus a label above it when ``text``."""
    centre = [0.5 * (lo + hi) for lo, hi in zip(lower_in_world, upper_in_world)]
    size = [max(1e-3, hi - lo) for lo, hi in zip(lower_in_world, upper_in_world)]
    r, g, b, a = rgba
    markers = [
        Marker(
            header=_header(stamp),
            ns=namespace,
            id=marker_id,
            type=Marker.CUBE,
            action=Marker.ADD,
            pose=Pose(position=_point(centre), orientation=Quaternion(w=1.0)),
            scale=_vector(size),
            color=ColorRGBA(r=float(r), g=float(g), b=float(b), a=float(a)),
        )
    ]
    if text:
        label_position = _point(centre)
        label_position.z = float(upper_in_world[2]) + 0.1
        markers.append(
            Marker(
                header=_header(stamp),
                ns=f"{namespace}_labels",
                id=marker_id,
                type=Marker.TEXT_VIEW_FACING,
                action=Marker.ADD,
                pose=Pose(position=label_position, orientation=Quaternion(w=1.0)),
                scale=Vector3(x=0.0, y=0.0, z=0.12),
                color=ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0),
                text=text,
            )
        )
    return markers


def environment_description(name: str, path: str) -> str:
    """The /planner/environment text: JSON ``{"name": NAME, "path": PATH}`` of the loaded environment."""

    return json.dumps({"name": name, "path": path})
