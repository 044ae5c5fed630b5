"""Fault injection for the tests and the QP-fault benches: a solver wrapper that makes the real
ProxSuite adapter fail on purpose.

``FaultInjectingSolver`` wraps a ProxQpSolver and, for the solve calls in a window, hands the
*real* adapter a corrupted problem so that the failure comes out of the adapter as it would in
the field:

- "nan": H and g filled with NaN; the adapter's pre-check reports "not_finite_problem" without
  calling ProxQP.
- "infeasible": contradictory bounds (two copies of one inequality row, l_2 > u_1); the pre-check
  finds the two parallel rows and reports "infeasible_bounds" without calling ProxQP.
- "crossed_bounds": l := u + 1 on every inequality row; the pre-check reports "infeasible_bounds".
  (What ProxQP itself does on these two: docs/faults_control.md.)
- "infeasible_combination": three rows that contradict only together (row k := -(C_i + C_j) with
  u_k < -(u_i + u_j), no two of them parallel), which the pre-check cannot see; ProxQP runs to its
  iteration cap ("max_iterations") or, from some warm starts, proves it ("primal_infeasible"), so
  this is the kind whose cost the iteration caps bound.

Outside the window the problem is passed through untouched. The controller must then send its
documented safe command (never NaN), report the status, and go back to the QP when it is
feasible again. Nothing here is used by the controller in normal operation.
"""

from dataclasses import dataclass, replace

import numpy as np

from qp_controller.exceptions import QpControllerError
from qp_controller.problem import QpProblem
from qp_controller.solve import ProxQpSolver, QpSolution, check_problem

FAULT_KINDS = ("nan", "infeasible", "crossed_bounds", "infeasible_combination")


class FaultInjectionError(QpControllerError):
    """A FaultWindow is invalid (unknown kind, negative start, non-positive length)."""

    def __init__(self, field_name: str, value: object, rule: str) -> None:
        self.field_name = field_name
        self.value = value
        super().__init__(f"FaultWindow.{field_name} = {value!r} violates {rule}; fix the fault window")


@dataclass(frozen=True)
class FaultWindow:
    """Solve calls [first_call, first_call + call_count) get fault ``kind`` (one of FAULT_KINDS).
    The walking controller solves once per 1 ms tick after its stop state, so call i is the tick
    ``stop_ticks + i`` and call_count is the fault's duration in ms."""

    kind: str
    first_call: int
    call_count: int

    def __post_init__(self) -> None:
        if self.kind not in FAULT_KINDS:
            raise FaultInjectionError("kind", self.kind, f"kind in {FAULT_KINDS}")
        if self.first_call < 0:
            raise FaultInjectionError("first_call", self.first_call, "first_call >= 0")
        if self.call_count < 1:
            raise FaultInjectionError("call_count", self.call_count, "call_count >= 1")

    def covers(self, call: int) -> bool:
        """True when solve call number ``call`` (0-based) is faulted."""
        return self.first_call <= call < self.first_call + self.call_count


def corrupt(problem: QpProblem, kind: str) -> QpProblem:
    """``problem`` made to fail in the way ``kind`` names (module docstring); a new problem."""
    if kind == "nan":
        return replace(problem, H=np.full_like(problem.H, np.nan), g=np.full_like(problem.g, np.nan),
                       A=problem.A.copy(), b=problem.b.copy(), C=problem.C.copy(), lower=problem.lower.copy(),
                       upper=problem.upper.copy())
    if kind == "infeasible":
        # Contradictory bounds: the second inequality row becomes a copy of the first whose lower
        # bound lies above the first row's upper bound, so no x satisfies both.
        C, lower, upper = problem.C.copy(), problem.lower.copy(), problem.upper.copy()
        C[1] = C[0]
        lower[1] = min(float(upper[0]), 1e3) + 1.0
        upper[1] = 1e20
        return replace(problem, H=problem.H.copy(), g=problem.g.copy(), A=problem.A.copy(), b=problem.b.copy(),
                       C=C, lower=lower, upper=upper)
    if kind == "crossed_bounds":
        return replace(problem, H=problem.H.copy(), g=problem.g.copy(), A=problem.A.copy(), b=problem.b.copy(),
                       C=problem.C.copy(), lower=problem.upper + 1.0, upper=problem.upper.copy())
    if kind == "infeasible_combination":
        return _contradicting_sum(problem)
    raise FaultInjectionError("kind", kind, f"kind in {FAULT_KINDS}")


def _contradicting_sum(problem: QpProblem) -> QpProblem:
    # Rows i, j with finite upper bounds, not parallel; row k (the first other row) becomes
    # C_k = -(C_i + C_j) with C_k x <= -(u_i + u_j) - 1, i.e. (C_i + C_j) x >= u_i + u_j + 1, which
    # C_i x <= u_i and C_j x <= u_j exclude. The first (i, j) whose result the adapter's pre-check
    # cannot prove infeasible is used (on the robot's QP, the sum of a friction-pyramid pair is
    # parallel to the normal-force row, which the pre-check would catch).
    bounded = [row for row in range(problem.C.shape[0]) if problem.upper[row] < 1e19 and np.any(problem.C[row] != 0.0)]
    for position, i in enumerate(bounded):
        for j in bounded[position + 1:]:
            if np.linalg.matrix_rank(np.vstack([problem.C[i], problem.C[j]])) < 2:
                continue
            k = next(row for row in range(problem.C.shape[0]) if row not in (i, j))
            C, lower, upper = problem.C.copy(), problem.lower.copy(), problem.upper.copy()
            C[k] = -(C[i] + C[j])
            lower[k] = -1e20
            upper[k] = -(float(upper[i]) + float(upper[j])) - 1.0
            corrupted = replace(problem, H=problem.H.copy(), g=problem.g.copy(), A=problem.A.copy(),
                                b=problem.b.copy(), C=C, lower=lower, upper=upper)
            if check_problem(corrupted, 0.0) is None:
                return corrupted
    raise FaultInjectionError("kind", "infeasible_combination",
                              "a problem with two non-parallel bounded rows whose sum is parallel to no row")


class FaultInjectingSolver:
    """Drop-in for ProxQpSolver (same ``solve`` / ``reset`` / ``settings``) that corrupts the
    problems of the solve calls inside ``window`` and records every status it returned."""

    def __init__(self, inner: ProxQpSolver, window: FaultWindow) -> None:
        self.inner = inner
        self.window = window
        self.calls = 0
        self.statuses: list[str] = []

    @property
    def settings(self):
        """The wrapped solver's settings."""
        return self.inner.settings

    def reset(self) -> None:
        """Forget the wrapped solver's warm start (the call counter keeps running)."""
        self.inner.reset()

    def solve(self, problem: QpProblem) -> QpSolution:
        """The real adapter's answer to ``problem``, corrupted first when this call is in the window."""
        faulted = self.window.covers(self.calls)
        self.calls += 1
        solution = self.inner.solve(corrupt(problem, self.window.kind) if faulted else problem)
        self.statuses.append(solution.status)
        return solution


def inject_solver(controller, solver) -> None:
    """Make ``controller`` (a WalkingController) solve with ``solver`` from its next tick.

    WalkingController builds its own ProxQpSolver and has no public solver argument yet (its file
    is being changed by the gait work), so the test hook replaces that one attribute."""
    controller._solver = solver
