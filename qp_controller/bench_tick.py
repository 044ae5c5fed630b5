"""Tick-time benchmark: ``python -m qp_controller.bench_tick [SCENARIO] [--no-reference]``.

Runs a whole ltl_walk scenario closed loop (flat10 by default) and prints p50/p90/p99/max of each
stage of a 1 ms tick: model update (state_from_observation + compute_model_terms), QP build
(build_qp), ProxSuite solve (solve_qp), the rest of the controller (walking logic, references,
diagnostics), the whole controller tick (WalkingController.compute), the simulator step
(PyBulletBackend.step, which includes reading the observation), and the real-time factor of
simulation + control together (sim time / wall time of the loop; >= 1 means at least real time).

The stages inside WalkingController.compute are timed by swapping the module-level functions the
controller calls for timed wrappers for the duration of the run (restored afterwards); the
wrappers add about 1 µs per stage. Unless --no-reference is given, the same scenario is then run
again with the original, slow code path (qp_controller.build_reference) for comparison.
"""

import argparse
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from ltl_locomotion.walk import build_scenario, standing_posture
from qp_controller import build_reference, model_terms
from qp_controller import walking_controller as walking
from qp_controller.build import build_qp
from qp_controller.robot_model import load_robot_model
from qp_controller.solve import solve_qp
from sim_bridge.fall_detection import detect_fall
from sim_bridge.pybullet_backend import PyBulletBackend

STAGES = ("model update", "QP build", "solve", "controller rest", "controller tick", "sim step")


@dataclass(frozen=True)
class TickPath:
    """The functions WalkingController.compute calls for model update, build and solve."""

    name: str
    state_from_observation: Callable
    compute_model_terms: Callable
    build_qp: Callable
    solve_qp: Callable


FAST_PATH = TickPath("optimised", model_terms.state_from_observation, model_terms.compute_model_terms, build_qp, solve_qp)
REFERENCE_PATH = TickPath(
    "reference (original)",
    build_reference.state_from_observation_reference,
    build_reference.compute_model_terms_reference,
    build_reference.build_qp_reference,
    solve_qp,
)


@dataclass(frozen=True)
class BenchResult:
    """Per-stage samples [s] of the ticks where the QP ran, plus the run's outcome."""

    path: str
    samples_s: dict[str, np.ndarray]
    ticks: int
    qp_ticks: int
    sim_time_s: float
    wall_time_s: float
    fell: bool
    steps_completed: int
    steps_planned: int
    solver_statuses: dict[str, int]
    max_iterations: int


def _timed(function: Callable, sink: list[float]) -> Callable:
    clock = time.perf_counter

    def wrapper(*args, **kwargs):
        start = clock()
        result = function(*args, **kwargs)
        sink.append(clock() - start)
        return result

    return wrapper


@contextmanager
def _instrumented(path: TickPath, sinks: dict[str, list[float]]) -> Iterator[None]:
    """Point the controller module at timed wrappers of ``path``'s functions; restore on exit."""
    saved = {name: getattr(walking, name) for name in ("state_from_observation", "compute_model_terms", "build_qp", "solve_qp")}
    state_sink, terms_sink = [], []
    sinks["_state"], sinks["_terms"] = state_sink, terms_sink
    walking.state_from_observation = _timed(path.state_from_observation, state_sink)
    walking.compute_model_terms = _timed(path.compute_model_terms, terms_sink)
    walking.build_qp = _timed(path.build_qp, sinks["QP build"])
    walking.solve_qp = _timed(path.solve_qp, sinks["solve"])
    try:
        yield
    finally:
        for name, function in saved.items():
            setattr(walking, name, function)


def run_bench(scenario_name: str, path: TickPath = FAST_PATH, extra_time_s: float = 0.6) -> BenchResult:
    """Run ``scenario_name`` closed loop (as ltl_walk does) with per-stage timers."""
    scenario = build_scenario(scenario_name)
    robot = load_robot_model()
    controller = walking.WalkingController(robot, walking.ControllerConfig())
    plan = scenario.plan
    sinks: dict[str, list[float]] = {"QP build": [], "solve": []}
    tick_s, step_s, model_s, rest_s = [], [], [], []
    statuses: dict[str, int] = {}
    max_iterations = 0
    ticks = 0
    fell = False
    clock = time.perf_counter
    with PyBulletBackend(scenario.terrain) as backend, _instrumented(path, sinks):
        observation = backend.reset(standing_posture(robot, plan))
        controller.reset(plan, observation)
        end_s = plan.end_time_s + extra_time_s + controller.config.stop_ticks * backend.time_step_s
        wall_start = clock()
        while observation.time_s < end_s:
            n_solves = len(sinks["solve"])
            start = clock()
            torques, diagnostics = controller.compute(observation)
            tick = clock() - start
            ticks += 1
            if len(sinks["solve"]) > n_solves:
                # A tick where the QP ran: split it into its stages.
                tick_s.append(tick)
                model = sinks["_state"][-1] + sinks["_terms"][-1]
                model_s.append(model)
                rest_s.append(tick - model - sinks["QP build"][-1] - sinks["solve"][-1])
                statuses[diagnostics.solver_status] = statuses.get(diagnostics.solver_status, 0) + 1
                max_iterations = max(max_iterations, diagnostics.qp_iterations)
            start = clock()
            observation = backend.step(torques)
            step_s.append(clock() - start)
            if detect_fall(observation).fell:
                fell = True
                controller.mark_fallen()
                break
        wall_s = clock() - wall_start
    samples = {
        "model update": np.array(model_s),
        "QP build": np.array(sinks["QP build"][: len(tick_s)]),
        "solve": np.array(sinks["solve"][: len(tick_s)]),
        "controller rest": np.array(rest_s),
        "controller tick": np.array(tick_s),
        "sim step": np.array(step_s),
    }
    return BenchResult(
        path=path.name,
        samples_s=samples,
        ticks=ticks,
        qp_ticks=len(tick_s),
        sim_time_s=observation.time_s,
        wall_time_s=wall_s,
        fell=fell,
        steps_completed=controller.steps_completed,
        steps_planned=plan.step_count,
        solver_statuses=statuses,
        max_iterations=max_iterations,
    )


def format_result(result: BenchResult) -> str:
    """A table of p50/p90/p99/max per stage [ms] and the run summary."""
    lines = [
        f"path: {result.path}: {result.qp_ticks} QP ticks of {result.ticks}, fell: {result.fell}, "
        f"steps: {result.steps_completed}/{result.steps_planned}, statuses: {result.solver_statuses}, "
        f"max iterations: {result.max_iterations}",
        f"{'stage [ms]':<18}{'p50':>8}{'p90':>8}{'p99':>8}{'max':>8}",
    ]
    for stage in STAGES:
        values = result.samples_s[stage] * 1e3
        if values.size == 0:
            continue
        p50, p90, p99 = np.percentile(values, [50, 90, 99])
        lines.append(f"{stage:<18}{p50:8.3f}{p90:8.3f}{p99:8.3f}{values.max():8.3f}")
    lines.append(
        f"real-time factor: sim {result.sim_time_s:.3f} s / wall {result.wall_time_s:.3f} s = "
        f"{result.sim_time_s / result.wall_time_s:.2f} (>= 1 is real time)"
    )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Print the benchmark tables; returns 0."""
    parser = argparse.ArgumentParser(prog="python -m qp_controller.bench_tick", description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default="flat10")
    parser.add_argument("--no-reference", action="store_true", help="skip the run of the original code path")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(f"scenario: {args.scenario}")
    print(format_result(run_bench(args.scenario, FAST_PATH)))
    if not args.no_reference:
        print(format_result(run_bench(args.scenario, REFERENCE_PATH)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
