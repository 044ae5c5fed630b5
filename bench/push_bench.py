"""``python -m bench.push_bench``: largest push survived while walking flat.

For each direction (lateral = world y, sagittal = world x; the robot walks along +x) and each
seed, one push is applied at a seeded random time of the gait, t ~ U(1.2 s, 2.4 s) of simulator
time (steps 2-5 of flat10, all phases of the step), with a seeded random sign (left/right,
forward/backward). The push (sim_bridge.disturbance) is an impulse J [N s] applied as a constant
force J / 0.1 s on the base, world frame. Each seed climbs an impulse ladder until its first fall;
a run counts as survived when no fall is detected (sim_bridge.fall_detection) up to 1.5 s after the
push ends. Levels above a seed's first fall are not run (reported as not tried, not as falls).
Prints a table per direction and, with --json, a JSON object as the last line.
"""

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass

import numpy as np

from bench.disturbed_walk import run_disturbed
from ltl_locomotion.walk import flat_scenario
from sim_bridge.disturbance import LATERAL_IN_WORLD, SAGITTAL_IN_WORLD, Push

LADDERS_N_S = {"lateral": (4.0, 8.0, 12.0, 16.0, 20.0), "sagittal": (10.0, 20.0, 30.0, 40.0, 50.0)}
DIRECTIONS = {"lateral": LATERAL_IN_WORLD, "sagittal": SAGITTAL_IN_WORLD}
PUSH_WINDOW_S = (1.2, 2.4)
PUSH_DURATION_S = 0.1
SURVIVAL_AFTER_PUSH_S = 1.5


@dataclass(frozen=True)
class PushRun:
    """One seeded push: direction, seed, impulse [N s] (signed along the direction), start time
    [s], gait phase at the push (step index, fraction of that step), outcome."""

    direction: str
    seed: int
    impulse_n_s: float
    start_time_s: float
    step_index: int
    step_phase: float
    fell: bool
    fall_detail: str


def push_time_and_sign(seed: int) -> tuple[float, float]:
    """The seeded push start time [s] and sign (+1 / -1)."""
    rng = np.random.default_rng(seed)
    return float(rng.uniform(*PUSH_WINDOW_S)), float(rng.choice([-1.0, 1.0]))


def gait_phase(time_s: float, stop_s: float = 0.01) -> tuple[int, float]:
    """Planned step index and fraction of that step at simulator time ``time_s`` (flat10 plan)."""
    steps = flat_scenario().plan.footsteps
    t = time_s - stop_s
    for k in range(2, len(steps)):
        if t < steps[k].touchdown_time_s:
            start = steps[k - 1].touchdown_time_s
            return k, (t - start) / (steps[k].touchdown_time_s - start)
    return len(steps) - 1, 1.0


def run_one(direction: str, seed: int, magnitude_n_s: float) -> PushRun:
    """Walk flat10 with one push of ``magnitude_n_s`` [N s] along ``direction``."""
    start_s, sign = push_time_and_sign(seed)
    push = Push(sign * magnitude_n_s * DIRECTIONS[direction], start_s, PUSH_DURATION_S)
    result = run_disturbed(push=push, end_time_s=start_s + PUSH_DURATION_S + SURVIVAL_AFTER_PUSH_S)
    k, fraction = gait_phase(start_s)
    return PushRun(direction, seed, sign * magnitude_n_s, start_s, k, round(fraction, 3), result.fell,
                   result.fall_detail)


def run_ladder(direction: str, seed: int, ladder: tuple[float, ...]) -> list[PushRun]:
    """Climb ``ladder`` for one seed until the first fall."""
    runs = []
    for level in ladder:
        run = run_one(direction, seed, level)
        runs.append(run)
        if run.fell:
            break
    return runs


def summarise(direction: str, ladder: tuple[float, ...], runs: list[PushRun], seeds: int) -> dict:
    """Largest survived impulse per seed and falls / tried per level."""
    largest = []
    for seed in sorted({r.seed for r in runs}):
        survived = [abs(r.impulse_n_s) for r in runs if r.seed == seed and not r.fell]
        largest.append(max(survived) if survived else 0.0)
    levels = []
    for level in ladder:
        at = [r for r in runs if abs(r.impulse_n_s) == level]
        levels.append({"impulse_n_s": level, "tried": len(at), "fell": sum(r.fell for r in at),
                       "not_tried": seeds - len(at)})
    return {
        "direction": direction,
        "seeds": seeds,
        "largest_survived_by_seed_n_s": largest,
        "largest_survived_all_seeds_n_s": float(min(largest)) if largest else 0.0,
        "largest_survived_any_seed_n_s": float(max(largest)) if largest else 0.0,
        "median_largest_survived_n_s": float(np.median(largest)) if largest else 0.0,
        "levels": levels,
    }


def main(argv: list[str] | None = None) -> int:
    """Console entry point; returns 0."""
    parser = argparse.ArgumentParser(prog="push_bench", description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--directions", nargs="+", default=list(DIRECTIONS), choices=list(DIRECTIONS))
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    jobs = [(d, s, LADDERS_N_S[d]) for d in args.directions for s in range(args.seeds)]
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        results = list(pool.map(run_ladder, *zip(*jobs)))
    runs = [r for ladder_runs in results for r in ladder_runs]
    summary = {"push_duration_s": PUSH_DURATION_S, "push_window_s": PUSH_WINDOW_S,
               "survival_after_push_s": SURVIVAL_AFTER_PUSH_S, "runs": len(runs)}
    for direction in args.directions:
        s = summarise(direction, LADDERS_N_S[direction], [r for r in runs if r.direction == direction], args.seeds)
        summary[direction] = s
        print(f"{direction}: largest survived by seed [N s] {s['largest_survived_by_seed_n_s']}")
        print(f"  survived by every seed {s['largest_survived_all_seeds_n_s']} N s, median "
              f"{s['median_largest_survived_n_s']} N s, best seed {s['largest_survived_any_seed_n_s']} N s")
        for level in s["levels"]:
            print(f"  {level['impulse_n_s']:5.1f} N s: fell {level['fell']}/{level['tried']} tried "
                  f"({level['not_tried']} not tried: above that seed's first fall)")
    for r in runs:
        if r.fell:
            print(f"  fall: {r.direction} seed {r.seed} J={r.impulse_n_s:+.1f} N s at t={r.start_time_s:.3f} s "
                  f"(step {r.step_index}, phase {r.step_phase}): {r.fall_detail}")
    summary["wall_time_s"] = time.perf_counter() - started
    if args.json:
        summary["all_runs"] = [asdict(r) for r in runs]
        print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
