"""The ``env1`` and ``ENV:TASK`` scenarios of ``ltl_walk``: the planner's whole plan of a task, tracked to the end.

``ltl_planner.planner.plan`` (Sec. V) gives p_0 .. p_K on the CoM line with headings ψ_k, the step
times t_k, ζ_k, t_{k+1} and the CoM samples. In the paper's prismatic-pendulum primitive the CoM is
at its apex above p_k at t_k and the stance switches to p_{k+1} at ζ_k, so foot p_{k+1} touches down
at ζ_k. The robot's feet sit under its hips: each goes half the step width to its own side of p_k
(as qp_controller.gait.conversion does for the ROS path). The robot starts at rest on both feet
``initial_double_support_s`` before the plan's t = 0 (the planner starts moving at 0.5 m/s).
"""


import numpy as np
import yaml

from ltl_locomotion.config_paths import config_directory, resolve_environment
from ltl_locomotion.exceptions import LtlLocomotionError
from ltl_locomotion.scenario import Scenario
from ltl_planner.environment import Environment
from ltl_planner.environment.footholds import FootholdModel
from ltl_planner.planner import plan
from qp_controller.gait.robot_paced import (
    ROBOT_PACED_CONTROLLER_CONFIG,
    RobotFootholds,
    model_paced_plan,
    robot_paced_plan,
)
from qp_controller.lip_plan import _com_samples
from qp_controller.plan import FEET, Footstep, WalkingPlan
from sim_bridge.terrain import terrain_from_environment

FOOT_RADIUS_M = 0.01
# The planner keeps its CoM-line contacts 0.1 m from obstacles and 0.05 m from level edges, so a
# foot half the step width to the side of them can touch the pillar or a stair's side: the feet go
# 0.07 m to the side (measured env1: 0.10 m -> 11 steps, 0.07 m -> 14, 0.06 m -> 12).
STEP_WIDTH_M = 0.14
INITIAL_DOUBLE_SUPPORT_S = 0.5
ENV1_CONTROLLER_CONFIG = ROBOT_PACED_CONTROLLER_CONFIG
MIN_FIRST_STANCE_S = 0.45


def _foot_xyz(x: float, y: float, z: float, heading_rad: float, foot: str) -> np.ndarray:
    side = 1.0 if foot == FEET[0] else -1.0
    left = np.array([-np.sin(heading_rad), np.cos(heading_rad), 0.0])
    return np.array([x, y, z]) + side * 0.5 * STEP_WIDTH_M * left + np.array([0.0, 0.0, FOOT_RADIUS_M])


def walking_plan_from_result(
    result, environment, time_scale: float = 1.0, keyframe_bounds: bool = True,
    com_height_override_m: float | None = None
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
        apex_velocity_bounds_m_s=(min(values.apex_velocity_mps),
                                  max(values.apex_velocity_mps)) if keyframe_bounds else None,
    )


def env1_scenario(
    task: str = "phi1", scenario: str = "scn1", time_scale: float = 1.0, keyframe_bounds: bool = False,
    com_height_override_m: float | None = None, robot_paced: bool = True,
):
    """Plan φ1 on env1 with the planner and wrap it as an ltl_walk Scenario."""
    return task_scenario("env1", task, scenario, time_scale, keyframe_bounds, com_height_override_m, robot_paced)


def task_scenario(
    environment_name: str, task: str = "phi1", scenario: str = "scn1", time_scale: float = 1.0,
    keyframe_bounds: bool = False, com_height_override_m: float | None = None, robot_paced: bool = True,
    footholds: FootholdModel | None = None,
):
    """Plan ``task`` (a name in config/tasks.yaml) on ``environment_name`` (config/environments) with
    the planner and wrap it as an ltl_walk Scenario named ``ENV:TASK`` (``env1`` for env1 φ1).

    ``footholds``: the foothold model to plan and convert with (None: FootholdModel() defaults);
    only robot-paced plans use it.

    Raises:
        LtlLocomotionError: an unknown task, or the planner found no plan.
    """
    environment = Environment.from_yaml(resolve_environment(environment_name))
    tasks = yaml.safe_load((config_directory() / "tasks.yaml").read_text())
    if task not in tasks:
        raise LtlLocomotionError(
            f"task {task!r} is not in config/tasks.yaml ({', '.join(tasks)}); fix: use one of them")
    # Robot-paced: the planner checks this robot's feet (ltl_planner/environment/footholds.py).
    model = (footholds if footholds is not None else FootholdModel()) if robot_paced else None
    result = plan(environment, tasks[task], scenario=scenario, timeout_s=120.0, footholds=model)
    if result.status != "succeeded":
        raise LtlLocomotionError(
            f"the planner did not find an {environment_name} plan for {task} ({result.status}: {result.reason}); "
            "fix the planner or the task before walking it"
        )
    if robot_paced:
        walking_plan = robot_paced_plan_from_result(result, environment, model)
    else:
        walking_plan = walking_plan_from_result(result, environment, time_scale, keyframe_bounds, com_height_override_m)
    config = ENV1_CONTROLLER_CONFIG if robot_paced else None
    name = "env1" if (environment_name, task) == ("env1", "phi1") else f"{environment_name}:{task}"
    return Scenario(name, terrain_from_environment(environment), walking_plan, config)


def robot_paced_plan_from_result(result, environment, footholds: FootholdModel | None = None, **options) -> WalkingPlan:
    """The robot-paced WalkingPlan of a succeeded ``PlanResult``'s contact path on ``environment``:
    with ``footholds`` (the model the planner checked the plan with) the robot contacts and feet of
    that model (qp_controller.gait.robot_paced.model_paced_plan, what the graph's controller_node
    walks for ``gait: robot_paced``), else robot_paced_plan on the terrain; ``options`` as theirs."""
    first_foot = FEET[result.steps[0].foot]
    if footholds is not None:
        return model_paced_plan(result.footsteps, first_foot, RobotFootholds(environment, footholds), **options)
    return robot_paced_plan(result.footsteps, first_foot, environment.terrain.height_scalar, **options)
