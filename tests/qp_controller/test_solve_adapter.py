"""The ProxSuite adapter: status translation, iteration caps, failure statuses, warm starts."""

import numpy as np
import proxsuite
import pytest

from qp_controller.problem import QpProblem, VariableLayout
from qp_controller.solve import ProxQpSolver, SolverSettings, solve_qp, translate_status

LAYOUT = VariableLayout(nv=0, na=0)  # unused by the solver; the small problems below are not robots
OUTPUT = proxsuite.proxqp.QPSolverOutput


def _problem(H, g, A, b, C, lower, upper) -> QpProblem:
    as_array = lambda values: np.array(values, dtype=float)  # noqa: E731
    return QpProblem(LAYOUT, as_array(H), as_array(g), as_array(A), as_array(b), as_array(C), as_array(lower),
                     as_array(upper))


def _known() -> QpProblem:
    """min 1/2 |x|^2 - (2, 1) x  s.t.  x0 + x1 = 1,  x0 <= 0.2  ->  x = (0.2, 0.8) (without the
    inequality it would be (1, 0))."""
    return _problem(np.eye(2), [-2.0, -1.0], [[1.0, 1.0]], [1.0], [[1.0, 0.0]], [-1e20], [0.2])


def _infeasible() -> QpProblem:
    """x0 + x1 = 5 but -1 <= x0 + x1 <= 1."""
    return _problem(np.eye(2), [0.0, 0.0], [[1.0, 1.0]], [5.0], [[1.0, 1.0]], [-1.0], [1.0])


@pytest.mark.parametrize(
    ("native", "expected"),
    [
        (OUTPUT.PROXQP_SOLVED, "solved"),
        (OUTPUT.PROXQP_MAX_ITER_REACHED, "max_iterations"),
        (OUTPUT.PROXQP_PRIMAL_INFEASIBLE, "primal_infeasible"),
        (OUTPUT.PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE, "primal_infeasible"),
        (OUTPUT.PROXQP_DUAL_INFEASIBLE, "dual_infeasible"),
        (OUTPUT.PROXQP_NOT_RUN, "not_run"),
        ("something else", "not_run"),
    ],
)
def test_statuses_are_translated_once_at_the_adapter(native, expected):
    assert translate_status(native) == expected


def test_known_problem_is_solved():
    solution = solve_qp(_known(), ProxQpSolver())
    assert solution.found and solution.status == "solved"
    np.testing.assert_allclose(solution.x, [0.2, 0.8], atol=1e-5)
    assert not solution.cold_retry
    assert 0 < solution.outer_iterations <= SolverSettings().max_iterations
    assert solution.outer_iterations <= solution.iterations


def test_infeasible_problem_reports_status_and_zero_vector():
    solver = ProxQpSolver()
    solve_qp(_known(), solver)  # a warm start first: the infeasible one is retried cold, then fails
    solution = solve_qp(_problem(np.eye(2), [0, 0], [[1, 1]], [5], [[1, 1]], [-1], [1]), solver)
    assert not solution.found
    assert solution.status == "primal_infeasible"
    assert solution.cold_retry
    assert np.array_equal(solution.x, np.zeros(2))


def _nan_in(where: str) -> QpProblem:
    arrays = dict(H=np.eye(2), g=np.zeros(2), A=np.ones((1, 2)), b=np.ones(1), C=np.eye(2)[:1], lower=[-1.0],
                  upper=[1.0])
    key = {"l": "lower", "u": "upper"}.get(where, where)
    arrays[key] = np.array(arrays[key], dtype=float)
    arrays[key].flat[0] = np.nan
    return _problem(**arrays)


@pytest.mark.parametrize("where", ["H", "g", "A", "b", "C", "l", "u"])
def test_nan_problem_is_rejected_before_proxqp_never_nan(where):
    solution = solve_qp(_nan_in(where), ProxQpSolver())
    assert not solution.found
    assert solution.status == "not_finite_problem"
    assert solution.iterations == 0
    assert np.all(np.isfinite(solution.x)) and np.array_equal(solution.x, np.zeros(2))
    assert solution.detail.startswith(f"{where}[0") or solution.detail.startswith("inequality row 0: ")
    assert "nan" in solution.detail


@pytest.mark.parametrize("where", ["H", "g", "A", "b", "C", "l", "u"])
def test_nan_problem_without_precheck_is_not_finite_and_capped(where):
    settings = SolverSettings(precheck=False)
    solution = solve_qp(_nan_in(where), ProxQpSolver(settings))
    assert not solution.found
    assert solution.status == "not_finite"
    assert np.all(np.isfinite(solution.x)) and np.array_equal(solution.x, np.zeros(2))
    assert solution.iterations <= settings.max_total_iterations


def test_iteration_caps_bound_the_reported_work():
    # One outer iteration cannot reach 1e-12 on this ill-conditioned problem.
    settings = SolverSettings(eps_abs=1e-12, max_iterations=1, max_inner_iterations=3)
    H = np.diag([1e8, 1e-4, 1.0])
    problem = _problem(H, [1.0, -1.0, 3.0], [[1.0, 1.0, 1.0]], [2.0], [[1.0, -1.0, 0.0]], [-0.5], [0.5])
    solution = solve_qp(problem, ProxQpSolver(settings))
    assert solution.status == "max_iterations"
    assert not solution.found
    assert 0 < solution.iterations <= settings.max_total_iterations == 4


def test_a_warm_attempt_that_reaches_the_cap_is_retried_cold_once():
    # min 1/2 |x|^2 - 100 (x0 + x1) s.t. x0 = x1, x0 <= 1 needs more than two outer iterations.
    settings = SolverSettings(max_iterations=2)
    solver = ProxQpSolver(settings)
    assert solve_qp(_problem(np.eye(2), [0.0, 0.0], [[1.0, -1.0]], [0.0], [[1.0, 0.0]], [-1e20], [1e20]), solver).found
    solution = solve_qp(_problem(np.eye(2), [-100.0, -100.0], [[1.0, -1.0]], [0.0], [[1.0, 0.0]], [-1e20], [1.0]),
                        solver)
    assert solution.status == "max_iterations" and not solution.found
    assert solution.cold_retry
    assert 0 < solution.iterations <= 2 * settings.max_total_iterations


def test_wall_clock_guard_reports_but_never_changes_the_solution():
    patient = solve_qp(_known(), ProxQpSolver(SolverSettings(wall_clock_guard_s=float("inf"))))
    hasty = solve_qp(_known(), ProxQpSolver(SolverSettings(wall_clock_guard_s=0.0)))
    assert hasty.found and hasty.over_time_budget and not patient.over_time_budget
    assert np.array_equal(hasty.x, patient.x)


def test_warm_start_reuses_the_instance_and_recovers_after_failure():
    solver = ProxQpSolver()
    first = solve_qp(_known(), solver)
    second = solve_qp(_known(), solver)
    assert second.found and second.iterations <= first.iterations
    assert not solve_qp(_infeasible(), solver).found
    recovered = solve_qp(_known(), solver)
    assert recovered.found
    np.testing.assert_allclose(recovered.x, first.x, atol=1e-6)


def test_wrong_dimensions_are_a_status_not_a_proxsuite_exception():
    solver = ProxQpSolver()
    bad = _problem(np.eye(2), [0.0, 0.0, 0.0], [[1.0, 1.0]], [1.0], [[1.0, 0.0]], [-1.0], [1.0])
    solution = solve_qp(bad, solver)
    assert solution.status == "solver_error"
    assert "wrong argument size" in solution.detail
    assert np.array_equal(solution.x, np.zeros(2))
