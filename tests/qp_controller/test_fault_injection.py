"""QP faults injected into a real walk (real PyBullet DIRECT, real ProxSuite): the controller sends
its safe command while the QP fails, reports the solver status, and returns to the QP after."""

import numpy as np
import pytest

from bench.disturbed_walk import run_disturbed
from bench.fault_injection import FaultInjectingSolver, FaultInjectionError, FaultWindow, corrupt
from qp_controller.problem import QpProblem, VariableLayout
from qp_controller.solve import check_problem

FIRST_CALL = 1200  # solve call 1200 = tick 1210 = t 1.21 s: mid-walk, third step
WINDOW_TICKS = 30


def _walk_with_fault(kind: str):
    records = []

    def on_tick(controller, observation, diagnostics):
        records.append((diagnostics.time_s, diagnostics.solver_status, diagnostics.safe_command_active,
                        diagnostics.steps_completed))

    result = run_disturbed(
        solver_wrapper=lambda inner: FaultInjectingSolver(inner, FaultWindow(kind, FIRST_CALL, WINDOW_TICKS)),
        end_time_s=2.6, on_tick=on_tick,
    )
    return result, records


@pytest.mark.parametrize(
    "kind, statuses",
    [
        ("nan", {"not_finite_problem"}),
        ("infeasible", {"infeasible_bounds"}),
        ("crossed_bounds", {"infeasible_bounds"}),
        # Not visible to the pre-check: ProxQP runs to its cap or, from some warm starts, proves it.
        ("infeasible_combination", {"max_iterations", "primal_infeasible"}),
    ],
)
def test_qp_fault_window_gives_safe_command_then_recovers(kind, statuses):
    result, records = _walk_with_fault(kind)
    assert not result.fell, result.fall_detail
    assert result.non_finite_torque_ticks == 0
    assert result.over_limit_torque_ticks == 0
    # One solve call per tick once the stop state is over (status "not_run" before that).
    solved_ticks = [r for r in records if r[1] != "not_run"]
    window = solved_ticks[FIRST_CALL:FIRST_CALL + WINDOW_TICKS]
    assert len(window) == WINDOW_TICKS
    assert {r[1] for r in window} <= statuses
    assert all(r[2] for r in window)
    assert result.safe_ticks_walking == WINDOW_TICKS
    assert solved_ticks[FIRST_CALL - 1][1] == "solved" and not solved_ticks[FIRST_CALL - 1][2]
    after = solved_ticks[FIRST_CALL + WINDOW_TICKS:]
    assert after[0][1] == "solved" and not after[0][2]
    # It keeps walking on the QP after the fault.
    assert after[-1][3] > window[-1][3]


def test_fault_window_rejects_unknown_kind_with_the_rule():
    with pytest.raises(FaultInjectionError,
                       match=r"FaultWindow.kind = 'zero' violates kind in \('nan', 'infeasible', 'crossed_bounds', "
                             r"'infeasible_combination'\); fix the fault window"):
        FaultWindow("zero", 0, 1)


def test_fault_window_covers_exactly_its_calls():
    window = FaultWindow("nan", 5, 3)
    assert [c for c in range(12) if window.covers(c)] == [5, 6, 7]


def _small_problem() -> QpProblem:
    """x in R^3, x0 + x1 + x2 = 1, four inequality rows with finite upper bounds, no two parallel."""
    C = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, -1.0, 0.0]])
    return QpProblem(VariableLayout(nv=0, na=0), np.eye(3), np.zeros(3), np.ones((1, 3)), np.ones(1), C,
                     np.full(4, -1e20), np.array([0.5, 0.5, 0.5, 0.2]))


@pytest.mark.parametrize(
    "kind, status, message",
    [
        ("nan", "not_finite_problem", "H[0, 0] = nan: H, g, A, b and C must be finite"),
        ("infeasible", "infeasible_bounds", "inequality rows 0 and 1 of C are parallel (row 1 = 1 x row 0)"),
        ("crossed_bounds", "infeasible_bounds", "inequality row 0: l = 1.5 > u = 0.5 + 2e-06: no x satisfies"),
    ],
)
def test_injected_faults_are_caught_by_the_precheck(kind, status, message):
    problem = _small_problem()
    assert check_problem(problem, 1e-6) is None
    found = check_problem(corrupt(problem, kind), 1e-6)
    assert found.status == status
    assert found.detail.startswith(message), found.detail


def test_infeasible_combination_is_invisible_to_the_precheck_and_contradictory():
    problem = _small_problem()
    bad = corrupt(problem, "infeasible_combination")
    assert check_problem(bad, 1e-6) is None
    # Row 2 := -(row 0 + row 1) with u_2 = -(u_0 + u_1) - 1: it demands x0 + x1 >= 2 while x0, x1 <= 0.5.
    np.testing.assert_array_equal(bad.C[2], [-1.0, -1.0, 0.0])
    assert bad.upper[2] == -2.0 and bad.lower[2] == -1e20
    np.testing.assert_array_equal(bad.C[[0, 1, 3]], problem.C[[0, 1, 3]])
