"""The robot-paced gait: the planner's contact path p_0 .. p_K walked in this robot's own steps.

Pure (no ROS); one function, ``robot_paced_plan``, serves ``ltl_walk env1``
(ltl_locomotion.walk_env1, from a PlanResult) and the graph (qp_controller.gait.conversion, from
/plan/footsteps: the first plan and the replacements mid-walk), so every plan is walked the same way.

The planner's primitive (Sec. V) makes 0.4-0.6 m steps with 0.65 s single supports and turns
0.3 rad per step for up to 14 steps in a row; with a point foot that amplifies a 1 cm prediction
error to ~12 cm a step (E = e^{ωT} ≈ 12) and the base yaw lags the heading. The robot-paced plan
keeps the planner's contact points and their order but not its timing nor its c(t): every planner
step becomes 0.4 s robot steps along the segment p_{k-1} -> p_k, and the CoM reference is the LIP
of those footsteps (qp_controller.lip_plan).
"""

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from ltl_planner.environment.foothold_model import FootholdModel, foot_position_in_world
from ltl_planner.environment.footholds import (
    changes_level,
    foothold_admissible,
    lateral_separation_check,
    plan_contacts,
)
from qp_controller.controller_config import FOOT_RADIUS_M, ControllerConfig
from qp_controller.exceptions import PlanError
from qp_controller.foot_placement import search_admissible
from qp_controller.lip_plan import _com_samples
from qp_controller.plan import FEET, Footstep, WalkingPlan

INITIAL_DOUBLE_SUPPORT_S = 0.5
# Lateral distance between the feet [m] (the robot's hips are 0.2 m apart).
PACED_STEP_WIDTH_M = 0.2
# Landing below a riser, the foot stays this far from its edge [m] (see robot_paced_plan).
STEP_DOWN_EDGE_MARGIN_M = 0.12
# Nominal LIP CoM height of the robot-paced plan above the stance foot's level [m].
PACED_COM_HEIGHT_M = 0.70
# env1's 0.15 m stairs (stairs4 has 0.08 m): the CoM rises 60 % of the next level change during
# the stance and the swing apex is 5 cm (not 8) above the higher end, else the swing foot comes
# within 0.45 m of the base (a fall by sim_bridge.fall_detection). Measured with ltl_walk env1:
# 44 -> 81 of 108 steps. A 0.05 s double support between steps: friction at two points is what
# turns a point-footed base (single support conserves its yaw momentum; docs/robot_and_control.md).
# The controller configuration that walks robot-paced plans.
ROBOT_PACED_CONTROLLER_CONFIG = ControllerConfig(com_level_anticipation=0.6, swing_clearance_m=0.05,
                                                 step_double_support_s=0.05)
# A foothold moved by the controller's feedback keeps this free level around the foot's sphere
# before a drop edge [m]; the planner keeps FootholdModel.level_margin_m (0.07), and the difference
# is the step-to-step law's room to move a foot outwards beside a drop (env1 phi1 fell sideways at
# step 44 with the feet held at 0.07, walked whole with 0.02: docs/robot_and_control.md).
GUARD_LEVEL_MARGIN_M = 0.02
# Fractions of a stair step tried, in order, for its one intermediate contact [-].
_STAIR_SPLITS = (0.5, 0.4, 0.6, 0.35, 0.65, 0.3, 0.7)


@dataclass(frozen=True)
class RobotFootholds:
    """The robot's foothold model on one world: ``environment`` (ltl_planner Environment) and
    ``model`` (ltl_planner.environment.footholds.FootholdModel), the pair the planner checks with."""

    environment: object
    model: FootholdModel = FootholdModel()

    @cached_property
    def guard_model(self) -> FootholdModel:
        """The model the controller's guards keep feedback-moved footholds admissible with:
        ``model`` with GUARD_LEVEL_MARGIN_M (if smaller) and without the deep-drop reserve, so the
        step-to-step law may use the room the planner left beside a drop."""
        return replace(self.model, drop_margin_per_drop=0.0,
                       level_margin_m=min(self.model.level_margin_m, GUARD_LEVEL_MARGIN_M))

    def admissible(self, x_m: float, y_m: float, level_m: float) -> bool:
        """Whether a foot may stand at (x, y) on the level ``level_m`` [m] (footholds.foothold_admissible)."""
        return foothold_admissible(self.environment, (x_m, y_m), level_m, self.model).ok

    def guard_admissible(self, x_m: float, y_m: float, level_m: float) -> bool:
        """``admissible`` under ``guard_model``: where the controller may move a foot [m]."""
        return foothold_admissible(self.environment, (x_m, y_m), level_m, self.guard_model).ok


# A step of the step-to stair gait (footholds.step_contacts with FootholdModel.step_to_rise_m: one
# foot onto the new level, then the other beside it, 0.6 m swings) [s]. Measured on env2 phi1
# (ltl_walk loop, first 24 planner steps): with 0.45 s the touchdown DCM error grew to 0.157 m over
# the stairs up (the robot falling behind: in the step-to cycle the DCM at a step-up touchdown is
# only L / (e^{2 omega T} - 1) = 2 cm ahead of the foot at 0.45 s); with 0.4 s it stayed <= 0.065 m.
STEP_TO_STEP_S = 0.4
# Around a planned foothold the model rejects, the conversion looks this far for one it accepts [m].
FOOTHOLD_SEARCH_RADIUS_M = 0.15


def model_paced_plan(
    contact_points, first_foot: str, footholds: RobotFootholds, step_duration_s: float = 0.4,
    level_change_step_s: float = 0.45, com_height_m: float = PACED_COM_HEIGHT_M,
    replacing_from: np.ndarray | None = None, step_to_step_s: float = STEP_TO_STEP_S,
) -> WalkingPlan:
    """robot_paced_plan with the robot's foothold model: the robot contacts are the ones the
    planner checked (footholds.plan_contacts: the midpoint and the end of a step on one level, the
    end of a level change, twice when walked step-to), each foot at footholds.foot_position_in_world on its contact's
    level. A foot the model rejects (a plan made without the model) is moved to the nearest point
    it accepts that keeps the lateral separation from the stance foot (along the heading first,
    then sideways, up to FOOTHOLD_SEARCH_RADIUS_M), else kept; the plan carries the model so the
    controller's step adaptation keeps its footholds admissible too. Arguments as robot_paced_plan's.
    """
    points = [tuple(float(v) for v in np.asarray(p, dtype=float).reshape(4)) for p in contact_points]
    if len(points) < 2:
        raise PlanError(f"{len(points)} contact points; a robot-paced walk needs p_0 and at least one step")
    model = footholds.model
    contacts = plan_contacts(points, model)

    def side_of(foot: str) -> int:
        return 1 if foot == FEET[0] else -1

    def foot_xyz(contact, foot: str, stance_xy=None) -> np.ndarray:
        xy = np.array(foot_position_in_world((contact.x, contact.y), contact.heading, side_of(foot), model))

        def ok(candidate: np.ndarray) -> bool:
            if not footholds.admissible(float(candidate[0]), float(candidate[1]), contact.z):
                return False
            return stance_xy is None or lateral_separation_check(stance_xy, candidate, contact.heading, side_of(foot),
                                                                 model).ok

        found = search_admissible(xy, contact.heading, ok, FOOTHOLD_SEARCH_RADIUS_M)
        if found is not None:
            xy = found
        return np.array([xy[0], xy[1], contact.z + model.foot_radius_m])

    other = FEET[1] if first_foot == FEET[0] else FEET[0]
    c0 = contacts[0]
    time_s = INITIAL_DOUBLE_SUPPORT_S if replacing_from is None else 0.0
    other_xyz = foot_xyz(c0, other) if replacing_from is None else np.array(replacing_from, dtype=float).reshape(3)
    footsteps = [Footstep(other, other_xyz, c0.heading, 0.0),
                 Footstep(first_foot, foot_xyz(c0, first_foot), c0.heading, time_s)]
    for i in range(1, len(contacts)):
        previous, contact = contacts[i - 1], contacts[i]
        foot = FEET[1] if footsteps[-1].foot == FEET[0] else FEET[0]
        # A step-to level change (footholds.step_contacts: its contact twice) is walked in
        # step_to_step_s per foot, a step-over-step one in level_change_step_s.
        lifted_from = contacts[i - 2] if i >= 2 else contacts[0]
        stepping_to = contact == previous or (i + 1 < len(contacts) and contacts[i + 1] == contact)
        if stepping_to and (changes_level(previous, contact) or changes_level(lifted_from, contact)):
            time_s += step_to_step_s
        elif changes_level(previous, contact):
            time_s += level_change_step_s
        else:
            time_s += step_duration_s
        stance_xy = footsteps[-1].position_in_world[:2]
        footsteps.append(Footstep(foot, foot_xyz(contact, foot, stance_xy), contact.heading, time_s))
    height = footholds.environment.terrain.height_scalar
    return WalkingPlan(tuple(footsteps), _com_rising_with_steps(_com_samples(footsteps, com_height_m), footsteps),
                       com_height_m=com_height_m, terrain_height_m=height,
                       foothold_admissible=footholds.guard_admissible)


def robot_paced_plan(
    contact_points, first_foot: str, terrain_height_m, sub_steps: int = 2, step_duration_s: float = 0.4,
    level_change_step_s: float = 0.45, step_width_m: float = PACED_STEP_WIDTH_M,
    com_height_m: float = PACED_COM_HEIGHT_M, edge_margin_m: float = 0.06,
    replacing_from: np.ndarray | None = None,
) -> WalkingPlan:
    """WalkingPlan that walks the planner's contact path at this robot's pace.

    Args:
        contact_points: the planner's p_0 .. p_K as (x, y, z, heading_rad) on its CoM line [m, rad].
        first_foot: the foot on p_0 ("left_foot" or "right_foot"); it touches down at the end of
            the initial double support, the other foot stands beside it from t = 0.
        terrain_height_m: ``(x, y) -> height`` [m] of the terrain the robot walks on.
        replacing_from: for a plan that replaces another mid-walk at the touchdown of p_0's foot
            (qp_controller.plan_replacement), the other foot's sphere centre where it stands [m]:
            both initial contacts are at t = 0 (no initial double support), the other foot where it is.
            None: a walk from standing, both feet beside p_0.

    Every planner step on one level is split into ``sub_steps`` steps along the straight segment
    p_{k-1} -> p_k (heading change split alike), each ``step_duration_s`` long, so the robot visits
    every planner contact line point in order at the gait turns30 walks; a step that changes level
    (a stair) is split the same way only where both feet of every intermediate contact stand
    ``edge_margin_m`` inside one level, else it stays one step of ``level_change_step_s``. Each foot
    goes half ``step_width_m`` to its side of the line point, narrowed near a level's edge. The CoM
    reference is the LIP of these footsteps at ``com_height_m``, rising with each level change
    during the stance before it.
    """
    height = terrain_height_m
    points = [np.array(p, dtype=float).reshape(4) for p in contact_points]
    if len(points) < 2:
        raise PlanError(f"{len(points)} contact points; a robot-paced walk needs p_0 and at least one step")
    half = 0.5 * step_width_m
    line = [(points[0][:3], float(points[0][3]), 0.0)]
    for k in range(1, len(points)):
        a, b = points[k - 1], points[k]
        fractions = [i / sub_steps for i in range(1, sub_steps + 1)]
        if abs(a[2] - b[2]) > 1e-6:
            # A stair step: one intermediate contact where both its feet stand flat on one tread.
            ok = [f for f in _STAIR_SPLITS if _split_ok(a, b, f, half, height, edge_margin_m)]
            fractions = [ok[0], 1.0] if ok else [1.0]
        n = len(fractions)
        for s in fractions:
            xyz = a[:3] + s * (b[:3] - a[:3])
            heading = float(a[3] + s * (b[3] - a[3]))
            if n > 1:
                # A split stair step: the intermediate contact stands on whichever level is under it.
                xyz[2] = float(height(float(xyz[0]), float(xyz[1])))
            line.append((xyz, heading, level_change_step_s if n == 1 else step_duration_s))

    def foot_xyz(xyz, heading_rad, foot, stepping_down=False):
        side = 1.0 if foot == FEET[0] else -1.0
        left = np.array([-np.sin(heading_rad), np.cos(heading_rad)])
        level = float(height(float(xyz[0]), float(xyz[1])))
        if stepping_down:
            # Landing below the riser it steps off, the shank (inclined back towards the knee)
            # touches that edge unless the foot lands ~0.12 m from it: narrow the step for that.
            for width in np.linspace(half, 0.02, 9):
                xy = xyz[:2] + side * width * left
                if _flat_at(xy, height, STEP_DOWN_EDGE_MARGIN_M, level):
                    return np.array([xy[0], xy[1], level + FOOT_RADIUS_M])
        # Near a level's side edge (the planner keeps only its line point 0.05 m inside) the foot
        # moves towards the line until it stands edge_margin_m inside the line point's level.
        for width in np.linspace(half, 0.02, 9):
            xy = xyz[:2] + side * width * left
            if _flat_at(xy, height, edge_margin_m, level):
                break
        else:
            xy = xyz[:2] + side * 0.02 * left  # no flat patch: as close to the planner's line as the feet go
        return np.array([xy[0], xy[1], float(height(float(xy[0]), float(xy[1]))) + FOOT_RADIUS_M])

    other = FEET[1] if first_foot == FEET[0] else FEET[0]
    xyz0, h0, _ = line[0]
    time_s = INITIAL_DOUBLE_SUPPORT_S if replacing_from is None else 0.0
    other_xyz = (foot_xyz(xyz0, h0, other) if replacing_from is None
                 else np.array(replacing_from, dtype=float).reshape(3))
    footsteps = [Footstep(other, other_xyz, h0, 0.0), Footstep(first_foot, foot_xyz(xyz0, h0, first_foot), h0, time_s)]
    for (previous, _, _), (xyz, heading, duration) in zip(line[:-1], line[1:]):
        foot = FEET[1] if footsteps[-1].foot == FEET[0] else FEET[0]
        time_s += duration
        footsteps.append(Footstep(foot, foot_xyz(xyz, heading, foot, xyz[2] < previous[2] - 1e-6), heading, time_s))
    return WalkingPlan(tuple(footsteps), _com_rising_with_steps(_com_samples(footsteps, com_height_m), footsteps),
                       com_height_m=com_height_m, terrain_height_m=height)


def _com_rising_with_steps(samples: np.ndarray, footsteps: list[Footstep]) -> np.ndarray:
    """CoM height reference that moves from the stance foot's level to the next foot's level during
    the stance (smoothstep), instead of jumping at touchdown: a 0.15 m stair rise then starts while
    the knee is still straight rather than from a crouch after the swing foot lands."""
    out = samples.copy()
    times = np.array([f.touchdown_time_s for f in footsteps])
    levels = np.array([f.position_in_world[2] for f in footsteps])
    for k in range(1, len(footsteps) - 1):
        rows = (out[:, 0] >= times[k]) & (out[:, 0] < times[k + 1])
        if not np.any(rows) or abs(levels[k + 1] - levels[k]) < 1e-6:
            continue
        duration = times[k + 1] - times[k]
        s = (out[rows, 0] - times[k]) / duration
        out[rows, 3] += (levels[k + 1] - levels[k]) * (3.0 * s**2 - 2.0 * s**3)
        out[rows, 6] = (levels[k + 1] - levels[k]) * 6.0 * s * (1.0 - s) / duration
    return out


def _flat_at(xy: np.ndarray, height, margin_m: float, level_m: float | None = None) -> bool:
    """True when the terrain is one height within ``margin_m`` of ``xy`` (and equals ``level_m`` if given)."""
    ring = [xy + margin_m * np.array([np.cos(t), np.sin(t)]) for t in np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)]
    heights = [float(height(float(x), float(y))) for x, y in [xy, *ring]]
    if level_m is not None:
        heights.append(level_m)
    return max(heights) - min(heights) <= 1e-6


def _split_ok(a: np.ndarray, b: np.ndarray, fraction: float, half_width_m: float, height, edge_margin_m: float) -> bool:
    """True when the contact ``fraction`` of the way along planner step a -> b and both its feet
    stand ``edge_margin_m`` inside one level that is a's or b's (a stair tread, not the ground beside it)."""
    mid = a + fraction * (b - a)
    level = float(height(float(mid[0]), float(mid[1])))
    if min(abs(level - a[2]), abs(level - b[2])) > 1e-6 or not _flat_at(mid[:2], height, edge_margin_m):
        return False
    left = np.array([-np.sin(float(mid[3])), np.cos(float(mid[3]))])
    return all(_flat_at(mid[:2] + side * half_width_m * left, height, edge_margin_m, level) for side in (1.0, -1.0))
