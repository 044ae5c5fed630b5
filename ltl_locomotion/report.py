"""``ltl_report BAG [--out DIR] [--env ENV]``: offline analysis of a recorded run, no ROS graph needed.

The environment comes from the bag's /planner/environment (latched by planner_node) unless --env
overrides it.

Prints one JSON summary (task, plan status, steps walked, fell, task satisfied on the recorded
CoM trace, tracking errors, QP timing percentiles, real-time factor, the per-step evidence's
extremes and how the run ended) and writes into DIR (default: next to the bag,
``<bag stem>_report/``): steps.json (one /controller/step_report per touchdown, with the closest
leg–terrain distance of /sim/diagnostics joined to it) and PNG plots: top view of the world (levels
and stairs, regions, obstacles) under the planned and actual CoM paths and footholds with the end
of the run marked, the per-step evidence, tracking errors over time, automaton state over time.

"Task satisfied on the recorded CoM trace" is recomputed here: the task automaton reads the labels
of every recorded /sim/com sample (ltl_planner.monitor.TaskMonitor, step boundaries from the
recorded /controller/diagnostics), independently of the live task monitor, whose last verdict is
reported beside it.
"""

import argparse
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ltl_locomotion import graph_contract as graph
from ltl_locomotion.bag.exceptions import BagError
from ltl_locomotion.bag.reader import iter_messages
from ltl_locomotion.config_paths import resolve_environment
from ltl_locomotion.exceptions import BagContentError, LtlLocomotionError
from ltl_planner.automaton import translate
from ltl_planner.environment.environment import Environment
from ltl_planner.exceptions import LtlPlannerError
from ltl_planner.monitor import TaskMonitor

REPORT_TOPICS = tuple(topic.name for topic in (
    graph.PLANNER_STATUS, graph.PLAN_FOOTSTEPS, graph.PLAN_COM_TRAJECTORY, graph.SIM_COM, graph.SIM_DIAGNOSTICS,
    graph.CONTROLLER_DIAGNOSTICS, graph.TASK_PROGRESS, graph.CLOCK, graph.PLANNER_ENVIRONMENT,
    graph.CONTROLLER_STEP_REPORT,
))

def _stamp_s(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


@dataclass
class RunRecord:
    """The parts of a bag the report uses, as arrays (times: simulation time [s])."""

    statuses: list = field(default_factory=list)
    footsteps: object = None
    com_plan: object = None
    com_time_s: list = field(default_factory=list)
    com_position_in_world: list = field(default_factory=list)
    sim_diagnostics: list = field(default_factory=list)
    controller: list = field(default_factory=list)
    progress: list = field(default_factory=list)
    clock_sim_s: list = field(default_factory=list)
    clock_log_s: list = field(default_factory=list)
    # {"name", "path"} the planner published on /planner/environment, if recorded.
    environment: dict | None = None
    # /controller/step_report messages, one per touchdown.
    step_reports: list = field(default_factory=list)


def read_run(bag_path: str) -> RunRecord:
    """Stream the bag once and keep what the report needs."""

    record = RunRecord()
    for topic, _type_name, log_time_ns, message in iter_messages(bag_path, REPORT_TOPICS):
        if topic == graph.SIM_COM.name:
            record.com_time_s.append(_stamp_s(message.header))
            record.com_position_in_world.append((message.point.x, message.point.y, message.point.z))
        elif topic == graph.CONTROLLER_DIAGNOSTICS.name:
            record.controller.append(message)
        elif topic == graph.CLOCK.name:
            record.clock_sim_s.append(message.clock.sec + 1e-9 * message.clock.nanosec)
            record.clock_log_s.append(log_time_ns * 1e-9)
        elif topic == graph.PLANNER_STATUS.name:
            record.statuses.append(message)
        elif topic == graph.PLAN_FOOTSTEPS.name:
            record.footsteps = message
        elif topic == graph.PLAN_COM_TRAJECTORY.name:
            record.com_plan = message
        elif topic == graph.SIM_DIAGNOSTICS.name:
            record.sim_diagnostics.append(message)
        elif topic == graph.TASK_PROGRESS.name:
            record.progress.append(message)
        elif topic == graph.PLANNER_ENVIRONMENT.name:
            record.environment = _environment_description(message.data)
        elif topic == graph.CONTROLLER_STEP_REPORT.name:
            record.step_reports.append(message)
    return record


def _environment_description(text: str) -> dict | None:
    # Written by ltl_planner.messages.environment_description; anything else is ignored (the user
    # can still give --env).
    try:
        description = json.loads(text)
    except json.JSONDecodeError:
        return None
    if not isinstance(description, dict) or not isinstance(description.get("name"), str):
        return None
    return description


def recorded_environment_path(record: RunRecord):
    """The environment file of the run from /planner/environment: its recorded path if it still
    exists, else its name looked up in config/environments.

    Raises:
        ConfigPathError: neither exists here.
    """

    path = record.environment.get("path")
    if isinstance(path, str) and Path(path).is_file():
        return Path(path)
    return resolve_environment(record.environment["name"])


def _percentiles_ms(values_s: list) -> dict:
    if not values_s:
        return {}
    values = np.asarray(values_s) * 1e3
    return {name: round(float(np.percentile(values, q)), 4) for name, q in
            (("p50_ms", 50), ("p90_ms", 90), ("p99_ms", 99), ("max_ms", 100))}


def _steps_walked(controller: list) -> int:
    # A step is walked when the controller's step index moves on (a touchdown).
    indices = [message.step_index for message in controller if message.phase not in ("stop",)]
    return int(sum(1 for a, b in zip(indices, indices[1:]) if b > a))


def offline_verdict(record: RunRecord, environment) -> tuple:
    """(verdict, automaton states over time) of the task on the recorded CoM trace."""

    task = record.footsteps.task
    monitor = TaskMonitor(translate(task), lambda c: environment.label(float(c[0]), float(c[1]), float(c[2])))
    # Step boundaries: simulation times at which the controller's step index changed.
    boundaries = []
    previous = None
    for message in record.controller:
        if previous is not None and (message.step_index != previous or message.phase == "done"):
            boundaries.append(_stamp_s(message.header))
        previous = message.step_index
    boundaries = np.asarray(boundaries)
    states = []
    next_boundary = 0
    for time_s, position in zip(record.com_time_s, record.com_position_in_world):
        state = monitor.read_sample(position)
        while next_boundary < len(boundaries) and boundaries[next_boundary] <= time_s:
            state = monitor.step_boundary()
            next_boundary += 1
        states.append(state.automaton_state)
    return monitor.state().verdict, states


def _finite_or_none(value):
    value = float(value)
    return value if np.isfinite(value) else None


def _point(point) -> list:
    return [float(point.x), float(point.y), float(point.z)]


def _leg_distance(diagnostics) -> float:
    # Bags recorded before SimDiagnostics carried it decode without the field.
    return float(getattr(diagnostics, "min_leg_terrain_distance_m", float("nan")))


def step_evidence(record: RunRecord) -> list[dict]:
    """One dict per /controller/step_report (names as qp_controller.step_report.StepReport), with
    ``leg_terrain_distance_m``: the least /sim/diagnostics min_leg_terrain_distance_m among the
    reports whose window overlaps the step, from the previous touchdown to this one (None: no leg
    within the simulator's search distance). A report covers the ticks since the report before it,
    so its window is read from the bag, whatever diagnostics period the run used. inf and NaN
    become None."""
    stamps = [_stamp_s(d.header) for d in record.sim_diagnostics]
    windows = [(start_s, stamp_s, _leg_distance(d))
               for start_s, stamp_s, d in zip([-np.inf, *stamps[:-1]], stamps, record.sim_diagnostics)]
    steps = []
    previous_s = -np.inf
    for message in record.step_reports:
        time_s = _stamp_s(message.header)
        near = [distance for start_s, stamp_s, distance in windows
                if stamp_s > previous_s and start_s < time_s and np.isfinite(distance)]
        steps.append({
            "touchdown_index": int(message.touchdown_index),
            "time_s": time_s,
            "foot": message.foot,
            "step_index": int(message.step_index),
            "planned_step": bool(message.planned_step),
            "planned_foothold_in_world": _point(message.planned_foothold),
            "landed_foothold_in_world": _point(message.landed_foothold),
            "foothold_error_horizontal_m": _finite_or_none(message.foothold_error_horizontal_m),
            "foothold_error_vertical_m": _finite_or_none(message.foothold_error_vertical_m),
            "landed_height_above_terrain_m": _finite_or_none(message.landed_height_above_terrain_m),
            "landed_edge_distance_m": _finite_or_none(message.landed_edge_distance_m),
            "stance_edge_distance_m": _finite_or_none(message.stance_edge_distance_m),
            "edge_search_radius_m": _finite_or_none(message.edge_search_radius_m),
            "swing_min_clearance_m": _finite_or_none(message.swing_min_clearance_m),
            "swing_min_clearance_phase": _finite_or_none(message.swing_min_clearance_phase),
            "dcm_error_in_world": [float(message.dcm_error.x), float(message.dcm_error.y)],
            "dcm_error_m": _finite_or_none(message.dcm_error_m),
            "leg_terrain_distance_m": min(near) if near else None,
        })
        previous_s = time_s
    return steps


def _extreme(steps: list[dict], key: str, pick=min):
    values = [step[key] for step in steps if step[key] is not None]
    if not values:
        return None
    best = pick(range(len(values)), key=lambda i: values[i])
    chosen = [step for step in steps if step[key] is not None][best]
    return {"value": values[best], "touchdown_index": chosen["touchdown_index"], "time_s": chosen["time_s"]}


def evidence_summary(record: RunRecord, steps: list[dict]) -> dict:
    """The per-step evidence's extremes (each with the step where it occurred) and the run's closest
    leg–terrain pair from /sim/diagnostics."""
    closest = None
    for message in record.sim_diagnostics:
        if np.isfinite(_leg_distance(message)) and (closest is None or _leg_distance(message) < _leg_distance(closest)):
            closest = message
    return {
        "steps_reported": len(steps),
        "max_foothold_error_horizontal_m": _extreme(steps, "foothold_error_horizontal_m", max),
        "max_landed_height_above_terrain_m": _extreme(steps, "landed_height_above_terrain_m", max),
        "min_landed_edge_distance_m": _extreme(steps, "landed_edge_distance_m"),
        "min_stance_edge_distance_m": _extreme(steps, "stance_edge_distance_m"),
        "min_swing_clearance_m": _extreme(steps, "swing_min_clearance_m"),
        "max_dcm_error_m": _extreme(steps, "dcm_error_m", max),
        "min_leg_terrain_distance_m": None if closest is None else {
            "value": float(closest.min_leg_terrain_distance_m), "link": closest.closest_leg_link,
            "time_s": float(closest.closest_leg_time_s),
            "point_on_terrain_in_world": _point(closest.closest_leg_point_on_terrain),
        },
    }


def run_end(record: RunRecord) -> dict:
    """How and where the run ended: ``how`` is "fell", "violated", "satisfied" or "ended" (the bag
    stops with the task pending), at the last recorded CoM sample (the first one past the fall)."""
    fall = next((d for d in record.sim_diagnostics if d.fell), None)
    verdict = record.progress[-1].verdict if record.progress else ""
    if fall is not None:
        how, detail, time_s = "fell", fall.detail, _stamp_s(fall.header)
    elif verdict in ("violated", "satisfied"):
        last = record.progress[-1]
        how, time_s = verdict, _stamp_s(last.header)
        detail = f"task monitor: {verdict} in automaton state {last.automaton_state}"
    else:
        how, detail = "ended", f"task {verdict or 'not monitored'} when the recording stopped"
        time_s = record.com_time_s[-1] if record.com_time_s else 0.0
    position = None
    if record.com_time_s:
        index = int(np.searchsorted(np.asarray(record.com_time_s), time_s))
        position = list(record.com_position_in_world[min(index, len(record.com_time_s) - 1)])
    return {"how": how, "detail": detail, "time_s": float(time_s), "com_in_world": position}


def summarise(record: RunRecord, bag_path: str, environment=None, offline=None) -> dict:
    """The JSON summary of one run."""
    if not record.statuses and record.footsteps is None:
        raise BagContentError(bag_path, f"{graph.PLANNER_STATUS.name} or {graph.PLAN_FOOTSTEPS.name} message")
    final_status = next((s for s in reversed(record.statuses) if s.state != "planning"), None)
    status = final_status or (record.statuses[-1] if record.statuses else None)
    fall = next((d for d in record.sim_diagnostics if d.fell), None)
    position_errors = [float(np.linalg.norm([m.com_position_error.x, m.com_position_error.y, m.com_position_error.z]))
                       for m in record.controller if m.phase not in ("stop",)]
    placement_errors = [m.foot_placement_error_m for m in record.controller if m.foot_placement_error_m > 0.0]
    rtf_wall = float("nan")
    if len(record.clock_sim_s) > 1 and record.clock_log_s[-1] > record.clock_log_s[0]:
        rtf_wall = (record.clock_sim_s[-1] - record.clock_sim_s[0]) / (record.clock_log_s[-1] - record.clock_log_s[0])
    summary = {
        "bag": str(bag_path),
        "task": status.task if status is not None else record.footsteps.task,
        "plan_status": status.state if status is not None else "",
        "plan_detail": status.detail if status is not None else "",
        "plan_cost": status.cost if status is not None else None,
        "planning_time_s": status.planning_time_s if status is not None else None,
        "steps_planned": len(record.footsteps.footsteps) - 1 if record.footsteps is not None else 0,
        "steps_walked": _steps_walked(record.controller),
        "fell": fall is not None,
        "fall_detail": fall.detail if fall is not None else "",
        "sim_time_s": record.com_time_s[-1] if record.com_time_s else 0.0,
        "monitor_verdict_live": record.progress[-1].verdict if record.progress else "",
        "task_satisfied_on_recorded_com": None if offline is None else offline == "satisfied",
        "task_verdict_on_recorded_com": offline,
        "com_tracking_error_m": {
            "rms": float(np.sqrt(np.mean(np.square(position_errors)))) if position_errors else None,
            "max": float(np.max(position_errors)) if position_errors else None,
        },
        "foot_placement_error_m": {
            "mean": float(np.mean(placement_errors)) if placement_errors else None,
            "max": float(np.max(placement_errors)) if placement_errors else None,
        },
        "qp_solve_time": _percentiles_ms([m.qp_solve_time_s for m in record.controller
                                          if m.solver_status != "not_run"]),
        "tick_compute_time": _percentiles_ms([m.tick_compute_time_s for m in record.controller
                                              if m.solver_status != "not_run"]),
        "safe_command_ticks": max((m.safe_command_count for m in record.controller), default=0),
        "missed_commands": max((d.missed_commands for d in record.sim_diagnostics), default=0),
        "real_time_factor": rtf_wall,
        "com_samples": len(record.com_time_s),
        "controller_messages": len(record.controller),
        "end": run_end(record),
        "step_evidence": evidence_summary(record, step_evidence(record)),
    }
    return summary


def parse_arguments(argv) -> argparse.Namespace:
    """Parse the command line."""
    parser = argparse.ArgumentParser(prog="ltl_report", description=__doc__.split("\n\n")[0])
    parser.add_argument("bag", help="MCAP bag written by ltl_launch --record")
    parser.add_argument("--out", default=None, help="folder for the PNG plots (default: <bag stem>_report/)")
    parser.add_argument("--env", default=None,
                        help="environment of the run, for the offline task check (default: the one the planner "
                             "published on /planner/environment in the bag; with neither, the check is skipped)")
    return parser.parse_args(argv)


def main(argv=None) -> int:
    """Print the JSON summary and write the plots; 0 on success, 2 on an unreadable bag."""
    options = parse_arguments(argv)

    try:
        record = read_run(options.bag)
        environment = None
        offline = None
        states = []
        environment_source = None
        if record.footsteps is not None and (options.env or record.environment is not None):
            if options.env:
                environment_path, environment_source = resolve_environment(options.env), "--env"
            else:
                environment_path, environment_source = recorded_environment_path(record), graph.PLANNER_ENVIRONMENT.name
            environment = Environment.from_yaml(environment_path)
            offline, states = offline_verdict(record, environment)
        summary = summarise(record, options.bag, environment, offline)
        summary["environment"] = environment.name if environment is not None else None
        summary["environment_source"] = environment_source
    except (BagError, LtlLocomotionError, LtlPlannerError) as error:
        print(f"ltl_report: {error}", file=sys.stderr)
        return 2
    out_dir = Path(options.out) if options.out else Path(options.bag).with_name(Path(options.bag).stem + "_report")

    steps = step_evidence(record)
    from ltl_locomotion.report_plots import write_plots  # noqa: PLC0415 (start-up: matplotlib takes ~3 s)

    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "steps.json").write_text(json.dumps(steps, indent=1) + "\n", encoding="utf-8")
    summary["steps_file"] = str(out_dir / "steps.json")
    summary["plots"] = [str(path) for path in write_plots(record, states, out_dir, environment, steps, summary["end"])]
    print(json.dumps(summary, indent=2, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
