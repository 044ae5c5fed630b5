"""QP faults injected into a real walk (real PyBullet DIRECT, real ProxSuite): the controller sends
its safe command while the QP fails, reports the solver status, and returns to the QP after."""

import pytest

from ltl_locomotion.disturbed_walk import run_disturbed
from qp_controller.fault_injection import FaultInjectingSolver, FaultInjectionError, FaultWindow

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


@pytest.mark.parametrize("kind, status", [("nan", "not_finite"), ("infeasible", "max_iterations")])
def test_qp_fault_window_gives_safe_command_then_recovers(kind, status):
    result, records = _walk_with_fault(kind)
    assert not result.fell, result.fall_detail
    assert result.non_finite_torque_ticks == 0
    assert result.over_limit_torque_ticks == 0
    # One solve call per tick once the stop state is over (status "not_run" before that).
    solved_ticks = [r for r in records if r[1] != "not_run"]
    window = solved_ticks[FIRST_CALL:FIRST_CALL + WINDOW_TICKS]
    assert len(window) == WINDOW_TICKS
    assert {r[1] for r in window} == {status}
    assert all(r[2] for r in window)
    assert result.safe_ticks_walking == WINDOW_TICKS
    assert solved_ticks[FIRST_CALL - 1][1] == "solved" and not solved_ticks[FIRST_CALL - 1][2]
    after = solved_ticks[FIRST_CALL + WINDOW_TICKS:]
    assert after[0][1] == "solved" and not after[0][2]
    # It keeps walking on the QP after the fault.
    assert after[-1][3] > window[-1][3]


def test_fault_window_rejects_unknown_kind_with_the_rule():
    with pytest.raises(FaultInjectionError, match=r"FaultWindow.kind = 'zero' violates kind in \('nan', 'infeasible'\)"):
        FaultWindow("zero", 0, 1)


def test_fault_window_covers_exactly_its_calls():
    window = FaultWindow("nan", 5, 3)
    assert [c for c in range(12) if window.covers(c)] == [5, 6, 7]
