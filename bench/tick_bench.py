"""Tick-time benchmark: ``python -m bench.tick_bench [SCENARIO] [--adapter-caps] [--no-reference]``.

Runs a whole ltl_walk scenario closed loop (flat10 by default) and prints p50/p90/p99/max of each
stage of a 1 ms tick: model update (state_from_observation + compute_model_terms), QP build
(build_qp), ProxSuite solve (solve_qp), the rest of the controller (walking logic, references,
diagnostics), the whole controller tick (WalkingController.compute), the simulator step
(PyBulletBackend.step, which includes reading the observation), and the real-time factor of
simulation + control together (sim time / wall time of the loop; >= 1 means at least real time).
Each stage is reported in wall-clock time and in this thread's CPU time (time.thread_time): on
a shared machine the wall-clock tail is other processes' time slices (docs/controller_performance.md).

The stages inside WalkingController.compute are timed by swapping the module-level functions the
controller calls for timed wrappers for the duration of the run (restored afterwards); the
wrappers add about 1-2 µs per stage. Unless --no-reference is given, the same scenario is then
run again with the original code path (qp_controller.build_reference: model terms, builder and
ProxQP adapter as they were) for comparison. --adapter-caps solves with SolverSettings() instead
of ControllerConfig().solver.
"""

import argparse
import dataclasses
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from ltl_locomotion.walk import build_scenario
from qp_controller import build_reference, model_terms
from qp_controller import walking_controller as walking
from qp_controller.build import build_qp
from qp_controller.robot_model import load_robot_model, standing_posture
from qp_controller.solve import SolverSettings, solve_qp
from sim_bridge.fall_detection import detect_fall
from sim_bridge.pybullet_backend import PyBulletBackend

STAGES = ("model update", "QP build", "solve", "controller rest", "controller tick", "sim step")


@dataclass(frozen=True)
class TickPath:
    """The functions WalkingController.compute calls for model update, build and solve.

    make_solve_qp returns a fresh solve function per run (the original adapter holds its own
    warm start); uses_controller_solver: whether that function uses the controller's ProxQpSolver
    (and so ControllerConfig().solver / --adapter-caps) or its own fixed settings.
    """

    name: str
    state_from_observation: Callable
    compute_model_terms: Callable
    build_qp: Callable
    make_solve_qp: Callable[[], Callable]
    uses_controller_solver: bool


def _original_solve_qp_factory() -> Callable:
    original = build_reference.OriginalProxQpSolver()

    def original_solve_qp(problem, solver):  # noqa: ARG001 (the controller's solver is not used)
        return original.solve(problem)

    return original_solve_qp


FAST_PATH = TickPath(
    "optimised",
    model_terms.state_from_observation,
    model_terms.compute_model_terms,
    build_qp,
    lambda: solve_qp,
    True,
)
REFERENCE_PATH = TickPath(
    "original (qp_controller.build_reference: state, terms, builder and ProxQP adapter as before)",
    build_reference.state_from_observation_reference,
    build_reference.compute_model_terms_reference,
    build_reference.build_qp_reference,
    _original_solve_qp_factory,
    False,
)


@dataclass(frozen=True)
class BenchResult:
    """Per-stage samples of the ticks where the QP ran (the sim step: every tick), wall clock
    (perf_counter) and this thread's CPU time (thread_time, which excludes time the OS gave to
    other processes) [s], plus the run's outcome."""

    path: str
    wall_s: dict[str, np.ndarray]
    cpu_s: dict[str, np.ndarray]
    ticks: int
    qp_ticks: int
    sim_time_s: float
    wall_time_s: float
    cpu_time_s: float
    fell: bool
    steps_completed: int
    steps_planned: int
    solver_statuses: dict[str, int]
    max_iterations: int
    solver: str


def _timed(function: Callable, sink: list[float], cpu_sink: list[float]) -> Callable:
    clock, cpu_clock = time.perf_counter, time.thread_time

    def wrapper(*args, **kwargs):
        start, cpu_start = clock(), cpu_clock()
        result = function(*args, **kwargs)
        cpu_sink.append(cpu_clock() - cpu_start)
        sink.append(clock() - start)
        return result

    return wrapper


@contextmanager
def _instrumented(path: TickPath, sinks: dict[str, list[float]]) -> Iterator[None]:
    """Point the controller module at timed wrappers of ``path``'s functions; restore on exit."""
    saved = {name: getattr(walking, name) for name in ("state_from_observation", "compute_model_terms", "build_qp",
                                                       "solve_qp")}
    for name in ("_state", "_terms", "QP build", "solve"):
        sinks[name], sinks[name + " cpu"] = [], []
    walking.state_from_observation = _timed(path.state_from_observation, sinks["_state"], sinks["_state cpu"])
    walking.compute_model_terms = _timed(path.compute_model_terms, sinks["_terms"], sinks["_terms cpu"])
    walking.build_qp = _timed(path.build_qp, sinks["QP build"], sinks["QP build cpu"])
    walking.solve_qp = _timed(path.make_solve_qp(), sinks["solve"], sinks["solve cpu"])
    try:
        yield
    finally:
        for name, function in saved.items():
            setattr(walking, name, function)


def run_bench(
    scenario_name: str,
    path: TickPath = FAST_PATH,
    solver_settings: SolverSettings | None = None,
    extra_time_s: float = 0.6,
) -> BenchResult:
    """Run ``scenario_name`` closed loop (as ltl_walk does) with per-stage timers; the controller
    uses ControllerConfig() except for ``solver_settings`` when given."""
    scenario = build_scenario(scenario_name)
    robot = load_robot_model()
    config = walking.ControllerConfig()
    if solver_settings is not None:
        config = dataclasses.replace(config, solver=solver_settings)
    controller = walking.WalkingController(robot, config)
    plan = scenario.plan
    sinks: dict[str, list[float]] = {}
    wall: dict[str, list[float]] = {stage: [] for stage in STAGES}
    cpu: dict[str, list[float]] = {stage: [] for stage in STAGES}
    statuses: dict[str, int] = {}
    max_iterations = 0
    ticks = 0
    fell = False
    clock, cpu_clock = time.perf_counter, time.thread_time
    with PyBulletBackend(scenario.terrain) as backend, _instrumented(path, sinks):
        observation = backend.reset(standing_posture(robot, plan))
        controller.reset(plan, observation)
        end_s = plan.end_time_s + extra_time_s + controller.config.stop_ticks * backend.time_step_s
        wall_start, cpu_start_run = clock(), cpu_clock()
        while observation.time_s < end_s:
            n_solves = len(sinks["solve"])
            start, cpu_start = clock(), cpu_clock()
            torques, diagnostics = controller.compute(observation)
            cpu_tick = cpu_clock() - cpu_start
            tick = clock() - start
            ticks += 1
            if len(sinks["solve"]) > n_solves:
                # A tick where the QP ran: split it into its stages.
                for samples, suffix, total in ((wall, "", tick), (cpu, " cpu", cpu_tick)):
                    model = sinks["_state" + suffix][-1] + sinks["_terms" + suffix][-1]
                    build, solve = sinks["QP build" + suffix][-1], sinks["solve" + suffix][-1]
                    samples["model update"].append(model)
                    samples["QP build"].append(build)
                    samples["solve"].append(solve)
                    samples["controller rest"].append(total - model - build - solve)
                    samples["controller tick"].append(total)
                statuses[diagnostics.solver_status] = statuses.get(diagnostics.solver_status, 0) + 1
                max_iterations = max(max_iterations, diagnostics.qp_iterations)
            start, cpu_start = clock(), cpu_clock()
            observation = backend.step(torques)
            cpu["sim step"].append(cpu_clock() - cpu_start)
            wall["sim step"].append(clock() - start)
            if detect_fall(observation).fell:
                fell = True
                controller.mark_fallen()
                break
        wall_s, cpu_s = clock() - wall_start, cpu_clock() - cpu_start_run
    return BenchResult(
        path=path.name,
        wall_s={stage: np.array(values) for stage, values in wall.items()},
        cpu_s={stage: np.array(values) for stage, values in cpu.items()},
        ticks=ticks,
        qp_ticks=len(wall["controller tick"]),
        sim_time_s=observation.time_s,
        wall_time_s=wall_s,
        cpu_time_s=cpu_s,
        fell=fell,
        steps_completed=controller.steps_completed,
        steps_planned=plan.step_count,
        solver_statuses=statuses,
        max_iterations=max_iterations,
        solver=str(config.solver) if path.uses_controller_solver else "original adapter: caps 100 x 50, "
        "eps_primal_inf 1e-4, cold retry on any failure, 5 ms wall-clock rejection",
    )


def format_result(result: BenchResult) -> str:
    """Tables of p50/p90/p99/max per stage [ms] (wall clock and CPU time) and the run summary."""
    lines = [
        f"path: {result.path}: {result.qp_ticks} QP ticks of {result.ticks}, fell: {result.fell}, "
        f"steps: {result.steps_completed}/{result.steps_planned}, statuses: {result.solver_statuses}, "
        f"max iterations: {result.max_iterations}",
        f"solver: {result.solver}",
        f"{'stage [ms]':<18}{'wall p50':>9}{'p90':>8}{'p99':>8}{'max':>8}"
        f"  |{'cpu p50':>8}{'p90':>8}{'p99':>8}{'max':>8}",
    ]
    for stage in STAGES:
        row = f"{stage:<18}"
        for samples, sep in ((result.wall_s, ""), (result.cpu_s, "  |")):
            values = samples[stage] * 1e3
            p50, p90, p99 = np.percentile(values, [50, 90, 99]) if values.size else (np.nan,) * 3
            largest = values.max() if values.size else np.nan
            row += f"{sep}{p50:{9 if not sep else 8}.3f}{p90:8.3f}{p99:8.3f}{largest:8.3f}"
        lines.append(row)
    lines.append(
        f"real-time factor: sim {result.sim_time_s:.3f} s / wall {result.wall_time_s:.3f} s = "
        f"{result.sim_time_s / result.wall_time_s:.2f}; sim / CPU {result.cpu_time_s:.3f} s = "
        f"{result.sim_time_s / result.cpu_time_s:.2f} (>= 1 is real time)"
    )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Print the benchmark tables; returns 0."""
    parser = argparse.ArgumentParser(prog="python -m bench.tick_bench", description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default="flat10")
    parser.add_argument("--no-reference", action="store_true", help="skip the run of the original code path")
    parser.add_argument(
        "--adapter-caps",
        action="store_true",
        help="solve with SolverSettings() (the adapter's iteration caps) instead of ControllerConfig().solver",
    )
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    settings = SolverSettings() if args.adapter_caps else None
    print(f"scenario: {args.scenario}")
    print(format_result(run_bench(args.scenario, FAST_PATH, settings)))
    if not args.no_reference:
        print(format_result(run_bench(args.scenario, REFERENCE_PATH, settings)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
