"""The slow, obviously-correct tick path kept for comparison: ``build_qp_reference`` and
``compute_model_terms_reference``.

These are the original implementations (one CostTerm / row block per task and constraint, full
matrix products, Pinocchio's kinematics evaluated twice). The fast path in build.py and
model_terms.py must produce the same numbers (tests/qp_controller/test_tick_equivalence.py checks
it to 1e-9); ``python -m bench.tick_bench`` times both.
"""

import time

import numpy as np
import pinocchio as pin
import proxsuite

from qp_controller.constraints.dynamics import dynamics_constraint
from qp_controller.constraints.foot_acceleration import foot_acceleration_constraint
from qp_controller.constraints.friction_cone import friction_cone_constraint
from qp_controller.constraints.joint_limits import joint_limit_constraint
from qp_controller.constraints.torque_limits import torque_limit_constraint
from qp_controller.exceptions import StateError
from qp_controller.model_terms import ModelTerms, RobotState
from qp_controller.plan import FEET
from qp_controller.problem import CostTerm, QpProblem, VariableLayout
from qp_controller.references import QpWeights, TaskReferences
from qp_controller.robot_model import RobotModel
from qp_controller.solve import QpSolution, translate_status
from qp_controller.tasks.base_orientation_task import base_orientation_task
from qp_controller.tasks.com_task import com_task
from qp_controller.tasks.foot_slack_task import foot_slack_task
from qp_controller.tasks.posture_task import posture_task
from qp_controller.tasks.torque_regularisation import torque_change_task, torque_magnitude_task
from sim_bridge.observation import Observation


def add_cost_reference(H: np.ndarray, g: np.ndarray, term: CostTerm) -> None:
    """Add ``term`` to (H, g) in place: weight ||J x - t||^2 = x^T (J^T W J) x - 2 t^T W J x + const,
    and ProxSuite minimises 1/2 x^T H x + g^T x, hence the factors 2."""
    weighted = term.jacobian * np.reshape(term.weight, (-1, 1)) if np.ndim(term.weight) else term.jacobian * term.weight
    H += 2.0 * term.jacobian.T @ weighted
    g -= 2.0 * weighted.T @ term.target


def build_qp_reference(
    robot: RobotModel, terms: ModelTerms, references: TaskReferences, weights: QpWeights = QpWeights()
) -> QpProblem:
    """Assemble eq. (15) term by term: costs (15a) + added attitude/posture tasks, equalities
    (15b-15e), inequalities (15f-15h). Pure and slow (about 0.3 ms); same result as build_qp."""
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
        add_cost_reference(H, g, term)
    H[np.diag_indices(n)] += weights.regularisation
    equalities = [dynamics_constraint(layout, terms, FEET)]
    equalities += [
        foot_acceleration_constraint(layout, terms, foot, index, references.foot_acceleration_in_world[foot])
        for index, foot in enumerate(FEET)
    ]
    inequalities = [
        friction_cone_constraint(
            layout, index, references.foot_in_stance[foot], references.friction_coefficient,
            references.max_normal_force_n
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
        lower=np.concatenate([rows.lower for rows in inequalities]),
        upper=np.concatenate([rows.upper for rows in inequalities]),
    )


def compute_model_terms_reference(robot: RobotModel, data: pin.Data, state: RobotState) -> ModelTerms:
    """The rigid-body terms of eq. (15) at ``state``, computed the long way: computeAllTerms,
    then a second forward kinematics at zero acceleration for the drifts J̇q̇ (writes ``data``)."""
    model = robot.model
    q, v = state.q, state.v
    pin.computeAllTerms(model, data, q, v)
    mass_matrix = np.array(data.M)
    mass_matrix = np.triu(mass_matrix) + np.triu(mass_matrix, 1).T
    bias = np.array(data.nle)
    com_jacobian = np.array(data.Jcom)
    zero = np.zeros(model.nv)
    pin.forwardKinematics(model, data, q, v, zero)
    pin.updateFramePlacements(model, data)
    feet_p, feet_v, feet_j, feet_a = {}, {}, {}, {}
    for foot, frame_id in robot.foot_frame_ids.items():
        feet_p[foot] = np.array(data.oMf[frame_id].translation)
        feet_v[foot] = np.array(pin.getFrameVelocity(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED).linear)
        feet_a[foot] = np.array(
            pin.getFrameClassicalAcceleration(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED).linear
        )
        feet_j[foot] = np.array(pin.getFrameJacobian(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED)[:3])
    pin.centerOfMass(model, data, q, v, zero)
    return ModelTerms(
        mass_matrix=mass_matrix,
        bias_forces=bias,
        com_in_world=np.array(data.com[0]),
        com_velocity_in_world=np.array(data.vcom[0]),
        com_jacobian=com_jacobian,
        com_drift=np.array(data.acom[0]),
        foot_positions_in_world=feet_p,
        foot_velocities_in_world=feet_v,
        foot_jacobians=feet_j,
        foot_drifts=feet_a,
        world_R_base=np.array(data.oMi[1].rotation),
        base_angular_velocity_in_base=v[3:6].copy(),
        joint_positions_rad=q[7:].copy(),
        joint_velocities_rad_s=v[6:].copy(),
    )


def state_from_observation_reference(robot: RobotModel, observation: Observation) -> RobotState:
    """Pinocchio's (q, v) from a ground-truth observation, mapping joints by name (original code)."""
    base = observation.base
    world_R_base = base.world_R_base
    quat = pin.Quaternion(world_R_base)
    quat.normalize()
    try:
        joints_q = [observation.joint_positions_rad[name] for name in robot.joint_names]
        joints_v = [observation.joint_velocities_rad_s[name] for name in robot.joint_names]
    except KeyError as missing:
        raise StateError("observation joint name", str(missing)) from missing
    q = np.concatenate([base.position_in_world, quat.coeffs(), joints_q])
    v = np.concatenate(
        [
            world_R_base.T @ base.linear_velocity_base_in_world,
            world_R_base.T @ base.angular_velocity_base_in_world,
            joints_v,
        ]
    )
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
        raise StateError("robot state (q, v)", (q, v))
    return RobotState(q=q, v=v)


class OriginalProxQpSolver:
    """The ProxSuite adapter as it was before the tick work, for the benchmark's "original" path:
    ProxQP outer/inner caps 100/50, default eps_primal_inf (1e-4), every failed solve retried
    from a cold start, C passed every tick, and a 5 ms wall-clock guard that rejects a slower
    solution ("too_slow"). Returns qp_controller.solve.QpSolution like ProxQpSolver."""

    def __init__(self) -> None:
        self._qp = None
        self._shape: tuple[int, int, int] | None = None

    def _configure(self, problem: QpProblem) -> None:
        n, n_eq, n_in = problem.H.shape[0], problem.A.shape[0], problem.C.shape[0]
        qp = proxsuite.proxqp.dense.QP(n, n_eq, n_in)
        qp.settings.eps_abs = 1e-6
        qp.settings.eps_rel = 0.0
        qp.settings.max_iter = 100
        qp.settings.max_iter_in = 50
        qp.settings.verbose = False
        qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        qp.init(problem.H, problem.g, problem.A, problem.b, problem.C, problem.lower, problem.upper)
        self._qp = qp
        self._shape = (n, n_eq, n_in)

    def solve(self, problem: QpProblem):
        """Solve ``problem`` the original way."""

        start = time.perf_counter()
        shape = (problem.H.shape[0], problem.A.shape[0], problem.C.shape[0])
        if self._qp is None or self._shape != shape:
            self._configure(problem)
        else:
            self._qp.update(problem.H, problem.g, problem.A, problem.b, problem.C, problem.lower, problem.upper)
        self._qp.solve()
        status = translate_status(self._qp.results.info.status)
        if status != "solved":
            self._configure(problem)
            self._qp.solve()
            status = translate_status(self._qp.results.info.status)
        elapsed = time.perf_counter() - start
        x = np.array(self._qp.results.x)
        iterations = int(self._qp.results.info.iter)
        if status == "solved" and not np.all(np.isfinite(x)):
            status = "not_finite"
        if status == "solved" and elapsed > 5e-3:
            status = "too_slow"
        found = status == "solved"
        if not found:
            x = np.zeros(problem.H.shape[0])
            self._qp = None
            self._shape = None
        return QpSolution(found=found, status=status, x=x, iterations=iterations, solve_time_s=elapsed)
