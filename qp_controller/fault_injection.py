"""Test support: a solver wrapper that makes the real ProxSuite adapter fail on purpose (issue 7).

``FaultInjectingSolver`` wraps a ProxQpSolver and, for the solve calls in a window, hands the
*real* adapter a corrupted problem so that the failure comes out of ProxSuite and the adapter as it
would in the field:

- "nan": H and g filled with NaN; ProxQP returns a NaN x, the adapter reports "not_finite".
- "infeasible": contradictory bounds (two copies of one inequality row, l_2 > u_1); measured: ProxQP
  0.8.0 does not flag this as primal infeasible with our settings (eps_primal_inf 1e-6, also 1e-4 and
  1e-3 tried) but runs to its iteration cap, so the adapter reports "max_iterations".

Outside the window the problem is passed through untouched. The controller must then send its
documented safe command (never NaN), report the status, and go back to the QP when it is
feasible again. Nothing here is used by the controller in normal operation.
"""

from dataclasses import dataclass, replace

import numpy as np

from qp_controller.exceptions import QpControllerError
from qp_controller.problem import QpProblem
from qp_controller.solve import ProxQpSolver, QpSolution

FAULT_KINDS = ("nan", "infeasible")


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
                       A=problem.A.copy(), b=problem.b.copy(), C=problem.C.copy(), l=problem.l.copy(), u=problem.u.copy())
    if kind == "infeasible":
        # Contradictory bounds: the second inequality row becomes a copy of the first whose lower
        # bound lies above the first row's upper bound, so no x satisfies both.
        C, lower, upper = problem.C.copy(), problem.l.copy(), problem.u.copy()
        C[1] = C[0]
        lower[1] = min(float(upper[0]), 1e3) + 1.0
        upper[1] = 1e20
        return replace(problem, H=problem.H.copy(), g=problem.g.copy(), A=problem.A.copy(), b=problem.b.copy(),
                       C=C, l=lower, u=upper)
    raise FaultInjectionError("kind", kind, f"kind in {FAULT_KINDS}")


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
