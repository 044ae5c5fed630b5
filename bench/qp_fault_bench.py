"""``python -m bench.qp_fault_bench``: longest QP-fault window survived while walking.

Walking flat10, the QP fails (bench.fault_injection: "nan" = NaN problem ->
"not_finite_problem", "infeasible" = contradictory bounds -> "infeasible_bounds", both found by the
adapter's pre-check without calling ProxQP; "crossed_bounds" and "infeasible_combination" -> see
that module) for a window of consecutive 1 ms ticks starting at one of several gait phases
(solve calls 1200..1600, t = 1.21..1.61 s: one whole 0.4 s step); meanwhile the controller sends
its safe command (joint PD to the posture held when the fault began). Per start the window climbs
a ladder until the first fall; a window counts as survived when no fall is detected up to 1.5 s
after it ends and no torque sent was NaN or beyond its limit. Prints per start and kind the longest
window survived and, with --json, a JSON object.
--adapter-caps solves with SolverSettings() (the adapter's iteration caps, no wall-clock guard)
instead of ControllerConfig().solver.
"""

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor

from bench.disturbed_walk import run_disturbed
from bench.fault_injection import FAULT_KINDS, FaultInjectingSolver, FaultWindow
from qp_controller.solve import ProxQpSolver, SolverSettings

WINDOWS_TICKS = (10, 25, 50, 75, 100, 150, 200, 300)
START_CALLS = (1200, 1300, 1400, 1500, 1600)
SURVIVAL_AFTER_S = 1.5


class _Wrap:
    """Picklable solver_wrapper for run_disturbed; settings: solve with these instead of the
    controller's own solver (None: the controller's)."""

    def __init__(self, window: FaultWindow, settings: SolverSettings | None = None) -> None:
        self.window = window
        self.settings = settings

    def __call__(self, inner):
        return FaultInjectingSolver(inner if self.settings is None else ProxQpSolver(self.settings), self.window)


def run_ladder(kind: str, first_call: int, settings: SolverSettings | None = None) -> list[dict]:
    """Climb WINDOWS_TICKS at one start until the first fall (or bad torque)."""
    runs = []
    for ticks in WINDOWS_TICKS:
        end_s = (first_call + 9 + ticks) * 1e-3 + SURVIVAL_AFTER_S
        result = run_disturbed(solver_wrapper=_Wrap(FaultWindow(kind, first_call, ticks), settings), end_time_s=end_s)
        bad_torque = result.non_finite_torque_ticks + result.over_limit_torque_ticks
        runs.append({"kind": kind, "first_call": first_call, "window_ms": ticks, "fell": result.fell,
                     "fall_detail": result.fall_detail, "bad_torque_ticks": bad_torque,
                     "safe_ticks": result.safe_ticks_walking, "statuses": result.status_counts})
        if result.fell or bad_torque:
            break
    return runs


def main(argv: list[str] | None = None) -> int:
    """Console entry point; returns 0."""
    parser = argparse.ArgumentParser(prog="qp_fault_bench", description=__doc__.splitlines()[0])
    parser.add_argument("--kinds", nargs="+", default=["nan", "infeasible"], choices=FAULT_KINDS)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--adapter-caps", action="store_true",
                        help="solve with SolverSettings() instead of ControllerConfig().solver")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    settings = SolverSettings(wall_clock_guard_s=float("inf")) if args.adapter_caps else None
    jobs = [(k, s, settings) for k in args.kinds for s in START_CALLS]
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        results = list(pool.map(run_ladder, *zip(*jobs)))
    summary = {"windows_ms": WINDOWS_TICKS, "start_calls": START_CALLS,
               "solver_settings": "SolverSettings()" if args.adapter_caps else "ControllerConfig().solver",
               "by_start": []}
    for runs in results:
        survived = [r["window_ms"] for r in runs if not r["fell"] and not r["bad_torque_ticks"]]
        longest = max(survived) if survived else 0
        first_fail = next((r for r in runs if r["fell"] or r["bad_torque_ticks"]), None)
        line = {"kind": runs[0]["kind"], "first_call": runs[0]["first_call"], "longest_survived_ms": longest,
                "first_fall": first_fail, "bad_torque_ticks": sum(r["bad_torque_ticks"] for r in runs)}
        summary["by_start"].append(line)
        fall = f"fell at {first_fail['window_ms']} ms: {first_fail['fall_detail']}" if first_fail else "never fell"
        print(f"{line['kind']:10s} start call {line['first_call']}: longest survived {longest} ms; {fall}; "
              f"bad torque ticks {line['bad_torque_ticks']}")
    for kind in args.kinds:
        values = [b["longest_survived_ms"] for b in summary["by_start"] if b["kind"] == kind]
        summary[kind] = {"survived_at_every_start_ms": min(values), "longest_at_any_start_ms": max(values)}
        print(f"{kind}: survived at every start {min(values)} ms, longest at any start {max(values)} ms")
    summary["wall_time_s"] = time.perf_counter() - started
    if args.json:
        print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
