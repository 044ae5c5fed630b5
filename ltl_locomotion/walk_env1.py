"""The ``env1`` scenario of ``ltl_walk``: the planner's whole env1 plan for φ1, tracked to the end.

``ltl_planner.planner.plan`` (Sec. V) gives p_0 .. p_K on the CoM line with headings ψ_k, the step
times t_k, ζ_k, t_{k+1} and the CoM samples. In the paper's prismatic-pendulum primitive the CoM is
at its apex above p_k at t_k and the stance switches to p_{k+1} at ζ_k, so foot p_{k+1} touches down
at ζ_k. The robot's feet sit under its hips: each goes half the step width to its own side of p_k
(as ltl_locomotion.plan_conversion does for the ROS path). The robot starts at rest on both feet
``initial_double_support_s`` before the plan's t = 0 (the planner starts moving at 0.5 m/s).
"""

import dataclasses

import numpy as np
import yaml

from ltl_locomotion.config_paths import config_directory, resolve_environment
from qp_controller.lip_plan import _com_samples
from qp_controller.plan import FEET, Footstep, WalkingPlan
from qp_controller.walking_controller import ControllerConfig
from sim_bridge.terrain import terrain_from_environment

FOOT_RADIUS_M = 0.01
# The planner keeps its CoM-line contacts 0.1 m from obstacles and 0.05 m from level edges, so a
# foot half the step width to the side of them can touch the pillar or a stair's side: the feet go
# 0.07 m to the side (measured env1: 0.10 m -> 11 steps, 0.07 m -> 14, 0.06 m -> 12).
STEP_WIDTH_M = 0.14
INITIAL_DOUBLE_SUPPORT_S = 0.5
# Robot-paced env1 (robot_paced_plan_from_result): the planner's clearance is measured from its
# CoM-line contacts, the feet sit 0.1 m beside that line and a shank is ~0.05 m thick, so the plan
# this robot walks keeps the line 0.2 m from obstacles (env1.yaml's 0.1 m makes the right shank hit
# the pillar). Not changed in env1.yaml: at 0.2 m φ2/scn1 becomes infeasible (measured).
BODY_CLEARANCE_M = 0.2
PACED_STEP_WIDTH_M = 0.2
STEP_DOWN_EDGE_MARGIN_M = 0.12
# env1's 0.15 m stairs (stairs4 has 0.08 m): the CoM rises 60 % of the next level change during
# the stance and the swing apex is 5 cm (not 8) above the higher end, else the swing foot comes
# within 0.45 m of the base (a fall by sim_bridge.fall_detection). Measured: 44 -> 81 of 108 steps.
ENV1_CONTROLLER_CONFIG = ControllerConfig(com_level_anticipation=0.6, swing_clearance_m=0.05)
MIN_FIRST_STANCE_S = 0.45


def _foot_xyz(x: float, y: float, z: float, heading_rad: float, foot: str) -> np.ndarray:
    side = 1.0 if foot == FEET[0] else -1.0
    left = np.array([-np.sin(heading_rad), np.cos(heading_rad), 0.0])
    return np.array([x, y, z]) + side * 0.5 * STEP_WIDTH_M * left + np.array([0.0, 0.0, FOOT_RADIUS_M])


def walking_plan_from_result(
    result, environment, time_scale: float = 1.0, keyframe_bounds: bool = True, com_height_override_m: float | None = None
) -> WalkingPlan:
    """WalkingPlan (qp_controller.plan) for a succeeded ``PlanResult`` on ``environment``.

    ``time_scale`` < 1 replays the same footsteps and CoM path faster (times multiplied by it,
    velocities divided by it); 1 keeps the planner's timing.
    """
    steps = result.steps
    offset = INITIAL_DOUBLE_SUPPORT_S
    # The planner's first stance ends at zeta_0 (~0.37 s), too short a first swing for a robot
    # that starts at rest: the first stance lasts at least MIN_FIRST_STANCE_S.
    first_stance_extension_s = max(MIN_FIRST_STANCE_S - time_scale * float(steps[0].switch_time_s), 0.0)
    first_foot = FEET[steps[0].foot]
    other = FEET[1] if first_foot == FEET[0] else FEET[0]
    x0, y0, z0, h0 = result.footsteps[0]
    footsteps = [
        Footstep(other, _foot_xyz(x0, y0, z0, h0, other), float(h0), 0.0),
        Footstep(first_foot, _foot_xyz(x0, y0, z0, h0, first_foot), float(h0), offset),
    ]
    for k in range(1, len(result.footsteps)):
        x, y, z, heading = result.footsteps[k]
        foot = FEET[steps[k].foot] if k < len(steps) else (FEET[1] if footsteps[-1].foot == FEET[0] else FEET[0])
        touchdown = offset + first_stance_extension_s + time_scale * float(steps[k - 1].switch_time_s)
        footsteps.append(Footstep(foot, _foot_xyz(x, y, z, heading, foot), float(heading), touchdown))
    com = np.array(result.com, dtype=float)
    stance_z = np.array([result.footsteps[min(int(i), len(result.footsteps) - 1)][2] for i in result.com_step_index])
    com_height_m = float(np.median(com[:, 3] - stance_z))
    if com_height_override_m is not None:
        # Walk the same plan with the CoM higher (the planner's 0.65 m bends this robot's knees so
        # far on 0.5 m steps that a shank touches the ground); the reference is shifted alike.
        com[:, 3] += com_height_override_m - com_height_m
        com_height_m = com_height_override_m
    # Lead-in: the LIP start from rest (a small lean whose growth starts the walk), then the planner's c(t).
    lead_in = _com_samples(footsteps, com_height_m)
    lead_in = lead_in[lead_in[:, 0] < offset]
    planned = com.copy()
    planned[:, 0] = offset + first_stance_extension_s + time_scale * planned[:, 0]
    planned[:, 4:7] /= time_scale
    samples = np.vstack([lead_in, planned])
    values = environment.keyframe_values
    return WalkingPlan(
        tuple(footsteps), samples, com_height_m=com_height_m, terrain_height_m=environment.terrain.height_scalar,
        step_length_bounds_m=(min(values.step_length_m), max(values.step_length_m)) if keyframe_bounds else None,
        apex_velocity_bounds_m_s=(min(values.apex_velocity_mps), max(values.apex_velocity_mps)) if keyframe_bounds else None,
    )


def env1_scenario(
    task: str = "phi1", scenario: str = "scn1", time_scale: float = 1.0, keyframe_bounds: bool = False,
    com_height_override_m: float | None = None, robot_paced: bool = True,
):
    """Plan φ1 on env1 with the planner and wrap it as an ltl_walk Scenario."""
    from ltl_locomotion.walk import Scenario  # noqa: PLC0415 (walk imports this module lazily)
    from ltl_planner.environment import Environment  # noqa: PLC0415
    from ltl_planner.planner import plan  # noqa: PLC0415

    environment = Environment.from_yaml(resolve_environment("env1"))
    if robot_paced:
        environment = with_body_clearance(environment)
    formula = yaml.safe_load((config_directory() / "tasks.yaml").read_text())[task]
    result = plan(environment, formula, scenario=scenario, timeout_s=120.0)
    if result.status != "succeeded":
        from ltl_locomotion.exceptions import LtlLocomotionError  # noqa: PLC0415

        raise LtlLocomotionError(
            f"the planner did not find an env1 plan for {task} ({result.status}: {result.reason}); "
            "fix the planner or the task before walking it"
        )
    if robot_paced:
        walking_plan = robot_paced_plan_from_result(result, environment)
    else:
        walking_plan = walking_plan_from_result(result, environment, time_scale, keyframe_bounds, com_height_override_m)
    config = ENV1_CONTROLLER_CONFIG if robot_paced else None
    return Scenario("env1", terrain_from_environment(environment), walking_plan, config)


def robot_paced_plan_from_result(
    result, environment, sub_steps: int = 2, step_duration_s: float = 0.4, level_change_step_s: float = 0.45,
    step_width_m: float = PACED_STEP_WIDTH_M, com_height_m: float = 0.70, edge_margin_m: float = 0.06,
) -> WalkingPlan:
    """WalkingPlan that walks the planner's contact path p_0 .. p_K at this robot's pace.

    The planner's primitive (Sec. V) makes 0.4-0.6 m steps with 0.65 s single supports and turns
    0.3 rad per step for up to 14 steps in a row; with a point foot that amplifies a 1 cm
    prediction error to ~12 cm a step (E = e^{ωT} ≈ 12) and the base yaw lags the heading. Here
    every planner step on one level is split into ``sub_steps`` steps along the straight segment
    p_{k-1} -> p_k (heading change split alike), each ``step_duration_s`` long, so the robot visits
    every planner contact line point in order at the gait turns30 walks; a step that changes level
    (a stair) is split the same way only where both feet of every intermediate contact stand
    ``edge_margin_m`` inside one level, else it stays one step of ``level_change_step_s``. The CoM reference is the LIP of these
    footsteps (qp_controller.lip_plan), not the planner's c(t).
    """
    height = environment.terrain.height_scalar
    points = [np.array(p, dtype=float) for p in result.footsteps]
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

    first_foot = FEET[result.steps[0].foot]
    other = FEET[1] if first_foot == FEET[0] else FEET[0]
    xyz0, h0, _ = line[0]
    footsteps = [Footstep(other, foot_xyz(xyz0, h0, other), h0, 0.0),
                 Footstep(first_foot, foot_xyz(xyz0, h0, first_foot), h0, INITIAL_DOUBLE_SUPPORT_S)]
    time_s = INITIAL_DOUBLE_SUPPORT_S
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


def with_body_clearance(environment, clearance_m: float = BODY_CLEARANCE_M):
    """``environment`` with the planner's obstacle clearance raised to this robot's body clearance."""
    robot = dataclasses.replace(environment.robot, clearance_m=max(environment.robot.clearance_m, clearance_m))
    return dataclasses.replace(environment, robot=robot)


_STAIR_SPLITS = (0.5, 0.4, 0.6, 0.35, 0.65, 0.3, 0.7)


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
