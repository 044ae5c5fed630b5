"""solve_qp: the one adapter that owns ProxSuite (warm start, status translation, timings, caps).

ProxSuite's statuses are translated here, once, into the strings of ControllerDiagnostics.
A solution is ``found`` only when the status is "solved", the vector is finite, and the solve
stayed within the wall-clock guard.
"""

import time
from dataclasses import dataclass

import numpy as np
import proxsuite

from qp_controller.problem import QpProblem

_STATUS = {
    proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED: "solved",
    proxsuite.proxqp.QPSolverOutput.PROXQP_MAX_ITER_REACHED: "max_iterations",
    proxsuite.proxqp.QPSolverOutput.PROXQP_PRIMAL_INFEASIBLE: "primal_infeasible",
    proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE: "primal_infeasible",
    proxsuite.proxqp.QPSolverOutput.PROXQP_DUAL_INFEASIBLE: "dual_infeasible",
    proxsuite.proxqp.QPSolverOutput.PROXQP_NOT_RUN: "not_run",
}


@dataclass(frozen=True)
class SolverSettings:
    """eps_abs: absolute KKT tolerance [-]; max_iterations caps ProxQP's outer loop and
    max_inner_iterations its inner loop (both are needed: the outer cap alone let ProxQP run
    1e4-1e5 iterations after a fall); wall_clock_guard_s: a solve slower than this is rejected [s]."""

    eps_abs: float = 1e-6
    eps_rel: float = 0.0
    max_iterations: int = 100
    max_inner_iterations: int = 50
    wall_clock_guard_s: float = 5e-3


@dataclass(frozen=True)
class QpSolution:
    """found: usable solution; status: translated ProxSuite status (or "too_slow", "not_finite");
    x: decision vector (zeros when not found, never NaN); solve_time_s: wall clock of the solve [s]."""

    found: bool
    status: str
    x: np.ndarray
    iterations: int
    solve_time_s: float


class ProxQpSolver:
    """A dense ProxQP instance reused across ticks so each solve warm-starts from the last one."""

    def __init__(self, settings: SolverSettings = SolverSettings()) -> None:
        self._settings = settings
        self._qp: proxsuite.proxqp.dense.QP | None = None
        self._shape: tuple[int, int, int] | None = None

    def _configure(self, problem: QpProblem) -> None:
        n, n_eq, n_in = problem.H.shape[0], problem.A.shape[0], problem.C.shape[0]
        qp = proxsuite.proxqp.dense.QP(n, n_eq, n_in)
        qp.settings.eps_abs = self._settings.eps_abs
        qp.settings.eps_rel = self._settings.eps_rel
        qp.settings.max_iter = self._settings.max_iterations
        qp.settings.max_iter_in = self._settings.max_inner_iterations
        qp.settings.verbose = False
        qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        qp.init(problem.H, problem.g, problem.A, problem.b, problem.C, problem.l, problem.u)
        self._qp = qp
        self._shape = (n, n_eq, n_in)

    def reset(self) -> None:
        """Forget the warm start (call after a failure or a fall)."""
        self._qp = None
        self._shape = None

    def solve(self, problem: QpProblem) -> QpSolution:
        """Solve ``problem``; see solve_qp."""
        start = time.perf_counter()
        shape = (problem.H.shape[0], problem.A.shape[0], problem.C.shape[0])
        if self._qp is None or self._shape != shape:
            self._configure(problem)
        else:
            self._qp.update(problem.H, problem.g, problem.A, problem.b, problem.C, problem.l, problem.u)
        self._qp.solve()
        status = _STATUS.get(self._qp.results.info.status, "not_run")
        if status != "solved":
            # A warm start from a different contact phase can mislead ProxQP's infeasibility
            # detection; retry once from a cold start before declaring failure.
            self._configure(problem)
            self._qp.solve()
            status = _STATUS.get(self._qp.results.info.status, "not_run")
        elapsed = time.perf_counter() - start
        result = self._qp.results
        x = np.array(result.x)
        iterations = int(result.info.iter)
        if status == "solved" and not np.all(np.isfinite(x)):
            status = "not_finite"
        if status == "solved" and elapsed > self._settings.wall_clock_guard_s:
            status = "too_slow"
        found = status == "solved"
        if not found:
            x = np.zeros(problem.H.shape[0])
            self.reset()
        return QpSolution(found=found, status=status, x=x, iterations=iterations, solve_time_s=elapsed)


def solve_qp(problem: QpProblem, solver: ProxQpSolver) -> QpSolution:
    """Solve eq. (15) with ProxQP, warm-started from ``solver``'s previous result."""
    return solver.solve(problem)
