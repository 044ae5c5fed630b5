import numpy as np
import pytest

from ltl_locomotion.walk import flat_scenario
from qp_controller.build import build_qp
from qp_controller.exceptions import PlanError
from qp_controller.model_terms import compute_model_terms, state_from_observation
from qp_controller.plan import Footstep, WalkingPlan
from qp_controller.references import TaskReferences
from qp_controller.robot_model import load_robot_model, standing_posture
from qp_controller.solve import ProxQpSolver, solve_qp
from sim_bridge.pybullet_backend import PyBulletBackend


@pytest.fixture(scope="module")
def standing():
    robot = load_robot_model()
    plan = flat_scenario().plan
    with PyBulletBackend() as backend:
        observation = backend.reset(standing_posture(robot, plan))
    terms = compute_model_terms(robot, robot.model.createData(), state_from_observation(robot, observation))
    return robot, terms


def _references(robot, left_stance=True, right_stance=True):
    return TaskReferences(
        com_acceleration_in_world=np.zeros(3),
        foot_acceleration_in_world={"left_foot": np.zeros(3), "right_foot": np.zeros(3)},
        foot_in_stance={"left_foot": left_stance, "right_foot": right_stance},
        base_angular_acceleration_in_base=np.zeros(3),
        joint_acceleration_rad_s2=np.zeros(robot.n_actuated),
        previous_torques_nm=np.zeros(robot.n_actuated),
    )


def test_build_qp_dimensions_follow_eq15(standing):
    robot, terms = standing
    problem = build_qp(robot, terms, _references(robot))
    assert problem.H.shape == (34, 34)
    assert problem.A.shape == (14 + 6, 34)  # dynamics (15b, 15c) + two foot rows (15d/15e)
    assert problem.C.shape == (10 + 8 + 8, 34)  # friction (15h), torque (15f), joint limits (15g)
    assert np.allclose(problem.H, problem.H.T)
    assert not problem.H.flags.writeable


def test_swing_foot_gets_no_contact_force(standing):
    robot, terms = standing
    problem = build_qp(robot, terms, _references(robot, right_stance=False))
    normal_rows = [4, 9]
    assert problem.upper[normal_rows[0]] > 0.0
    assert problem.upper[normal_rows[1]] == 0.0


def test_standing_qp_solves_and_carries_the_weight(standing):
    robot, terms = standing
    problem = build_qp(robot, terms, _references(robot))
    solution = solve_qp(problem, ProxQpSolver())
    assert solution.found, solution.status
    layout = problem.layout
    vertical = solution.x[layout.force(0)][2] + solution.x[layout.force(1)][2]
    assert vertical == pytest.approx(robot.total_mass_kg * 9.81, rel=0.02)
    assert np.all(np.abs(solution.x[layout.torques]) <= robot.effort_limit_nm + 1e-6)


def test_plan_rejects_repeated_foot_with_message():
    step = Footstep("left_foot", np.zeros(3), 0.0, 0.0)
    with pytest.raises(PlanError, match=r"footsteps\[1\].foot = 'left_foot' repeats"):
        WalkingPlan((step, step, step), np.zeros((2, 7)))
