"""solve_qp: the one adapter that owns ProxSuite (pre-check, warm start, status translation, timings, caps).

ProxSuite's statuses are translated here, once, into the strings of ControllerDiagnostics:
"solved", "max_iterations", "primal_infeasible", "dual_infeasible", "not_run", and four of ours:
"not_finite_problem" and "infeasible_bounds" (the pre-check below proved the problem unusable;
ProxQP was not called), "not_finite" (ProxQP returned a NaN/inf x) and "solver_error" (ProxSuite
raised). A solution is ``found`` only when the status is "solved" and x is finite; otherwise x is
all zeros (never NaN), ``detail`` says why, and the caller sends its safe command.

Pre-check (``check_problem``, a few µs per tick): before ProxQP is called the problem is rejected
when H, g, A, b or C holds a non-finite entry or l/u a NaN ("not_finite_problem"), or when its
bounds alone prove it infeasible ("infeasible_bounds"): an inequality row with
l_i > u_i + 2 eps_abs, an all-zero row whose bounds exclude 0, or two parallel rows of C
(C_j = k C_i) whose bound intervals do not meet. Such problems are not left to ProxQP because
ProxQP 0.8.0 rarely proves them infeasible: it ran to its iteration cap on them whatever
eps_primal_inf, primal_infeasibility_solving or the initial guess (docs/faults_control.md,
"QP faults"), which at the walking controller's former cap of 300 outer iterations took 5-10 ms
for one contradictory pair and 0.2 s for crossed bounds on every row. Parallel rows are found
once per C array (the builder shares one C across ticks) and cached by identity.

Work per solve is bounded by iteration caps, not by the wall clock, so that the solution is a
deterministic function of the problem sequence (ProxQP 0.8.0 has no time limit either):
ProxQP's outer loop is capped at ``max_iterations`` and each inner (semi-smooth Newton) loop at
``max_inner_iterations``, so ``QpSolution.iterations`` (ProxQP's total inner count) is at most
max_iterations * (max_inner_iterations + 1) per attempt. The caps bound what the pre-check cannot
see (an infeasible combination of several rows); their sizing is in SolverSettings.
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
#: feasible problem, or run it to the iteration cap at a lift-off (docs/faults_control.md,
#: "Solver settings"); a failing tick costs at most two capped attempts.
_RETRY_COLD = frozenset({"primal_infeasible", "dual_infeasible", "max_iterations"})
#: The pre-check's statuses (module docstring): ProxQP was not called.
PRECHECK_STATUSES = ("not_finite_problem", "infeasible_bounds")


def translate_status(status: object) -> str:
    """ProxSuite's QPSolverOutput as one of this module's status strings ("not_run" if unknown)."""
    return _STATUS.get(status, "not_run")


@dataclass(frozen=True)
class SolverSettings:
    """eps_abs / eps_rel: ProxQP's KKT tolerances [-]; eps_primal_infeasibility: ProxQP's
    eps_primal_inf [-], below its default 1e-4, at which warm starts wrongly report "primal
    infeasible" on some walking ticks. max_iterations caps ProxQP's outer loop and
    max_inner_iterations each inner loop (module docstring), sized with a margin over the most
    iterations a walk's QP needs; wall_clock_guard_s: a solve slower than this is flagged
    ``over_time_budget`` in the solution (reported, never rejected) [s]; precheck: run
    check_problem before ProxQP (False only to measure what ProxQP does on its own). The
    measurements behind these values: docs/faults_control.md, "Solver settings".
    """

    eps_abs: float = 1e-6
    eps_rel: float = 0.0
    eps_primal_infeasibility: float = 1e-6
    max_iterations: int = 25
    max_inner_iterations: int = 10
    wall_clock_guard_s: float = 1e-3
    precheck: bool = True

    @property
    def max_total_iterations(self) -> int:
        """Upper bound on ProxQP's reported inner iteration count for one attempt."""
        return self.max_iterations * (self.max_inner_iterations + 1)


@dataclass(frozen=True)
class QpSolution:
    """found: usable solution; status: translated ProxSuite status or the pre-check's (module
    docstring); x: decision vector (zeros when not found, never NaN); iterations: ProxQP inner
    iterations of all attempts (0 when the pre-check rejected the problem); outer_iterations:
    ProxQP's outer iterations of the last attempt (0 when ProxQP was not called); solve_time_s: wall
    clock of the whole adapter call [s]; cold_retry: a warm attempt failed and the solve was redone
    from a cold start; over_time_budget: solve_time_s exceeded SolverSettings.wall_clock_guard_s
    (informational); detail: what the pre-check found, or ProxSuite's message for "solver_error",
    else empty."""

    found: bool
    status: str
    x: np.ndarray
    iterations: int
    solve_time_s: float
    cold_retry: bool = False
    over_time_budget: bool = False
    detail: str = ""
    outer_iterations: int = 0


@dataclass(frozen=True)
class ProblemCheck:
    """Why check_problem rejected a problem: status is one of PRECHECK_STATUSES; detail names the
    entry or rows, the values and the rule they break."""

    status: str
    detail: str


@dataclass(frozen=True)
class RowFamilies:
    """The rows of one inequality matrix C sorted by direction, for the parallel-row test.

    matrix: the C analysed (compared by identity); finite: every entry of C is finite;
    scale: per row 1 / (its entry of largest magnitude), signed, so that ``scale[i] * C[i]`` has
    +1 at that entry and rows C_j = k C_i (k != 0) become bitwise equal up to rounding; 0 for
    all-zero rows; zero_rows: indices of all-zero rows; order / starts: the rows of the families
    with two or more members, grouped (``order[starts[f]:starts[f+1]]`` is family f), for
    ``np.maximum.reduceat``. Rows that are parallel only up to rounding fall in different
    families, so a family is always exactly parallel; a missed pair is left to ProxQP and the cap.
    """

    matrix: np.ndarray
    finite: bool
    scale: np.ndarray
    zero_rows: np.ndarray
    order: np.ndarray
    starts: np.ndarray


def row_families(C: np.ndarray) -> RowFamilies:
    """Group the rows of ``C`` that are exact multiples of one another (see RowFamilies)."""
    finite = bool(np.isfinite(C).all())
    n_rows = C.shape[0]
    if n_rows == 0 or not finite:
        empty = np.zeros(0, dtype=np.intp)
        return RowFamilies(C, finite, np.zeros(n_rows), empty, empty, empty)
    pivot = C[np.arange(n_rows), np.abs(C).argmax(axis=1)]
    nonzero = pivot != 0.0
    scale = np.zeros(n_rows)
    scale[nonzero] = 1.0 / pivot[nonzero]
    normalised = C * scale[:, None] + 0.0  # + 0.0 turns -0.0 into 0.0, so the bytes compare equal
    members: dict[bytes, list[int]] = {}
    for row in np.flatnonzero(nonzero):
        members.setdefault(normalised[row].tobytes(), []).append(int(row))
    families = [rows for rows in members.values() if len(rows) > 1]
    order = np.array([row for rows in families for row in rows], dtype=np.intp)
    sizes = [len(rows) for rows in families]
    starts = np.concatenate(([0], np.cumsum(sizes)[:-1])).astype(np.intp) if families else np.zeros(0, dtype=np.intp)
    return RowFamilies(C, finite, scale, np.flatnonzero(~nonzero), order, starts)


def check_problem(problem: QpProblem, tolerance: float, families: RowFamilies | None = None) -> ProblemCheck | None:
    """None when nothing cheap proves ``problem`` unusable, else why (module docstring).

    tolerance: ProxQP's eps_abs; a row counts as infeasible only when no x meets it to that
    tolerance (bounds crossing by more than 2 * tolerance). families: row_families(problem.C),
    computed here when None or for another C. Per tick, with C unchanged, this is a few sums
    and one vector comparison; the slow paths below run only on a problem already found bad.
    """
    H, g, A, b, C, lower, upper = problem.H, problem.g, problem.A, problem.b, problem.C, problem.lower, problem.upper
    if not lower.shape == upper.shape == (C.shape[0],):
        return None  # wrong sizes: ProxSuite's own message ("solver_error") says which
    if families is None or families.matrix is not C:
        families = row_families(C)
    # Sums: NaN or inf anywhere makes them non-finite (a finite overflow is re-checked exactly).
    if not (families.finite and math.isfinite(H.sum() + g.sum()) and math.isfinite(A.sum() + b.sum())):
        found = _non_finite_entry(problem)
        if found is not None:
            return ProblemCheck("not_finite_problem", found)
    two_tol = 2.0 * tolerance
    # One reduction: NaN in l or u propagates through max, and l = u = ±inf gives NaN too.
    if not (lower - upper).max(initial=-math.inf) <= two_tol:
        return _bad_bounds(lower, upper, two_tol)
    if families.zero_rows.size:
        zero = families.zero_rows
        bad = zero[(lower[zero] > tolerance) | (upper[zero] < -tolerance)]
        if bad.size:
            row = int(bad[0])
            return ProblemCheck(
                "infeasible_bounds",
                f"inequality row {row} of C is all zero (C x = 0 for every x) but its bounds exclude 0: "
                f"l = {float(lower[row]):g} <= 0 <= u = {float(upper[row]):g} is false (tolerance {tolerance:g}); "
                f"{bad.size} such row(s); fix the bounds or drop the row",
            )
    if families.order.size:
        return _parallel_rows(families, lower, upper, tolerance)
    return None


def _non_finite_entry(problem: QpProblem) -> str | None:
    counts = []
    first = None
    for name, attribute in (("H", "H"), ("g", "g"), ("A", "A"), ("b", "b"), ("C", "C"), ("l", "lower"), ("u", "upper")):
        array = getattr(problem, attribute)
        bad = np.isnan(array) if name in ("l", "u") else ~np.isfinite(array)
        if bad.any():
            counts.append(f"{int(bad.sum())} in {name}")
            if first is None:
                index = np.unravel_index(int(np.flatnonzero(bad)[0]), array.shape)
                where = ", ".join(str(int(i)) for i in index)
                first = f"{name}[{where}] = {float(array[index])}"
    if first is None:
        return None
    return (
        f"{first}: H, g, A, b and C must be finite and l, u must not be NaN (±1e20 stands for unbounded); "
        f"non-finite entries: {', '.join(counts)}; check the state and model terms the QP was built from"
    )


def _bad_bounds(lower: np.ndarray, upper: np.ndarray, two_tol: float) -> ProblemCheck:
    nan = np.isnan(lower) | np.isnan(upper)
    if nan.any():
        row = int(np.flatnonzero(nan)[0])
        return ProblemCheck(
            "not_finite_problem",
            f"inequality row {row}: l = {float(lower[row])}, u = {float(upper[row])}: l and u must not be NaN "
            f"(±1e20 stands for unbounded); {int(nan.sum())} such row(s); "
            "check the state and model terms the QP was built from",
        )
    with np.errstate(invalid="ignore"):
        crossed = ~(lower - upper <= two_tol)
    row = int(np.flatnonzero(crossed)[0])
    return ProblemCheck(
        "infeasible_bounds",
        f"inequality row {row}: l = {float(lower[row]):g} > u = {float(upper[row]):g} + {two_tol:g}: no x satisfies "
        f"l <= C x <= u to the solver tolerance; {int(crossed.sum())} such row(s); fix the bounds of that row",
    )


def _parallel_rows(families: RowFamilies, lower: np.ndarray, upper: np.ndarray,
                   tolerance: float) -> ProblemCheck | None:
    # Bounds of scale[i] * C[i] x, widened by the tolerance in the same units (a negative scale flips them).
    scale = families.scale[families.order]
    low, high = lower[families.order], upper[families.order]
    pad = tolerance * np.abs(scale)
    low_n = np.where(scale > 0, low * scale, high * scale) - pad
    high_n = np.where(scale > 0, high * scale, low * scale) + pad
    gaps = np.maximum.reduceat(low_n, families.starts) - np.minimum.reduceat(high_n, families.starts)
    bad = np.flatnonzero(gaps > 0.0)
    if not bad.size:
        return None
    family = int(bad[0])
    start = int(families.starts[family])
    stop = int(families.starts[family + 1]) if family + 1 < families.starts.size else families.order.size
    rows = families.order[start:stop]
    sl = slice(start, stop)
    i = int(rows[int(np.argmin(high_n[sl]))])
    j = int(rows[int(np.argmax(low_n[sl]))])
    ratio = families.scale[i] / families.scale[j]
    return ProblemCheck(
        "infeasible_bounds",
        f"inequality rows {i} and {j} of C are parallel (row {j} = {ratio:.6g} x row {i}) and their bounds do "
        f"not meet: row {i} needs {float(lower[i]):g} <= C[{i}] x <= {float(upper[i]):g}, "
        f"row {j} needs {float(lower[j]):g} <= C[{j}] x <= {float(upper[j]):g} "
        f"(tolerance {tolerance:g}); {bad.size} such family(ies); fix the bounds of one of the rows or drop it",
    )


class ProxQpSolver:
    """A dense ProxQP instance reused across ticks so each solve warm-starts from the last one.

    The problem shape is fixed per robot, so after the first tick the instance is updated in place
    (``QP.update``, which reuses the first tick's preconditioner) instead of being re-initialised.
    The constant inequality matrix C is passed only when it is a different array from last time,
    and its row families (check_problem) are computed once per C array.
    """

    def __init__(self, settings: SolverSettings = SolverSettings()) -> None:
        self._settings = settings
        self._qp: proxsuite.proxqp.dense.QP | None = None
        self._shape: tuple[int, int, int] | None = None
        self._last_C: np.ndarray | None = None
        self._families: RowFamilies | None = None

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
        qp.init(problem.H, problem.g, problem.A, problem.b, problem.C, problem.lower, problem.upper)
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
        if self._settings.precheck:
            if self._families is None or self._families.matrix is not problem.C:
                self._families = row_families(problem.C)
            rejected = check_problem(problem, self._settings.eps_abs, self._families)
            if rejected is not None:
                # Same as any failure: the next solve starts cold.
                self.reset()
                return self._failed(rejected.status, n, 0, start, False, rejected.detail)
        try:
            status, iterations, retried = self._attempt(problem)
            outer = int(self._qp.results.info.iter_ext)
        except (RuntimeError, ValueError) as error:
            # ProxSuite reports bad dimensions or an internal failure by raising; our callers get
            # a status, never a ProxSuite exception.
            self.reset()
            lines = [line for line in str(error).splitlines() if line.strip()]
            return self._failed("solver_error", n, 0, start, False, " ".join(lines[-2:]))
        x = np.array(self._qp.results.x)
        if status == "solved" and not np.isfinite(x).all():
            status = "not_finite"
        if status != "solved":
            # Without the pre-check a NaN problem makes ProxQP run to its caps and return NaN (and
            # ProxQP ignores a NaN bound and reports "solved"): both reported as "not_finite".
            if not self._settings.precheck and not _is_finite(problem):
                status = "not_finite"
            self.reset()
            return self._failed(status, n, iterations, start, retried, outer=outer)
        if not self._settings.precheck and (math.isnan(problem.lower.sum() + problem.upper.sum())):
            self.reset()
            return self._failed("not_finite", n, iterations, start, retried, outer=outer)
        elapsed = time.perf_counter() - start
        return QpSolution(
            found=True,
            status=status,
            x=x,
            iterations=iterations,
            solve_time_s=elapsed,
            cold_retry=retried,
            over_time_budget=elapsed > self._settings.wall_clock_guard_s,
            outer_iterations=outer,
        )

    def _attempt(self, problem: QpProblem) -> tuple[str, int, bool]:
        shape = (problem.H.shape[0], problem.A.shape[0], problem.C.shape[0])
        warm = self._qp is not None and self._shape == shape
        if warm:
            C = None if problem.C is self._last_C else problem.C
            self._qp.update(problem.H, problem.g, problem.A, problem.b, C, problem.lower, problem.upper)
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
        self, status: str, n: int, iterations: int, start: float, retried: bool, detail: str = "", outer: int = 0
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
            outer_iterations=outer,
        )


def _is_finite(problem: QpProblem) -> bool:
    # ±1e20 stands for "unbounded" in l and u, so only NaN is rejected there (and ±inf elsewhere).
    return bool(
        np.isfinite(problem.H).all()
        and np.isfinite(problem.g).all()
        and np.isfinite(problem.A).all()
        and np.isfinite(problem.b).all()
        and np.isfinite(problem.C).all()
        and not np.isnan(problem.lower).any()
        and not np.isnan(problem.upper).any()
    )


def solve_qp(problem: QpProblem, solver: ProxQpSolver) -> QpSolution:
    """Solve eq. (15) with ProxQP, warm-started from ``solver``'s previous result.

    Returns a QpSolution whose x is finite; ``found`` is False (and x zeros) when ProxQP did not
    solve the problem within the iteration caps, the problem or the result is not finite, or
    ProxSuite raised. Never raises a ProxSuite exception.
    """
    return solver.solve(problem)
