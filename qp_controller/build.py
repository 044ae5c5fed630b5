"""build_qp: the pure assembly of eq. (15) from model terms and task references (no solver)."""

import numpy as np

from qp_controller.constraints.dynamics import dynamics_constraint
from qp_controller.constraints.foot_acceleration import foot_acceleration_constraint
from qp_controller.constraints.friction_cone import friction_cone_constraint
from qp_controller.constraints.joint_limits import joint_limit_constraint
from qp_controller.constraints.torque_limits import torque_limit_constraint
from qp_controller.model_terms import ModelTerms
from qp_controller.plan import FEET
from qp_controller.problem import CostTerm, QpProblem, VariableLayout
from qp_controller.references import QpWeights, TaskReferences
from qp_controller.robot_model import RobotModel
from qp_controller.tasks.base_orientation_task import base_orientation_task
from qp_controller.tasks.com_task import com_task
from qp_controller.tasks.foot_slack_task import foot_slack_task
from qp_controller.tasks.posture_task import posture_task
from qp_controller.tasks.torque_regularisation import torque_change_task, torque_magnitude_task


def _add_cost(H: np.ndarray, g: np.ndarray, term: CostTerm) -> None:
    # weight * ||J x - t||^2 = x^T (w J^T J) x - 2 w t^T J x + const; ProxSuite minimises 1/2 x^T H x + g^T x.
    weighted = term.jacobian * np.reshape(term.weight, (-1, 1)) if np.ndim(term.weight) else term.jacobian * term.weight
    H += 2.0 * term.jacobian.T @ weighted
    g -= 2.0 * weighted.T @ term.target


def build_qp(robot: RobotModel, terms: ModelTerms, references: TaskReferences, weights: QpWeights = QpWeights()) -> QpProblem:
    """Assemble eq. (15): costs (15a) + added attitude/posture tasks, equalities (15b-15e),
    inequalities (15f-15h). Pure: same inputs give the same QpProblem."""
    layout = VariableLayout(nv=robot.nv, na=robot.n_actuated)
    n = layout.size
    H = np.zeros((n, n))
    g = np.zeros(n)
    costs = [
        com_task(layout, terms, references.com_acceleration_in_world, weights.com),
        torque_change_task(layout, references.previous_torques_nm, weights.torque_change),
        torque_magnitude_task(layout, weights.torque),
        base_orientation_task(layout, references.base_angular_acceleration_in_base, weights.base_orientation),
        posture_task(layout, references.joint_acceleration_rad_s2, weights.posture),
    ]
    for index, foot in enumerate(FEET):
        weight = weights.stance if references.foot_in_stance[foot] else weights.swing
        costs.append(foot_slack_task(layout, index, weight))
    for term in costs:
        _add_cost(H, g, term)
    H[np.diag_indices(n)] += weights.regularisation
    equalities = [dynamics_constraint(layout, terms, FEET)]
    equalities += [
        foot_acceleration_constraint(layout, terms, foot, index, references.foot_acceleration_in_world[foot])
        for index, foot in enumerate(FEET)
    ]
    inequalities = [
        friction_cone_constraint(
            layout, index, references.foot_in_stance[foot], references.friction_coefficient, references.max_normal_force_n
        )
        for index, foot in enumerate(FEET)
    ]
    inequalities.append(torque_limit_constraint(layout, robot.effort_limit_nm))
    inequalities.append(
        joint_limit_constraint(
            layout, terms, robot.position_lower_rad, robot.position_upper_rad, references.joint_limit_horizon_s
        )
    )
    return QpProblem(
        layout=layout,
        H=H,
        g=g,
        A=np.vstack([rows.A for rows in equalities]),
        b=np.concatenate([rows.b for rows in equalities]),
        C=np.vstack([rows.C for rows in inequalities]),
        l=np.concatenate([rows.l for rows in inequalities]),
        u=np.concatenate([rows.u for rows in inequalities]),
    )
