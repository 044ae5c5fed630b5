"""The adapter's pre-check: problems that their bounds or non-finite entries prove unusable are
rejected with a named status and a message, without calling ProxQP; the rest reach ProxQP, capped."""

import numpy as np
import pytest

from qp_controller import solve
from qp_controller.problem import QpProblem, VariableLayout
from qp_controller.solve import ProxQpSolver, SolverSettings, check_problem, row_families, solve_qp

LAYOUT = VariableLayout(nv=0, na=0)  # unused by the solver; the small problems below are not robots
FREE = 1e20  # the builder's "unbounded"


class ProxQpCalled(Exception):
    """Raised by the stand-in for ProxQpSolver._attempt: the pre-check let a problem through."""


@pytest.fixture
def no_proxqp(monkeypatch):
    """Make any call into ProxQP fail the test."""

    def attempt(self, problem):
        raise ProxQpCalled("ProxQP was called")

    monkeypatch.setattr(ProxQpSolver, "_attempt", attempt)


def _problem(C, lower, upper, H=None) -> QpProblem:
    """min 1/2 |x|^2 - (1, 1) x  s.t.  x0 + x1 = 1 (equality), lower <= C x <= upper; x in R^2."""
    as_array = lambda values: np.array(values, dtype=float)  # noqa: E731
    H = np.eye(2) if H is None else H
    return QpProblem(LAYOUT, as_array(H), as_array([-1.0, -1.0]), as_array([[1.0, 1.0]]), as_array([1.0]),
                     as_array(C), as_array(lower), as_array(upper))


def test_crossed_bounds_are_rejected_by_name_without_proxqp(no_proxqp):
    problem = _problem([[1.0, 0.0], [0.0, 1.0]], [-FREE, 2.0], [0.8, 1.0])
    solution = solve_qp(problem, ProxQpSolver())
    assert not solution.found
    assert solution.status == "infeasible_bounds"
    assert solution.iterations == 0 and solution.outer_iterations == 0
    assert np.array_equal(solution.x, np.zeros(2))
    assert solution.detail == (
        "inequality row 1: l = 2 > u = 1 + 2e-06: no x satisfies l <= C x <= u to the solver tolerance; "
        "1 such row(s); fix the bounds of that row"
    )


def test_bounds_crossing_within_the_solver_tolerance_are_left_to_proxqp():
    # l exceeds u by 1e-6 < 2 eps_abs: x0 = 0.3 +- 5e-7 would meet both to eps_abs, so nothing is
    # proven and ProxQP decides (it does not solve this one within the caps).
    problem = _problem([[1.0, 0.0]], [0.3 + 1e-6], [0.3])
    assert check_problem(problem, 1e-6) is None
    solution = solve_qp(problem, ProxQpSolver())
    assert solution.status not in solve.PRECHECK_STATUSES
    assert solution.iterations > 0
    crossed = _problem([[1.0, 0.0]], [0.3 + 3e-6], [0.3])
    assert check_problem(crossed, 1e-6).status == "infeasible_bounds"


def test_parallel_rows_with_disjoint_bounds_are_rejected_with_both_rows(no_proxqp):
    # Row 1 = -2 x row 0: x0 <= 0.2 and -2 x0 <= -1 (x0 >= 0.5).
    problem = _problem([[1.0, 0.0], [-2.0, 0.0]], [-FREE, -FREE], [0.2, -1.0])
    solution = solve_qp(problem, ProxQpSolver())
    assert solution.status == "infeasible_bounds"
    assert solution.iterations == 0
    assert solution.detail == (
        "inequality rows 0 and 1 of C are parallel (row 1 = -2 x row 0) and their bounds do not meet: "
        "row 0 needs -1e+20 <= C[0] x <= 0.2, row 1 needs -1e+20 <= C[1] x <= -1 (tolerance 1e-06); "
        "1 such family(ies); fix the bounds of one of the rows or drop it"
    )


def test_parallel_rows_whose_bounds_meet_are_solved():
    # x0 <= 0.4 and -2 x0 <= -0.6 (x0 >= 0.3): the optimum x0 = 0.5 is cut to 0.4.
    problem = _problem([[1.0, 0.0], [-2.0, 0.0]], [-FREE, -FREE], [0.4, -0.6])
    assert check_problem(problem, 1e-6) is None
    solution = solve_qp(problem, ProxQpSolver())
    assert solution.status == "solved"
    np.testing.assert_allclose(solution.x, [0.4, 0.6], atol=1e-5)


def test_all_zero_row_whose_bounds_exclude_zero_is_rejected(no_proxqp):
    problem = _problem([[1.0, 0.0], [0.0, 0.0]], [-FREE, 0.5], [0.8, 1.0])
    solution = solve_qp(problem, ProxQpSolver())
    assert solution.status == "infeasible_bounds"
    assert solution.detail.startswith(
        "inequality row 1 of C is all zero (C x = 0 for every x) but its bounds exclude 0: "
        "l = 0.5 <= 0 <= u = 1 is false"
    )


@pytest.mark.parametrize(
    ("where", "value", "message"),
    [
        ("H", np.inf, "H[0, 0] = inf: H, g, A, b and C must be finite"),
        ("C", -np.inf, "C[0, 0] = -inf: H, g, A, b and C must be finite"),
        ("l", np.nan, "inequality row 0: l = nan, u = 0.8: l and u must not be NaN"),
    ],
)
def test_non_finite_entries_are_rejected_with_the_entry_named(no_proxqp, where, value, message):
    arrays = dict(C=np.array([[1.0, 0.0]]), lower=np.array([-FREE]), upper=np.array([0.8]), H=np.eye(2))
    key = {"l": "lower"}.get(where, where)
    arrays[key].flat[0] = value
    solution = solve_qp(_problem(**arrays), ProxQpSolver())
    assert solution.status == "not_finite_problem"
    assert solution.detail.startswith(message), solution.detail


@pytest.mark.filterwarnings("ignore:overflow encountered in reduce:RuntimeWarning")
def test_large_finite_entries_are_not_mistaken_for_non_finite():
    # The fast test sums each array; 1e308 + 1e308 overflows, but every entry is finite.
    problem = _problem([[1.0, 0.0]], [-FREE], [0.8], H=[[1e308, 0.0], [0.0, 1e308]])
    assert check_problem(problem, 1e-6) is None


def test_row_families_are_computed_once_per_inequality_matrix(monkeypatch):
    calls = []
    real = solve.row_families
    monkeypatch.setattr(solve, "row_families", lambda C: calls.append(C) or real(C))
    first = _problem([[1.0, 0.0]], [-FREE], [0.8])
    solver = ProxQpSolver()
    for _ in range(3):
        assert solve_qp(first, solver).found
    assert len(calls) == 1
    other = _problem([[0.0, 1.0]], [-FREE], [0.8])
    assert solve_qp(other, solver).found
    assert len(calls) == 2


def test_row_families_group_exact_multiples_only():
    C = np.array([[1.0, 2.0], [-3.0, -6.0], [1.0, 2.0 + 1e-9], [0.0, 0.0], [0.5, 1.0]])
    families = row_families(C)
    assert families.zero_rows.tolist() == [3]
    assert families.starts.tolist() == [0]
    assert sorted(families.order.tolist()) == [0, 1, 4]


def test_infeasible_combination_reaches_proxqp_and_is_capped():
    # x0 <= 1, x1 <= 1, x0 + x1 >= 3: no two rows parallel, so only the solver can find it.
    settings = SolverSettings()
    problem = _problem([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]], [-FREE, -FREE, -FREE], [1.0, 1.0, -3.0])
    assert check_problem(problem, settings.eps_abs) is None
    solver = ProxQpSolver(settings)
    assert solve_qp(_problem([[1.0, 0.0]], [-FREE], [0.8]), solver).found  # warm start, then a cold retry
    solution = solve_qp(problem, solver)
    assert not solution.found
    assert solution.status in ("max_iterations", "primal_infeasible")
    assert 0 < solution.iterations <= 2 * settings.max_total_iterations
    assert np.array_equal(solution.x, np.zeros(2))


def test_precheck_can_be_switched_off_to_measure_proxqp_alone():
    problem = _problem([[1.0, 0.0], [0.0, 1.0]], [-FREE, 2.0], [0.8, 1.0])
    settings = SolverSettings(precheck=False)
    solution = solve_qp(problem, ProxQpSolver(settings))
    assert not solution.found
    assert solution.status not in solve.PRECHECK_STATUSES
    assert solution.iterations > 0


def test_wrong_bound_sizes_are_left_to_proxsuite_s_message():
    problem = _problem([[1.0, 0.0]], [-FREE, -FREE], [0.8])
    solution = solve_qp(problem, ProxQpSolver())
    assert solution.status == "solver_error"
    assert "wrong argument size" in solution.detail


def test_problem_without_inequalities_passes():
    problem = QpProblem(LAYOUT, np.eye(2), np.array([-1.0, -1.0]), np.array([[1.0, 1.0]]), np.array([1.0]),
                        np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    assert check_problem(problem, 1e-6) is None
