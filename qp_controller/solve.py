"""solve_qp: the one adapter that owns ProxSuite (warm start, status translation, timings, caps).

ProxSuite's statuses are translated here, once, into the strings of ControllerDiagnostics:
"solved", "max_iterations", "primal_infeasible", "dual_infeasible", "not_run", and two of ours:
"not_finite" (x has NaN/inf, or the problem itself is not finite) and
"solver_error" (ProxSuite raised). A solution is ``found`` only when the status is "solved" and x
is finite; otherwise x is all zeros (never NaN) and the caller sends its safe command.

Work per solve is bounded by iteration caps, not by the wall clock, so that the solution is a
deterministic function of the problem sequence: ProxQP's outer loop is capped at
``max_iterations`` and each inner (semi-smooth Newton) loop at ``max_inner_iterations``, so
``QpSolution.iterations`` (ProxQP's total inner count) is at most
max_iterations * (max_inner_iterations + 1) per attempt. The outer cap alone did not bound the
work: after a fall ProxQP ran 1e3-1e5 inner iterations with max_iter = 100.
The wall-clock time is measured and reported (``solve_time_s``, ``over_time_budget``) but never
changes the answer.
"""

import math
import time
from dataclasses import dataclass

import numpy as np
import proxsuite

from qp_controller.problem import QpProblem

_OUTPUT = proxsuite.proxqp.QPSolverOutput
_STATUS = {
    _OUTPUT.PROXQP_SOLVED: "solved",
    _OUTPUT.PROXQP_MAX_ITER_REACHED: "max_iterations",
    _OUTPUT.PROXQP_PRIMAL_INFEASIBLE: "primal_infeasible",
    _OUTPUT.PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE: "primal_infeasible",
    _OUTPUT.PROXQP_DUAL_INFEASIBLE: "dual_infeasible",
    _OUTPUT.PROXQP_NOT_RUN: "not_run",
}
#: Statuses after which a warm-started solve is retried once from a cold start: a warm start
#: from another contact phase can make ProxQP's infeasibility test fire after 2-4 iterations on a
#: feasible problem (seen on ~1 % of walking ticks); a capped-out solve is not retried, so a
#: failing tick costs at most one capped attempt plus, for infeasibility, one more.
_RETRY_COLD = frozenset({"primal_infeasible", "dual_infeasible"})


def translate_status(status: object) -> str:
    """ProxSuite's QPSolverOutput as one of this module's status strings ("not_run" if unknown)."""
    return _STATUS.get(status, "not_run")


@dataclass(frozen=True)
class SolverSettings:
    """eps_abs / eps_rel: ProxQP's KKT tolerances [-]; eps_primal_infeasibility: ProxQP's
    eps_primal_inf [-], lowered from its default 1e-4 because with 1e-4 a warm start wrongly
    reported "primal infeasible" on ~1 % of walking ticks (26 of 2856 on flat10), each then
    re-solved cold for ~0.5 ms; with 1e-6 none did, a truly infeasible QP is still reported
    within a few iterations, and solutions moved by at most 3.5e-4 (solver-tolerance level, all
    within eps_abs). max_iterations caps ProxQP's outer loop and
    max_inner_iterations each inner loop (module docstring); wall_clock_guard_s: a solve slower than
    this is flagged ``over_time_budget`` in the solution (reported, never rejected) [s].

    The caps (15, 20) were chosen on a recorded flat10 run (2856 QPs): with them every tick that
    ProxQP solves uncapped (100, 50) is still solved, with the same x to 1.4e-10, and a failing
    solve stops after at most 15 * 21 = 315 inner iterations instead of thousands.
    """

    eps_abs: float = 1e-6
    eps_rel: float = 0.0
    eps_primal_infeasibility: float = 1e-6
    max_iterations: int = 15
    max_inner_iterations: int = 20
    wall_clock_guard_s: float = 1e-3

    @property
    def max_total_iterations(self) -> int:
        """Upper bound on ProxQP's reported inner iteration count for one attempt."""
        return self.max_iterations * (self.max_inner_iterations + 1)


@dataclass(frozen=True)
class QpSolution:
    """found: usable solution; status: translated ProxSuite status (module docstring);
    x: decision vector (zeros when not found, never NaN); iterations: ProxQP inner iterations of
    all attempts; solve_time_s: wall clock of the whole adapter call [s]; cold_retry: a warm
    attempt failed and the solve was redone from a cold start; over_time_budget: solve_time_s
    exceeded SolverSettings.wall_clock_guard_s (informational); detail: ProxSuite's message for
    "solver_error", else empty."""

    found: bool
    status: str
    x: np.ndarray
    iterations: int
    solve_time_s: float
    cold_retry: bool = False
    over_time_budget: bool = False
    detail: str = ""


class ProxQpSolver:
    """A dense ProxQP instance reused across ticks so each solve warm-starts from the last one.

    The problem shape is fixed per robot, so after the first tick the instance is updated in place
    (``QP.update``, which reuses the first tick's preconditioner) instead of being re-initialised.
    The constant inequality matrix C is passed only when it is a different array from last time.
    """

    def __init__(self, settings: SolverSettings = SolverSettings()) -> None:
        self._settings = settings
        self._qp: proxsuite.proxqp.dense.QP | None = None
        self._shape: tuple[int, int, int] | None = None
        self._last_C: np.ndarray | None = None

    @property
    def settings(self) -> SolverSettings:
        """The settings this solver was built with."""
        return self._settings

    def _configure(self, problem: QpProblem) -> None:
        n, n_eq, n_in = problem.H.shape[0], problem.A.shape[0], problem.C.shape[0]
        qp = proxsuite.proxqp.dense.QP(n, n_eq, n_in)
        qp.settings.eps_abs = self._settings.eps_abs
        qp.settings.eps_rel = self._settings.eps_rel
        qp.settings.eps_primal_inf = self._settings.eps_primal_infeasibility
        qp.settings.max_iter = self._settings.max_iterations
        qp.settings.max_iter_in = self._settings.max_inner_iterations
        qp.settings.verbose = False
        # Set before init: ProxSuite 0.8.0 segfaulted when initial_guess was changed after init.
        qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        qp.init(problem.H, problem.g, problem.A, problem.b, problem.C, problem.l, problem.u)
        self._qp = qp
        self._shape = (n, n_eq, n_in)
        self._last_C = problem.C

    def reset(self) -> None:
        """Forget the warm start (call after a failure or a fall)."""
        self._qp = None
        self._shape = None
        self._last_C = None

    def solve(self, problem: QpProblem) -> QpSolution:
        """Solve ``problem``; see solve_qp."""
        start = time.perf_counter()
        n = problem.H.shape[0]
        try:
            status, iterations, retried = self._attempt(problem)
        except (RuntimeError, ValueError) as error:
            # ProxSuite reports bad dimensions or an internal failure by raising; our callers get
            # a status, never a ProxSuite exception.
            self.reset()
            lines = [line for line in str(error).splitlines() if line.strip()]
            return self._failed("solver_error", n, 0, start, False, " ".join(lines[-2:]))
        x = np.array(self._qp.results.x)
        # ProxQP ignores a NaN bound and reports "solved", so the bounds are checked here too
        # (one sum: NaN anywhere in l or u makes it NaN; the ±1e20 "unbounded" entries do not).
        if status == "solved" and (not np.isfinite(x).all() or math.isnan(problem.l.sum() + problem.u.sum())):
            status = "not_finite"
        if status != "solved":
            # Checked only on the failure path (it costs ~10 µs): a NaN/inf problem makes ProxQP
            # run to its caps and return NaN, which is reported as "not_finite".
            if not _is_finite(problem):
                status = "not_finite"
            self.reset()
            return self._failed(status, n, iterations, start, retried)
        elapsed = time.perf_counter() - start
        return QpSolution(
            found=True,
            status=status,
            x=x,
            iterations=iterations,
            solve_time_s=elapsed,
            cold_retry=retried,
            over_time_budget=elapsed > self._settings.wall_clock_guard_s,
        )

    def _attempt(self, problem: QpProblem) -> tuple[str, int, bool]:
        shape = (problem.H.shape[0], problem.A.shape[0], problem.C.shape[0])
        warm = self._qp is not None and self._shape == shape
        if warm:
            C = None if problem.C is self._last_C else problem.C
            self._qp.update(problem.H, problem.g, problem.A, problem.b, C, problem.l, problem.u)
            self._last_C = problem.C
        else:
            self._configure(problem)
        self._qp.solve()
        status = translate_status(self._qp.results.info.status)
        iterations = int(self._qp.results.info.iter)
        if warm and status in _RETRY_COLD:
            self._configure(problem)
            self._qp.solve()
            status = translate_status(self._qp.results.info.status)
            iterations += int(self._qp.results.info.iter)
            return status, iterations, True
        return status, iterations, False

    def _failed(
        self, status: str, n: int, iterations: int, start: float, retried: bool, detail: str = ""
    ) -> QpSolution:
        elapsed = time.perf_counter() - start
        return QpSolution(
            found=False,
            status=status,
            x=np.zeros(n),
            iterations=iterations,
            solve_time_s=elapsed,
            cold_retry=retried,
            over_time_budget=elapsed > self._settings.wall_clock_guard_s,
            detail=detail,
        )


def _is_finite(problem: QpProblem) -> bool:
    # ±1e20 stands for "unbounded" in l and u, so only NaN is rejected there (and ±inf elsewhere).
    return bool(
        np.isfinite(problem.H).all()
        and np.isfinite(problem.g).all()
        and np.isfinite(problem.A).all()
        and np.isfinite(problem.b).all()
        and np.isfinite(problem.C).all()
        and not np.isnan(problem.l).any()
        and not np.isnan(problem.u).any()
    )


def solve_qp(problem: QpProblem, solver: ProxQpSolver) -> QpSolution:
    """Solve eq. (15) with ProxQP, warm-started from ``solver``'s previous result.

    Returns a QpSolution whose x is finite; ``found`` is False (and x zeros) when ProxQP did not
    solve the problem within the iteration caps, the problem or the result is not finite, or
    ProxSuite raised. Never raises a ProxSuite exception.
    """
    return solver.solve(problem)
