"""``python -m ltl_locomotion.walk_bench [--runs N] [--tasks env1:phi1,...] [--timeout SIM_S] [--json]``:
the acceptance benchmark — whole tasks walked through the real graph.

Each run is ``ltl_launch --env E --task T --record BAG --until-done --timeout S`` (a subprocess of
the virtual environment's bin folder, one at a time); its bag is then read offline (ltl_report's
functions, no ROS graph). Per run it prints: the launcher's outcome line, steps walked (controller
touchdowns) of the robot steps the controller was given, fell, the live task monitor's verdict,
simulation time, wall time, safe-command ticks while walking (the stop state before the walk and
the safe command after a fall are not counted; the JSON has the total too), missed lockstep
commands, and the closest thigh/shank–terrain distance (PyBullet, /sim/diagnostics). A plan the
planner does not find (infeasible, failed) is a run that ends with ``PLANNER ...`` and 0 steps: it
is reported, not skipped. Tasks are names in config/tasks.yaml, environments names in
config/environments. The walk is not bit-reproducible run to run (lockstep timing under load), hence
several runs per task. Each run talks on a ROS domain the bench leases for it
(ltl_locomotion.ros_domain), so it never hears another graph on this machine.
"""

import argparse
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from ltl_locomotion.exceptions import LtlLocomotionError
from ltl_locomotion.report import evidence_summary, read_run, step_evidence, summarise
from ltl_locomotion.ros_domain import lease_free_domain
from ltl_planner.tasks import load_tasks
from ltl_share.paths import config_directory

DEFAULT_TASKS = ("env1:phi1", "env1:phi2", "env2:phi1", "env3:phi1")
OUTCOME_PREFIX = "ltl_launch: "
# controller_node's log line when it takes a plan: the robot steps it will walk (robot-paced: ~2 per planner step).
ROBOT_STEPS_LINE = re.compile(r"\[controller_node\]: plan for .*: (\d+) steps")
# Wall seconds a run may take beyond the planner's wait, per simulated second: a safety cap only
# (the launcher's own --timeout ends the run); env1 phi1 ran at RTF 0.05 on the shared 2-core machine.
WALL_PER_SIM_S = 30.0


class BenchArgumentError(LtlLocomotionError):
    """A --tasks entry names an unknown environment or task."""


@dataclass(frozen=True)
class BenchRun:
    """One walk of one task (units in the names; distances NaN when not measured)."""

    environment: str
    task: str
    run: int
    outcome: str
    exit_code: int
    plan_status: str
    steps_walked: int
    robot_steps_planned: int
    planner_steps: int
    fell: bool
    fall_detail: str
    verdict: str
    sim_time_s: float
    wall_time_s: float
    # Ticks the controller sent its safe command while walking (after the stop state, before a fall),
    # and in all, the fall's safe command included [-].
    safe_command_ticks: int
    safe_command_ticks_total: int
    missed_commands: int
    min_leg_terrain_distance_m: float
    closest_leg_link: str
    min_swing_clearance_m: float
    min_landed_edge_distance_m: float
    max_dcm_error_m: float
    bag: str
    log: str

    def as_json(self) -> dict:
        """JSON-safe dict (NaN becomes null)."""
        return {key: (None if isinstance(value, float) and not math.isfinite(value) else value)
                for key, value in asdict(self).items()}


def parse_tasks(text: str, tasks: dict, environments: list[str]) -> list[tuple[str, str]]:
    """``env:task`` pairs of a comma-separated list, checked against the known names.

    Raises:
        BenchArgumentError: a malformed entry, an unknown environment or task.
    """
    pairs = []
    for entry in (part.strip() for part in text.split(",") if part.strip()):
        environment, _, task = entry.partition(":")
        if not task:
            raise BenchArgumentError(f"--tasks entry {entry!r}: must be ENV:TASK such as env1:phi1")
        if environment not in environments:
            raise BenchArgumentError(
                f"--tasks entry {entry!r}: environment {environment!r} is not in config/environments "
                f"({', '.join(environments)}); fix: use one of them"
            )
        if task not in tasks:
            raise BenchArgumentError(
                f"--tasks entry {entry!r}: task {task!r} is not in config/tasks.yaml ({', '.join(tasks)}); "
                "fix: use one of them"
            )
        pairs.append((environment, task))
    if not pairs:
        raise BenchArgumentError(f"--tasks {text!r}: names no task; give ENV:TASK[,ENV:TASK...]")
    return pairs


def launcher_command(bin_dir: Path, environment: str, formula: str, bag: Path, timeout_sim_s: float,
                     extra: list[str]) -> list[str]:
    """The ltl_launch command line of one run."""
    return [str(bin_dir / "ltl_launch"), "--env", environment, "--task", formula, "--record", str(bag),
            "--until-done", "--timeout", f"{timeout_sim_s:g}", *extra]


def _robot_steps_planned(log_text: str) -> int:
    match = ROBOT_STEPS_LINE.search(log_text)
    return int(match.group(1)) if match else 0


def _outcome_line(log_text: str) -> str:
    lines = [line[len(OUTCOME_PREFIX):] for line in log_text.splitlines() if line.startswith(OUTCOME_PREFIX)]
    return lines[-1].strip() if lines else ""


def _value(entry, key: str = "value") -> float:
    return float("nan") if entry is None or entry.get(key) is None else float(entry[key])


def run_once(bin_dir: Path, environment: str, task: str, formula: str, run: int, out_dir: Path,
             timeout_sim_s: float, plan_timeout_s: float, extra: list[str]) -> BenchRun:
    """Walk one task once through the graph and read its bag."""

    stem = f"{environment}_{task}_run{run}"
    bag, log = out_dir / f"{stem}.mcap", out_dir / f"{stem}.log"
    for stale in (bag, log):
        stale.unlink(missing_ok=True)
    command = launcher_command(bin_dir, environment, formula, bag, timeout_sim_s,
                               ["--plan-timeout", f"{plan_timeout_s:g}", *extra])
    wall_limit_s = plan_timeout_s + WALL_PER_SIM_S * timeout_sim_s
    # Held for the whole run; the launcher joins it on purpose (it would refuse a held domain).
    lease = lease_free_domain()
    command += ["--domain-id", str(lease.domain_id), "--allow-shared-domain"]
    child_environment = dict(os.environ, ROS_DOMAIN_ID=str(lease.domain_id), OMP_NUM_THREADS="1")
    start = time.perf_counter()
    try:
        with open(log, "w", encoding="utf-8") as handle:
            process = subprocess.Popen(command, stdout=handle, stderr=subprocess.STDOUT, env=child_environment,
                                       start_new_session=True)
            try:
                exit_code = process.wait(timeout=wall_limit_s)
            except subprocess.TimeoutExpired:
                # The launcher stops its nodes and finishes the bag on SIGINT (exit 130).
                process.send_signal(signal.SIGINT)
                exit_code = process.wait()
    finally:
        lease.release()
    wall_s = time.perf_counter() - start
    log_text = log.read_text(encoding="utf-8", errors="replace")
    outcome = _outcome_line(log_text)
    if not outcome:
        stopped = f", stopped after {wall_limit_s:g} s wall" if exit_code == 130 else ""
        outcome = f"no outcome line (exit {exit_code}{stopped}); see {log}"
    summary, evidence, walking_safe = {}, {}, 0
    if bag.exists():
        try:
            record = read_run(str(bag))
            summary = summarise(record, str(bag))
            evidence = evidence_summary(record, step_evidence(record))
            walking_safe = sum(1 for m in record.controller
                               if m.safe_command_active and m.phase not in ("stop", "fallen"))
        except LtlLocomotionError as error:
            outcome += f"; bag unreadable: {error}"
    leg = evidence.get("min_leg_terrain_distance_m")
    return BenchRun(
        environment=environment, task=task, run=run, outcome=outcome, exit_code=int(exit_code),
        plan_status=str(summary.get("plan_status", "")),
        steps_walked=int(summary.get("steps_walked", 0)),
        robot_steps_planned=_robot_steps_planned(log_text),
        planner_steps=int(summary.get("steps_planned", 0)),
        fell=bool(summary.get("fell", False)), fall_detail=str(summary.get("fall_detail", "")),
        verdict=str(summary.get("monitor_verdict_live", "")) or "none",
        sim_time_s=float(summary.get("sim_time_s", 0.0)), wall_time_s=wall_s,
        safe_command_ticks=walking_safe,
        safe_command_ticks_total=int(summary.get("safe_command_ticks", 0)),
        missed_commands=int(summary.get("missed_commands", 0)),
        min_leg_terrain_distance_m=_value(leg), closest_leg_link=leg["link"] if leg else "",
        min_swing_clearance_m=_value(evidence.get("min_swing_clearance_m")),
        min_landed_edge_distance_m=_value(evidence.get("min_landed_edge_distance_m")),
        max_dcm_error_m=_value(evidence.get("max_dcm_error_m")),
        bag=str(bag), log=str(log),
    )


def _mm(value: float) -> str:
    return "-" if not math.isfinite(value) else f"{value * 1e3:.0f}"


HEADER = (f"{'env':5} {'task':5} {'run':>3} {'steps':>9} {'fell':5} {'verdict':9} {'sim_s':>6} {'wall_s':>6} "
          f"{'safe':>5} {'missed':>6} {'leg_mm':>6} {'swing_mm':>8} {'edge_mm':>7} {'dcm_mm':>6}  outcome")


def format_row(run: BenchRun) -> str:
    """One table line of ``run`` (distances in mm; '-' where not measured or no leg within 0.1 m)."""
    return (f"{run.environment:5} {run.task:5} {run.run:>3} {f'{run.steps_walked}/{run.robot_steps_planned}':>9} "
            f"{str(run.fell).lower():5} {run.verdict:9} {run.sim_time_s:6.2f} {run.wall_time_s:6.0f} "
            f"{run.safe_command_ticks:5d} {run.missed_commands:6d} {_mm(run.min_leg_terrain_distance_m):>6} "
            f"{_mm(run.min_swing_clearance_m):>8} {_mm(run.min_landed_edge_distance_m):>7} "
            f"{_mm(run.max_dcm_error_m):>6}  {run.outcome}")


def totals(runs: list[BenchRun]) -> dict:
    """Counts against the issue's target (all satisfied, no fall, no safe-command tick)."""
    legs = [r.min_leg_terrain_distance_m for r in runs if math.isfinite(r.min_leg_terrain_distance_m)]
    return {
        "runs": len(runs),
        "satisfied": sum(1 for r in runs if r.verdict == "satisfied"),
        "falls": sum(1 for r in runs if r.fell),
        "no_plan": sum(1 for r in runs if r.plan_status != "succeeded"),
        "safe_command_ticks": sum(r.safe_command_ticks for r in runs),
        "min_leg_terrain_distance_m": min(legs) if legs else None,
    }


def parse_arguments(argv) -> argparse.Namespace:
    """Parse the command line."""
    parser = argparse.ArgumentParser(prog="ltl_walk_bench", description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=3, help="runs per task (default 3)")
    parser.add_argument("--tasks", default=",".join(DEFAULT_TASKS),
                        help=f"comma-separated ENV:TASK pairs (default {','.join(DEFAULT_TASKS)})")
    parser.add_argument("--timeout", type=float, default=150.0,
                        help="simulation seconds per run before TIMEOUT (ltl_launch --timeout; default 150)")
    parser.add_argument("--plan-timeout", type=float, default=120.0,
                        help="wall seconds to wait for a plan (default 120)")
    parser.add_argument("--out", default="runs/walk_bench",
                        help="folder for the bags and logs (default runs/walk_bench)")
    parser.add_argument("--launch-arg", action="append", default=[],
                        help="extra ltl_launch argument, repeatable (e.g. --launch-arg=--param --launch-arg=NODE.P:=V)")
    parser.add_argument("--json", action="store_true", help="print a JSON object of every run as the last line")
    options = parser.parse_args(argv)
    if options.runs < 1:
        parser.error(f"--runs {options.runs}: must be >= 1")
    if not options.timeout > 0.0:
        parser.error(f"--timeout {options.timeout:g}: must be > 0 simulation seconds")
    return options


def main(argv=None) -> int:
    """Walk every task --runs times; 0 when every run satisfied its task without a fall or safe command."""
    options = parse_arguments(argv)

    tasks = load_tasks()
    environments = sorted(path.stem for path in (config_directory() / "environments").glob("*.yaml"))
    try:
        pairs = parse_tasks(options.tasks, tasks, environments)
    except BenchArgumentError as error:
        print(f"ltl_walk_bench: error: {error}", file=sys.stderr)
        return 2
    bin_dir = Path(sys.executable).parent
    if not (bin_dir / "ltl_launch").exists():
        print(f"ltl_walk_bench: error: {bin_dir / 'ltl_launch'} does not exist; fix: run `make setup` and start the "
              "bench with .venv/bin/python", file=sys.stderr)
        return 2
    out_dir = Path(options.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    print(HEADER, flush=True)
    runs = []
    for environment, task in pairs:
        for run in range(1, options.runs + 1):
            result = run_once(bin_dir, environment, task, tasks[task], run, out_dir, options.timeout,
                              options.plan_timeout, options.launch_arg)
            runs.append(result)
            print(format_row(result), flush=True)
    summary = totals(runs)
    closest_m = summary['min_leg_terrain_distance_m']
    print(f"satisfied {summary['satisfied']}/{summary['runs']}, falls {summary['falls']}, "
          f"no plan {summary['no_plan']}, "
          f"safe-command ticks {summary['safe_command_ticks']}, min leg-terrain distance "
          f"{_mm(closest_m if closest_m is not None else float('nan'))} mm")
    if options.json:
        print(json.dumps({"runs": [r.as_json() for r in runs], "totals": summary}))
    ok = summary["satisfied"] == summary["runs"] and summary["falls"] == 0 and summary["safe_command_ticks"] == 0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
