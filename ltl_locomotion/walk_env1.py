"""The ``env1`` and ``ENV:TASK`` scenarios of ``ltl_walk``: the planner's whole plan of a task, tracked to the end.

``ltl_planner.planner.plan`` (Sec. V) gives the contact path p_0 .. p_K with headings ψ_k, checked
against this robot's feet (ltl_planner/environment/footholds.py); the walk is robot-paced: the
robot's own contacts and step times along that path (qp_controller.gait.robot_paced, what the
graph's controller_node walks for ``gait: robot_paced``).
"""

from ltl_locomotion.config_paths import resolve_environment
from ltl_locomotion.exceptions import LtlLocomotionError
from ltl_locomotion.scenario import Scenario
from ltl_planner.environment import Environment
from ltl_planner.environment.foothold_model import FootholdModel
from ltl_planner.planner import plan
from ltl_planner.tasks import load_tasks
from qp_controller.gait.robot_paced import ROBOT_PACED_CONTROLLER_CONFIG, RobotFootholds, model_paced_plan
from qp_controller.plan import FEET, WalkingPlan
from sim_bridge.terrain import terrain_from_environment

ENV1_CONTROLLER_CONFIG = ROBOT_PACED_CONTROLLER_CONFIG


def env1_scenario(task: str = "phi1", scenario: str = "scn1"):
    """Plan φ1 on env1 with the planner and wrap it as an ltl_walk Scenario."""
    return task_scenario("env1", task, scenario)


def task_scenario(environment_name: str, task: str = "phi1", scenario: str = "scn1",
                  footholds: FootholdModel | None = None):
    """Plan ``task`` (a name in config/tasks.yaml) on ``environment_name`` (config/environments) with
    the planner and wrap it as an ltl_walk Scenario named ``ENV:TASK`` (``env1`` for env1 φ1).

    ``footholds``: the foothold model to plan and convert with (None: FootholdModel() defaults).

    Raises:
        LtlLocomotionError: an unknown task, or the planner found no plan.
    """
    environment = Environment.from_yaml(resolve_environment(environment_name))
    tasks = load_tasks()
    if task not in tasks:
        raise LtlLocomotionError(
            f"task {task!r} is not in config/tasks.yaml ({', '.join(tasks)}); fix: use one of them")
    model = footholds if footholds is not None else FootholdModel()
    result = plan(environment, tasks[task], scenario=scenario, timeout_s=120.0, footholds=model)
    if result.status != "succeeded":
        raise LtlLocomotionError(
            f"the planner did not find an {environment_name} plan for {task} ({result.status}: {result.reason}); "
            "fix the planner or the task before walking it"
        )
    walking_plan = robot_paced_plan_from_result(result, environment, model)
    name = "env1" if (environment_name, task) == ("env1", "phi1") else f"{environment_name}:{task}"
    return Scenario(name, terrain_from_environment(environment), walking_plan, ENV1_CONTROLLER_CONFIG)


def robot_paced_plan_from_result(result, environment, footholds: FootholdModel) -> WalkingPlan:
    """The robot-paced WalkingPlan of a succeeded ``PlanResult``'s contact path on ``environment``:
    the robot contacts and feet of ``footholds``, the model the planner checked the plan with."""
    first_foot = FEET[result.steps[0].foot]
    return model_paced_plan(result.footsteps, first_foot, RobotFootholds(environment, footholds))
