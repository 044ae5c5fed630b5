"""``python -m bench.qp_solve_bound_bench``: what a QP fault costs the adapter, and what the caps cost a walk.

Three measurements (docs/faults_control.md, "QP faults"):

1. Normal solves: flat10, stairs4 and turns30 walked closed loop (real PyBullet DIRECT) with each solver
   setting under test installed in the controller; per scenario the fall verdict, the safe-command
   ticks after the stop state (must be 0), the solver statuses, and the distribution of ProxQP's
   outer and inner iteration counts per solve.
2. Faulted solves: QPs recorded on the flat10 walk (every 100th solve call from 1000 to 3000) are
   corrupted with each bench.fault_injection kind and solved by a solver warm-started on the
   clean QP (as in the walk), then once more (cold: a failure drops the warm start); per setting and
   kind the statuses, and the median and maximum over all these calls of the inner iterations and
   of the time, wall clock and this thread's CPU time (time.thread_time; the machine is shared,
   so CPU time is the number to compare).
3. The pre-check's cost per tick (check_problem on the clean recorded QPs, row families cached as in
   the adapter), and on the corrupted ones.

Settings compared: "former" = the walking controller's settings before this change (300 outer x 20
inner, no pre-check), "controller" = ControllerConfig().solver as it is now, "adapter" =
SolverSettings() (the recommended caps); the faulted solves also with "adapter, no pre-check" (the
cost of a fault the pre-check cannot see, at its worst: crossed bounds on every row). Prints a
summary; --json prints everything as one object.
"""

import argparse
import json
import statistics
import sys
import time
from collections import Counter
from dataclasses import replace

import numpy as np

from bench.disturbed_walk import run_disturbed
from bench.fault_injection import FAULT_KINDS, corrupt
from ltl_locomotion.walk import build_scenario
from qp_controller.solve import ProxQpSolver, SolverSettings, check_problem, row_families
from qp_controller.walking_controller import ControllerConfig

SCENARIOS = ("flat10", "stairs4", "turns30")
SAMPLE_CALLS = range(1000, 3001, 100)
PRECHECK_REPEATS = 2000  # per clean QP; a tenth of it per corrupted one (the slow paths)


def settings_under_test() -> dict[str, SolverSettings]:
    """The solver settings this benchmark compares (module docstring)."""
    no_guard = float("inf")
    return {
        "former": SolverSettings(max_iterations=300, max_inner_iterations=20, wall_clock_guard_s=no_guard,
                                 precheck=False),
        "controller": ControllerConfig().solver,
        "adapter": SolverSettings(wall_clock_guard_s=no_guard),
    }


class _Recorder:
    """Solver stand-in: a fresh ProxQpSolver with the settings under test; records every solution
    and, at SAMPLE_CALLS, the problem."""

    def __init__(self, settings: SolverSettings, keep_problems: bool) -> None:
        self.inner = ProxQpSolver(settings)
        self.keep_problems = keep_problems
        self.solutions = []
        self.problems = {}

    @property
    def settings(self) -> SolverSettings:
        """The settings under test."""
        return self.inner.settings

    def reset(self) -> None:
        """Forget the warm start."""
        self.inner.reset()

    def solve(self, problem):
        """Solve with the settings under test and record the solution."""
        call = len(self.solutions)
        if self.keep_problems and call in SAMPLE_CALLS:
            self.problems[call] = problem
        solution = self.inner.solve(problem)
        self.solutions.append(solution)
        return solution


def _distribution(values: list[int]) -> dict:
    array = np.asarray(values)
    return {"p50": float(np.percentile(array, 50)), "p99": float(np.percentile(array, 99)),
            "p99.9": float(np.percentile(array, 99.9)), "max": int(array.max()),
            "histogram": {int(k): int(v) for k, v in sorted(Counter(array.tolist()).items())}}


def walk(scenario: str, settings: SolverSettings, keep_problems: bool = False) -> tuple[dict, dict]:
    """Measurement 1 for one scenario and setting; also returns the sampled problems."""
    recorder = _Recorder(settings, keep_problems)
    result = run_disturbed(scenario=build_scenario(scenario), solver_wrapper=lambda inner: recorder)
    solved = [s for s in recorder.solutions if s.status == "solved"]
    summary = {
        "scenario": scenario, "fell": result.fell, "fall_detail": result.fall_detail,
        "steps_completed": result.steps_completed, "safe_ticks_walking": result.safe_ticks_walking,
        "statuses": dict(Counter(s.status for s in recorder.solutions)),
        "cold_retries": sum(s.cold_retry for s in recorder.solutions),
        "outer_iterations": _distribution([s.outer_iterations for s in solved]),
        "inner_iterations": _distribution([s.iterations for s in solved]),
    }
    return summary, recorder.problems


def _timed_solve(solver: ProxQpSolver, problem) -> tuple:
    cpu = time.thread_time()
    solution = solver.solve(problem)
    return solution, time.thread_time() - cpu


def faulted_solves(problems: dict, settings: dict[str, SolverSettings]) -> list[dict]:
    """Measurement 2: per setting and fault kind, statuses, iterations and times of the warm and the cold calls."""
    rows = []
    for label, setting in settings.items():
        for kind in FAULT_KINDS:
            statuses, iterations, wall, cpu = Counter(), [], [], []
            for problem in problems.values():
                bad = corrupt(problem, kind)
                solver = ProxQpSolver(setting)
                solver.solve(problem)
                for _ in range(2):  # warm (from the clean QP), then cold (the failure dropped the warm start)
                    solution, cpu_s = _timed_solve(solver, bad)
                    statuses[solution.status] += 1
                    iterations.append(solution.iterations)
                    wall.append(solution.solve_time_s)
                    cpu.append(cpu_s)
            rows.append({"settings": label, "kind": kind, "statuses": dict(statuses),
                         "max_inner_iterations": max(iterations),
                         "median_inner_iterations": statistics.median(iterations),
                         "max_cpu_ms": 1e3 * max(cpu), "median_cpu_ms": 1e3 * statistics.median(cpu),
                         "max_wall_ms": 1e3 * max(wall), "median_wall_ms": 1e3 * statistics.median(wall)})
    return rows


def precheck_cost(problems: dict, tolerance: float) -> dict:
    """Measurement 3: median CPU time of check_problem per call [µs]."""
    def per_call(problem, families, repeats: int) -> float:
        start = time.thread_time()
        for _ in range(repeats):
            check_problem(problem, tolerance, families)
        return 1e6 * (time.thread_time() - start) / repeats

    clean = [per_call(p, row_families(p.C), PRECHECK_REPEATS) for p in problems.values()]
    cost = {"clean_us": statistics.median(clean)}
    for kind in FAULT_KINDS:
        bad = [corrupt(p, kind) for p in problems.values()]
        cost[f"{kind}_us"] = statistics.median(per_call(b, row_families(b.C), PRECHECK_REPEATS // 10) for b in bad)
        cost[f"{kind}_with_row_families_us"] = statistics.median(per_call(b, None, PRECHECK_REPEATS // 10) for b in bad)
    return cost


def main(argv: list[str] | None = None) -> int:
    """Console entry point; returns 0 when no walk fell or sent a safe command, else 1."""
    parser = argparse.ArgumentParser(prog="qp_solve_bound_bench", description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    settings = settings_under_test()
    walks, problems = [], {}
    for label, setting in settings.items():
        for scenario in SCENARIOS:
            summary, sampled = walk(scenario, replace(setting),
                                    keep_problems=(label == "adapter" and scenario == "flat10"))
            summary["settings"] = label
            walks.append(summary)
            problems.update(sampled)
            print(f"{label:10s} {scenario:8s} fell {summary['fell']} safe ticks {summary['safe_ticks_walking']} "
                  f"statuses {summary['statuses']} cold retries {summary['cold_retries']} | outer iterations "
                  f"p50 {summary['outer_iterations']['p50']:.0f} p99 {summary['outer_iterations']['p99']:.0f} "
                  f"max {summary['outer_iterations']['max']} {summary['outer_iterations']['histogram']} | inner "
                  f"p50 {summary['inner_iterations']['p50']:.0f} p99 {summary['inner_iterations']['p99']:.0f} "
                  f"max {summary['inner_iterations']['max']}", flush=True)
    # The adapter's caps without the pre-check: what a fault it cannot see costs at most.
    faults = faulted_solves(problems, {**settings, "adapter, no pre-check": replace(settings["adapter"],
                                                                                    precheck=False)})
    for row in faults:
        print(f"{row['settings']:21s} {row['kind']:22s} {row['statuses']} inner iterations max "
              f"{row['max_inner_iterations']} | CPU median {row['median_cpu_ms']:.3f} ms max "
              f"{row['max_cpu_ms']:.3f} ms | wall max {row['max_wall_ms']:.3f} ms", flush=True)
    cost = precheck_cost(problems, settings["adapter"].eps_abs)
    print("pre-check CPU per call [µs]: " + ", ".join(f"{k} {v:.1f}" for k, v in cost.items()))
    ok = all(not w["fell"] and w["safe_ticks_walking"] == 0 for w in walks)
    if args.json:
        print(json.dumps({"walks": walks, "faulted_solves": faults, "precheck_cost_us": cost,
                          "sampled_calls": sorted(problems), "wall_time_s": time.perf_counter() - started}))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
