"""build_qp: the pure assembly of eq. (15) from model terms and task references (no solver).

Most of eq. (15) does not change from tick to tick: the selection-matrix tasks (torque change,
torque magnitude, base attitude, posture, foot slacks) contribute constant blocks to H, and the
constraint rows of the torque limits, friction cones and joint limits are constant matrices. Those
parts are computed once per (robot, weights) from the very task and constraint functions that
build_qp_reference sums term by term (qp_controller/build_reference.py), and kept read-only in a
QpStructure. Each tick then only writes the state-dependent blocks: the CoM task (J_com), the
dynamics rows (M, J_c^T), the foot rows (J_f), the vectors g, b and the joint-limit bounds.
The result equals build_qp_reference to rounding (tests/qp_controller/test_tick_equivalence.py).
"""

from dataclasses import dataclass

import numpy as np

from qp_controller.constraints.dynamics import dynamics_constraint
from qp_controller.constraints.foot_acceleration import foot_acceleration_constraint
from qp_controller.constraints.friction_cone import friction_cone_constraint
from qp_controller.constraints.joint_limits import joint_limit_bounds, joint_limit_constraint
from qp_controller.constraints.torque_limits import torque_limit_constraint
from qp_controller.model_terms import ModelTerms
from qp_controller.plan import FEET
from qp_controller.problem import CostTerm, QpProblem, VariableLayout
from qp_controller.references import QpWeights, TaskReferences
from qp_controller.robot_model import RobotModel
from qp_controller.tasks.base_orientation_task import base_orientation_task
from qp_controller.tasks.foot_slack_task import foot_slack_task
from qp_controller.tasks.posture_task import posture_task
from qp_controller.tasks.torque_regularisation import torque_change_task, torque_magnitude_task


def _read_only(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class QpStructure:
    """The state-independent part of eq. (15) for one robot and one set of weights (read-only).

    hessian_by_stance[(left_in_stance, right_in_stance)]: H of every constant-Jacobian cost term
        plus the regularisation; the stance flags choose w_st or w_sw on each foot slack.
    linear_cost_matrix: g = linear_cost_matrix @ (τ_pre, α_base, q̈_posture) for the terms with a
        target (torque change, base attitude, posture; the torque magnitude target is zero),
        i.e. the stacked -2 (W J)^T of each term (n x rows).
    equality_matrix: A with the state-dependent blocks (M, J_c^T, J_f) zero.
    inequality_matrix: C (constant); inequality_lower / _upper_by_stance: l, u with the joint-limit
        rows zero; the upper normal-force bound depends on the stance flags.
    com_weight: w_com per CoM axis (3,).
    """

    layout: VariableLayout
    hessian_by_stance: dict[tuple[bool, bool], np.ndarray]
    linear_cost_matrix: np.ndarray
    equality_matrix: np.ndarray
    inequality_matrix: np.ndarray
    inequality_lower: np.ndarray
    inequality_upper_by_stance: dict[tuple[bool, bool], np.ndarray]
    joint_limit_rows: slice
    com_weight: np.ndarray
    friction_coefficient: float
    max_normal_force_n: float


def _zero_terms(nv: int, na: int) -> ModelTerms:
    """All-zero model terms: the constraint functions then return only their constant blocks."""
    zeros3 = {foot: np.zeros(3) for foot in FEET}
    return ModelTerms(
        mass_matrix=np.zeros((nv, nv)),
        bias_forces=np.zeros(nv),
        com_in_world=np.zeros(3),
        com_velocity_in_world=np.zeros(3),
        com_jacobian=np.zeros((3, nv)),
        com_drift=np.zeros(3),
        foot_positions_in_world=zeros3,
        foot_velocities_in_world=dict(zeros3),
        foot_jacobians={foot: np.zeros((3, nv)) for foot in FEET},
        foot_drifts=dict(zeros3),
        world_R_base=np.eye(3),
        base_angular_velocity_in_base=np.zeros(3),
        joint_positions_rad=np.zeros(na),
        joint_velocities_rad_s=np.zeros(na),
    )


def _hessian(term: CostTerm) -> np.ndarray:
    weighted = term.jacobian * np.reshape(term.weight, (-1, 1)) if np.ndim(term.weight) else term.jacobian * term.weight
    return 2.0 * term.jacobian.T @ weighted


def _linear_cost(term: CostTerm) -> np.ndarray:
    weighted = term.jacobian * np.reshape(term.weight, (-1, 1)) if np.ndim(term.weight) else term.jacobian * term.weight
    return -2.0 * weighted.T


def qp_structure(
    robot: RobotModel, weights: QpWeights, friction_coefficient: float, max_normal_force_n: float
) -> QpStructure:
    """Build the constant part of eq. (15) from the task and constraint functions (slow, once)."""
    layout = VariableLayout(nv=robot.nv, na=robot.n_actuated)
    n, nv, na = layout.size, layout.nv, layout.na
    zero_na, zero3 = np.zeros(na), np.zeros(3)
    targeted_terms = [
        torque_change_task(layout, zero_na, weights.torque_change),
        base_orientation_task(layout, zero3, weights.base_orientation),
        posture_task(layout, zero_na, weights.posture),
    ]
    constant_hessian = np.zeros((n, n))
    for term in targeted_terms + [torque_magnitude_task(layout, weights.torque)]:
        constant_hessian += _hessian(term)
    constant_hessian[np.diag_indices(n)] += weights.regularisation
    hessians, uppers = {}, {}
    terms = _zero_terms(nv, na)
    for stance in ((True, True), (True, False), (False, True), (False, False)):
        hessian = constant_hessian.copy()
        for index, in_stance in enumerate(stance):
            hessian += _hessian(foot_slack_task(layout, index, weights.stance if in_stance else weights.swing))
        hessians[stance] = _read_only(hessian)
        rows = [
            friction_cone_constraint(layout, index, in_stance, friction_coefficient, max_normal_force_n)
            for index, in_stance in enumerate(stance)
        ]
        uppers[stance] = _read_only(np.concatenate([r.upper for r in rows] + [robot.effort_limit_nm, np.zeros(na)]))
    inequalities = [
        friction_cone_constraint(layout, index, True, friction_coefficient, max_normal_force_n)
        for index in range(len(FEET))
    ]
    inequalities.append(torque_limit_constraint(layout, robot.effort_limit_nm))
    inequalities.append(joint_limit_constraint(layout, terms, robot.position_lower_rad, robot.position_upper_rad, 1.0))
    lower = np.concatenate([rows.lower for rows in inequalities[:-1]] + [np.zeros(na)])
    equalities = [dynamics_constraint(layout, terms, FEET)]
    equalities += [foot_acceleration_constraint(layout, terms, foot, index, zero3) for index, foot in enumerate(FEET)]
    n_in = lower.size
    com_weight = np.broadcast_to(np.asarray(weights.com, dtype=float), (3,)).copy()
    return QpStructure(
        layout=layout,
        hessian_by_stance=hessians,
        linear_cost_matrix=_read_only(np.hstack([_linear_cost(term) for term in targeted_terms])),
        equality_matrix=_read_only(np.vstack([rows.A for rows in equalities])),
        inequality_matrix=_read_only(np.vstack([rows.C for rows in inequalities])),
        inequality_lower=_read_only(lower),
        inequality_upper_by_stance=uppers,
        joint_limit_rows=slice(n_in - na, n_in),
        com_weight=_read_only(com_weight),
        friction_coefficient=friction_coefficient,
        max_normal_force_n=max_normal_force_n,
    )


# Constant structures by (robot id, weights, mu, max force). The cached robot is kept alongside and
# compared by identity so that an id reused after garbage collection never matches. Entries are
# read-only, so sharing them across callers cannot leak state.
_STRUCTURES: dict[tuple, tuple[RobotModel, QpStructure]] = {}
_MAX_CACHED_STRUCTURES = 16
_LAST_STRUCTURE: list[tuple | None] = [None]


def cached_qp_structure(
    robot: RobotModel, weights: QpWeights, friction_coefficient: float, max_normal_force_n: float
) -> QpStructure:
    """qp_structure, computed once per distinct argument set."""
    last = _LAST_STRUCTURE[0]
    # The walking controller passes the same robot and weights objects every tick: identity
    # checks answer without hashing the weights dataclass.
    if (
        last is not None
        and last[0] is robot
        and last[1] is weights
        and last[2] == friction_coefficient
        and last[3] == max_normal_force_n
    ):
        return last[4]
    key = (id(robot), weights, friction_coefficient, max_normal_force_n)
    try:
        entry = _STRUCTURES.get(key)
    except TypeError:
        # Weights holding arrays are not hashable: cache only as the last structure.
        entry, key = None, None
    if entry is not None and entry[0] is robot:
        structure = entry[1]
    else:
        structure = qp_structure(robot, weights, friction_coefficient, max_normal_force_n)
        if key is not None:
            if len(_STRUCTURES) >= _MAX_CACHED_STRUCTURES:
                _STRUCTURES.clear()
            _STRUCTURES[key] = (robot, structure)
    _LAST_STRUCTURE[0] = (robot, weights, friction_coefficient, max_normal_force_n, structure)
    return structure


def build_qp(robot: RobotModel, terms: ModelTerms, references: TaskReferences,
             weights: QpWeights = QpWeights()) -> QpProblem:
    """Assemble eq. (15): costs (15a) + added attitude/posture tasks, equalities (15b-15e),
    inequalities (15f-15h). Pure: same inputs give the same QpProblem (fresh H, g, A, b, l, u;
    C is a shared read-only constant). Equal to build_qp_reference to rounding."""
    structure = cached_qp_structure(robot, weights, references.friction_coefficient, references.max_normal_force_n)
    return build_qp_from_structure(structure, robot, terms, references)


def build_qp_from_structure(
    structure: QpStructure, robot: RobotModel, terms: ModelTerms, references: TaskReferences
) -> QpProblem:
    """build_qp with the constant part given: writes only the state-dependent blocks."""
    layout = structure.layout
    nv = layout.nv
    left, right = FEET
    stance = (bool(references.foot_in_stance[left]), bool(references.foot_in_stance[right]))
    # Costs (15a): constant H plus the CoM task 2 J_com^T W J_com on the q̈ block.
    com_jacobian = terms.com_jacobian
    weighted_com = com_jacobian * structure.com_weight[:, None]
    H = structure.hessian_by_stance[stance].copy()
    H[:nv, :nv] += 2.0 * com_jacobian.T @ weighted_com
    targets = np.concatenate(
        (
            references.previous_torques_nm,
            references.base_angular_acceleration_in_base,
            references.joint_acceleration_rad_s2,
        )
    )
    g = structure.linear_cost_matrix @ targets
    g[:nv] -= 2.0 * weighted_com.T @ (references.com_acceleration_in_world - terms.com_drift)
    # Equalities (15b-15e): dynamics rows then three rows per foot.
    A = structure.equality_matrix.copy()
    A[:nv, :nv] = terms.mass_matrix
    jacobian_left, jacobian_right = terms.foot_jacobians[left], terms.foot_jacobians[right]
    A[:nv, layout.force(0)] = -jacobian_left.T
    A[:nv, layout.force(1)] = -jacobian_right.T
    A[nv : nv + 3, :nv] = jacobian_left
    A[nv + 3 : nv + 6, :nv] = jacobian_right
    b = np.empty(nv + 6)
    np.negative(terms.bias_forces, out=b[:nv])
    np.subtract(references.foot_acceleration_in_world[left], terms.foot_drifts[left], out=b[nv : nv + 3])
    np.subtract(references.foot_acceleration_in_world[right], terms.foot_drifts[right], out=b[nv + 3 :])
    # Inequalities (15f-15h): constant C; only the joint-limit bounds move with the state.
    lower = structure.inequality_lower.copy()
    upper = structure.inequality_upper_by_stance[stance].copy()
    rows = structure.joint_limit_rows
    lower[rows], upper[rows] = joint_limit_bounds(
        terms.joint_positions_rad,
        terms.joint_velocities_rad_s,
        robot.position_lower_rad,
        robot.position_upper_rad,
        references.joint_limit_horizon_s,
    )
    return QpProblem(layout=layout, H=H, g=g, A=A, b=b, C=structure.inequality_matrix,
                     lower=lower, upper=upper)
