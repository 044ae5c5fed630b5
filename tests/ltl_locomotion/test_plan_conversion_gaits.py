"""The two conversions of a plan received while standing (the ``gait`` parameter of sim_node and
controller_node): env1's φ1 plan from the planner's messages, as planned and robot-paced."""

import numpy as np
import pytest
from builtin_interfaces.msg import Time

from ltl_locomotion.config_paths import resolve_environment
from ltl_planner import messages
from ltl_planner.task_solver import TaskSolver
from ltl_planner.tasks import load_tasks
from qp_controller.gait.conversion import (
    AS_PLANNED,
    GAITS,
    ROBOT_PACED,
    STANDING_COM_TOLERANCE_M,
    PlanConversionError,
    first_plan_from_messages,
    standing_com_in_world,
    walking_plan_from_messages,
)

PHI1 = load_tasks()["phi1"]
STAMP = Time(sec=1, nanosec=0)


@pytest.fixture(scope="module")
def env1_plan():
    solver = TaskSolver(str(resolve_environment("env1")), "scn1", "levelset")
    outcome = solver.solve(1, PHI1)
    assert outcome.state == "succeeded", outcome.detail
    return (messages.footstep_plan(outcome, STAMP), messages.com_trajectory(outcome, STAMP),
            solver.environment.terrain.height_scalar)


def test_as_planned_is_the_planners_walk(env1_plan):
    footsteps, com, height = env1_plan
    plan = first_plan_from_messages(footsteps, com, AS_PLANNED, height)
    reference = walking_plan_from_messages(footsteps, com, terrain_height_m=height)
    assert plan.step_count == reference.step_count == len(footsteps.footsteps) - 1
    np.testing.assert_array_equal(plan.com_samples_in_world, reference.com_samples_in_world)


def test_robot_paced_visits_every_planner_contact_in_short_alternating_steps(env1_plan):
    footsteps, com, height = env1_plan
    plan = first_plan_from_messages(footsteps, com, ROBOT_PACED, height)
    steps = plan.footsteps
    # At least as many steps as the planner's, each 0.4 s (0.45 s for an unsplit stair step).
    assert plan.step_count > len(footsteps.footsteps) - 1
    durations = np.diff([f.touchdown_time_s for f in steps[1:]])
    assert set(np.round(durations, 6)) <= {0.4, 0.45}, sorted(set(np.round(durations, 6)))
    assert all(a.foot != b.foot for a, b in zip(steps[:-1], steps[1:]))
    assert plan.com_height_m == 0.70
    # Every planner contact p_k has a robot foothold within half the step width (+ edge narrowing) of it.
    feet_xy = np.array([f.position_in_world[:2] for f in steps])
    for k, step in enumerate(footsteps.footsteps):
        distance_m = np.min(np.linalg.norm(feet_xy - [step.position.x, step.position.y], axis=1))
        assert distance_m <= 0.1 + 1e-9, (k, distance_m)
    # Footholds stand on the terrain (sphere centre one foot radius up).
    for f in steps:
        assert abs(f.position_in_world[2] - 0.01 - height(*f.position_in_world[:2])) < 1e-9


def test_both_gaits_start_on_the_same_feet_but_stand_the_com_apart(env1_plan):
    footsteps, com, height = env1_plan
    planned = first_plan_from_messages(footsteps, com, AS_PLANNED, height)
    paced = first_plan_from_messages(footsteps, com, ROBOT_PACED, height)
    for a, b in zip(planned.footsteps[:2], paced.footsteps[:2]):
        assert a.foot == b.foot and a.touchdown_time_s == b.touchdown_time_s
        np.testing.assert_allclose(a.position_in_world, b.position_in_world, atol=1e-9)
    # The standing CoM heights differ by more than the controller's tolerance: a sim_node and a
    # controller_node on different gaits are caught at the first plan.
    offset_m = np.linalg.norm(standing_com_in_world(planned) - standing_com_in_world(paced))
    assert offset_m > STANDING_COM_TOLERANCE_M
    np.testing.assert_allclose(standing_com_in_world(paced)[2], 0.70, atol=1e-9)


def test_an_unknown_gait_is_refused_naming_the_allowed_ones(env1_plan):
    footsteps, com, height = env1_plan
    assert GAITS == ("robot_paced", "as_planned")
    with pytest.raises(PlanConversionError, match=r"gait = 'walking' is not one of robot_paced, as_planned; fix"):
        first_plan_from_messages(footsteps, com, "walking", height)


def test_robot_paced_needs_two_footsteps(env1_plan):
    footsteps, com, height = env1_plan
    short = type(footsteps)(header=footsteps.header, task=footsteps.task, footsteps=footsteps.footsteps[:1])
    with pytest.raises(PlanConversionError, match="the footstep plan has 1 footsteps; a walk needs p_0"):
        first_plan_from_messages(short, com, ROBOT_PACED, height)
