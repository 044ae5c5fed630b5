"""/plan/footsteps + /plan/com_trajectory (the planner's p_0 .. p_K and c(t)) -> the controller's WalkingPlan.

Pure; shared by sim_node (the robot is reset standing on the plan's initial contacts) and
controller_node (which tracks the plan), so both read the same plan the same way.

Planner side (ltl_locomotion_msgs): footsteps[k] is the stance foot p_k of step k, active over
[start_time_s, end_time_s] = [t_k, t_{k+1}] (paper eq. (1)); the planner's contacts lie on the CoM line,
so each foot is placed half ``step_width_m`` to its own side of p_k (the robot starts at rest
with both feet beside p_0).
Controller side (qp_controller.plan.WalkingPlan): footsteps[0] and [1] are the initial contacts
(the other foot, then p_0), footsteps[1].touchdown_time_s ends an initial double support of
``initial_double_support_s``; footsteps[k + 1] = p_k touches down at that offset + zeta_{k-1}
(the stance switches to p_k at the switching time of step k - 1). The planned CoM samples are
shifted by the same offset, after the LIP lead-in from rest of qp_controller.lip_plan.

Replacement plans (``replacement_plan_from_messages``, docs/preemption.md): a plan the planner made
from a step boundary of a walk (p_0 on the foot that touches down there) is walked from that
touchdown, without a stop: footsteps[0] is the other foot where it stands, footsteps[1] = p_0 with
no initial double support (both at t = 0), and the planner's clock is shifted by the time the
planner's own step 0 takes from its switch to its end (touchdown to apex of the LIP), so that
p_0's touchdown comes as long before the apex over it as p_1's does before the apex over p_1.
``start_contact_xy`` is the inverse of the foot placement: the planner's contact point p_0 for a
foot standing at a given point.

Gaits (the ``gait`` parameter of sim_node and controller_node): a plan is walked ``as_planned``
(walking_plan_from_messages: the planner's steps, times and c(t)) or ``robot_paced``
(qp_controller.gait.robot_paced.robot_paced_plan, the function ``ltl_walk env1`` uses: the
planner's contact path in 0.4 s robot steps, CoM reference the LIP of those footsteps). One
gait serves the whole walk: the first plan (first_plan_from_messages, called by both nodes, so the
simulator stands the robot on the initial contacts the controller walks from) and every
replacement mid-walk (replacement_plan_from_messages with the same ``gait``).

Pure (no ROS imports): the messages are read through their fields only.
"""

from dataclasses import dataclass

import numpy as np

from ltl_planner.plan_outcome import LEFT, RIGHT
from qp_controller.controller_config import FOOT_RADIUS_M
from qp_controller.exceptions import PlanConversionError, PlanError
from qp_controller.gait.robot_paced import RobotFootholds, model_paced_plan, robot_paced_plan
from qp_controller.lip_plan import _com_samples
from qp_controller.plan import Footstep, WalkingPlan

_FOOT_NAMES = {LEFT: "left_foot", RIGHT: "right_foot"}


# The conversions of a plan received while standing (the ``gait`` parameter) [-].
AS_PLANNED = "as_planned"
ROBOT_PACED = "robot_paced"
GAITS = (ROBOT_PACED, AS_PLANNED)
# A standing robot's measured CoM is this close to where its plan's standing posture puts it [m]
# (the two gaits put it 0.05 m apart in height on env1: robot-paced walks 0.70 m, the planner 0.65 m).
STANDING_COM_TOLERANCE_M = 0.02


@dataclass(frozen=True)
class ConversionSettings:
    """step_width_m: lateral distance between the feet at the start [m];
    initial_double_support_s: time on both feet before the first step [s]."""

    step_width_m: float = 0.2
    initial_double_support_s: float = 0.5


def walking_plan_from_messages(
    footstep_plan, com_trajectory, settings: ConversionSettings = ConversionSettings(), terrain_height_m=None
):
    """WalkingPlan for ``footstep_plan`` (FootstepPlan) and ``com_trajectory`` (ComTrajectory).

    ``terrain_height_m(x, y)`` [m], when given, lets the controller keep feedback-moved footholds
    on the planned level.

    Raises:
        PlanConversionError: fewer than two footsteps, feet that do not alternate, no CoM samples,
            or messages of different tasks.
    """
    steps = list(footstep_plan.footsteps)
    _check_pair(footstep_plan, com_trajectory)
    offset_s = settings.initial_double_support_s
    first = steps[0]
    other_foot = RIGHT if first.foot == LEFT else LEFT
    walking_steps = [
        Footstep(_FOOT_NAMES[other_foot], _foot_position(first, other_foot, settings), float(first.heading_rad), 0.0),
        Footstep(_FOOT_NAMES[int(first.foot)], _foot_position(first, int(first.foot), settings),
                 float(first.heading_rad), offset_s),
    ]
    walking_steps += _later_footsteps(steps, settings, offset_s)
    rows, com_height_m = _com_rows(com_trajectory, steps, offset_s)
    try:
        # Lead-in: the LIP start from rest on both feet (the planner starts moving at t = 0).
        lead_in = _com_samples(walking_steps, com_height_m)
        lead_in = lead_in[lead_in[:, 0] < offset_s]
        return WalkingPlan(tuple(walking_steps), np.vstack([lead_in, rows]), com_height_m=com_height_m,
                           terrain_height_m=terrain_height_m)
    except PlanError as error:
        raise PlanConversionError(
            f"the planner's footsteps are not a walk the controller can track: {error}") from error


def first_plan_from_messages(footstep_plan, com_trajectory, gait: str, terrain_height_m,
                             settings: ConversionSettings = ConversionSettings(),
                             footholds: RobotFootholds | None = None):
    """WalkingPlan of a plan received while standing, for ``gait`` (module docstring).

    ``terrain_height_m(x, y)`` [m]: the terrain the robot walks on (the robot-paced footholds stand
    flat on it; the as-planned conversion keeps feedback-moved footholds on the planned level).
    ``footholds``: the robot's foothold model on this world; given, the robot-paced conversion
    walks the robot contacts the planner checked with it (robot_paced.model_paced_plan).

    Raises:
        PlanConversionError: ``gait`` not in GAITS, or the messages as walking_plan_from_messages.
    """
    if gait == AS_PLANNED:
        return walking_plan_from_messages(footstep_plan, com_trajectory, settings, terrain_height_m)
    return _robot_paced_from_messages(footstep_plan, com_trajectory, gait, terrain_height_m, settings, None, footholds)


def _robot_paced_from_messages(footstep_plan, com_trajectory, gait: str, terrain_height_m, settings, other_foot,
                               footholds: RobotFootholds | None):
    if gait != ROBOT_PACED:
        raise PlanConversionError(f"gait = {gait!r} is not one of {', '.join(GAITS)}; fix the gait parameter")
    _check_pair(footstep_plan, com_trajectory)
    steps = footstep_plan.footsteps
    points = [(s.position.x, s.position.y, s.position.z, s.heading_rad) for s in steps]
    try:
        if footholds is not None:
            return model_paced_plan(points, foot_name(steps[0].foot), footholds, replacing_from=other_foot)
        return robot_paced_plan(points, foot_name(steps[0].foot), terrain_height_m, step_width_m=settings.step_width_m,
                                replacing_from=other_foot)
    except PlanError as error:
        raise PlanConversionError(
            f"the robot-paced footsteps are not a walk the controller can track: {error}") from error


def standing_com_in_world(plan) -> np.ndarray:
    """CoM position [m] of the robot standing at the start of ``plan`` (qp_controller.robot_model.standing_posture,
    as sim_node resets it): above the first CoM sample, ``plan.com_height_m`` above the higher foot's ground."""
    ground_m = max(float(f.position_in_world[2]) for f in plan.footsteps[:2]) - FOOT_RADIUS_M
    x, y = (float(v) for v in plan.com_samples_in_world[0, 1:3])
    return np.array([x, y, ground_m + plan.com_height_m])


def _later_footsteps(steps, settings: ConversionSettings, offset_s: float) -> list:
    """Footsteps of the planner's p_1 .. p_K; p_k touches down at zeta_{k-1} (+ ``offset_s``): in the
    prismatic-pendulum primitive the stance switches to p_k then (the same reading as
    ltl_locomotion.walk_env1)."""
    return [
        Footstep(_FOOT_NAMES[int(step.foot)], _foot_position(step, int(step.foot), settings),
                 float(step.heading_rad), offset_s + float(steps[k - 1].switch_time_s))
        for k, step in enumerate(steps) if k > 0
    ]


def _com_rows(com_trajectory, steps, offset_s: float):
    """(rows t, x, y, z, vx, vy, vz with t shifted by ``offset_s``, nominal LIP CoM height [m]): the
    height is the median of the CoM above the stance contact of each sample's step."""
    rows = np.array([
        [s.time_s + offset_s, s.position.x, s.position.y, s.position.z, s.velocity.x, s.velocity.y, s.velocity.z]
        for s in com_trajectory.samples
    ])
    stance_z = np.array([steps[min(int(s.step_index), len(steps) - 1)].position.z for s in com_trajectory.samples])
    return rows, float(np.median(rows[:, 3] - stance_z))


def _foot_position(step, foot: int, settings: ConversionSettings) -> np.ndarray:
    """Sphere-centre target of ``foot`` for the planner's contact point p_k.

    The planner's biped is a point-footed model whose contacts lie on the CoM line; the robot's
    feet sit under its hips, so each foot goes half the step width to its own side of p_k, across
    the heading psi_k, and one foot radius up (the controller targets sphere centres).
    """
    side = 1.0 if foot == LEFT else -1.0
    left_unit = np.array([-np.sin(step.heading_rad), np.cos(step.heading_rad), 0.0])
    contact = np.array([step.position.x, step.position.y, step.position.z])
    return contact + side * 0.5 * settings.step_width_m * left_unit + np.array([0.0, 0.0, FOOT_RADIUS_M])


def foot_name(foot: int) -> str:
    """qp_controller foot name of a Footstep.LEFT / Footstep.RIGHT value."""
    try:
        return _FOOT_NAMES[int(foot)]
    except KeyError:
        raise PlanConversionError(f"foot = {foot!r} is neither LEFT (0) nor RIGHT (1); fix the message") from None


def start_contact_xy(foot_xy, heading_rad: float, foot: int,
                     settings: ConversionSettings = ConversionSettings()) -> tuple:
    """The planner's contact point p_0 (x, y) [m] for ``foot`` standing at ``foot_xy`` [m] with
    heading ``heading_rad``: half the step width towards the body's centre line (the inverse of
    the placement in walking_plan_from_messages)."""
    side = 1.0 if int(foot) == LEFT else -1.0
    left_unit = np.array([-np.sin(heading_rad), np.cos(heading_rad)])
    point = np.asarray(foot_xy, dtype=float)[:2] - side * 0.5 * settings.step_width_m * left_unit
    return float(point[0]), float(point[1])


def initial_stance_position(footstep_plan, settings: ConversionSettings = ConversionSettings()) -> tuple:
    """(foot name, sphere-centre position [m]) of the plan's p_0 foot, as the conversions place it."""
    if len(footstep_plan.footsteps) == 0:
        raise PlanConversionError("the footstep plan has no footsteps; fix: send p_0 .. p_K")
    first = footstep_plan.footsteps[0]
    return foot_name(first.foot), _foot_position(first, int(first.foot), settings)


def replacement_plan_from_messages(
    footstep_plan, com_trajectory, other_foot_position_in_world, settings: ConversionSettings = ConversionSettings(),
    terrain_height_m=None, gait: str = AS_PLANNED, footholds: RobotFootholds | None = None,
):
    """WalkingPlan that takes over a walk at the touchdown of p_0 (module docstring), in ``gait``
    (the walk's gait: robot-paced plans are replaced by robot-paced plans).

    ``other_foot_position_in_world``: sphere centre of the foot that is not p_0's, on the ground
    at that touchdown [m]. ``terrain_height_m`` as in walking_plan_from_messages (needed for
    robot_paced); ``footholds`` as in first_plan_from_messages.

    Raises:
        PlanConversionError: as walking_plan_from_messages, or ``gait`` not in GAITS.
    """
    if gait != AS_PLANNED:
        other = np.array(other_foot_position_in_world, dtype=float).reshape(3)
        return _robot_paced_from_messages(footstep_plan, com_trajectory, gait, terrain_height_m, settings, other,
                                          footholds)
    steps = list(footstep_plan.footsteps)
    _check_pair(footstep_plan, com_trajectory)
    first = steps[0]
    # The planner's step 0 runs from the apex over p_0 to the apex over p_1, p_1 touching down at its
    # switch: p_0 touched down that long before its apex.
    offset_s = float(first.end_time_s - first.switch_time_s)
    if not offset_s > 0.0:
        raise PlanConversionError(
            f"footsteps[0] has end_time_s - switch_time_s = {offset_s} s; a replacement needs the planner's step 0 "
            "to end after its switch (> 0)"
        )
    other = np.array(other_foot_position_in_world, dtype=float).reshape(3)
    walking_steps = [
        Footstep(_FOOT_NAMES[1 - int(first.foot)], other, float(first.heading_rad), 0.0),
        Footstep(_FOOT_NAMES[int(first.foot)], _foot_position(first, int(first.foot), settings),
                 float(first.heading_rad), 0.0),
    ]
    walking_steps += _later_footsteps(steps, settings, offset_s)
    rows, com_height_m = _com_rows(com_trajectory, steps, offset_s)
    try:
        return WalkingPlan(tuple(walking_steps), rows, com_height_m=com_height_m, terrain_height_m=terrain_height_m)
    except PlanError as error:
        raise PlanConversionError(
            f"the planner's footsteps are not a walk the controller can track: {error}") from error


def _check_pair(footstep_plan, com_trajectory) -> None:
    steps = footstep_plan.footsteps
    if footstep_plan.task != com_trajectory.task:
        raise PlanConversionError(
            f"/plan/footsteps is for task {footstep_plan.task!r} but /plan/com_trajectory for "
            f"{com_trajectory.task!r}; fix: wait for the pair the planner publishes together"
        )
    if len(steps) < 2:
        raise PlanConversionError(
            f"the footstep plan has {len(steps)} footsteps; a walk needs p_0 and at least one step"
        )
    if len(com_trajectory.samples) < 2:
        raise PlanConversionError(
            f"the CoM trajectory has {len(com_trajectory.samples)} samples; it needs at least 2"
        )
