"""Table I of the paper, re-measured: ``python -m ltl_planner.bench`` (writes bench/table1.md, .json).

For each environment x scenario x task it runs this planner (lattice duplicate detection,
heuristic "levelset", compiled engine), the same planner on the pure-Python engine (which must
give the same expansions and cost: the figure that justifies the compiled core), then, in the
same process, the paper-faithful baseline (nearest-set heuristic, no duplicate detection, a node
budget) on feasible cases, and the uniform-cost search on the same lattice for env1 so that the
cost can be compared with the optimum. The baseline runs on the same compiled engine by default,
so its ratios measure only what the algorithm changes (heuristic, duplicate detection), not the
language.

Then Table I again with the robot's foothold model (``plan(..., footholds=FootholdModel())``,
ltl_planner/environment/footholds.py) on the worlds the robot walks: compiled engine, its lattice
(planner.ROBOT_LATTICE), and every foothold of each plan re-checked with footholds.check_plan. The
paper-faithful table plans env1/env2 on config/environments/env*_table1.yaml, the worlds it was
measured on; env*.yaml have stairs widened for the robot's feet (docs/planner.md).
"""

import argparse
import json
import math
import os
import platform
import resource
import time
from pathlib import Path

from ltl_planner.config_files import resolve
from ltl_planner.environment import Environment
from ltl_planner.environment.foothold_model import FootholdModel
from ltl_planner.environment.footholds import check_plan
from ltl_planner.exceptions import PlannerUsageError
from ltl_planner.planner import plan
from ltl_planner.tasks import load_tasks

# Table I of the paper: (cost, expanded nodes, planning time [s]); None = infeasible / not given.
PAPER = {
    ("env1", "scn1", "phi1"): (53.86, 32569, 0.17), ("env1", "scn1", "phi2"): (93.71, 194790, 1.2),
    ("env1", "scn2", "phi1"): (53.17, 55488, 0.99), ("env1", "scn2", "phi2"): (89.69, 246239, 3.38),
    ("env2", "scn1", "phi1"): (44.578, 24184, 0.12), ("env2", "scn1", "phi2"): (math.inf, 403601, None),
    ("env2", "scn2", "phi1"): (43.091, 13592, 0.36), ("env2", "scn2", "phi2"): (math.inf, 3849118, None),
    ("env3", "scn1", "phi1"): (186.3, 2185502, 19.6), ("env3", "scn1", "phi2"): (235.801, 3354012, 35.1),
    ("env3", "scn2", "phi1"): (182.3, 2398659, 42.1), ("env3", "scn2", "phi2"): (232.699, 3658481, 68.2),
}


def _row(result, cpu_s=None) -> dict:
    return {"status": result.status, "cost": result.cost, "expanded_nodes": result.expanded_nodes,
            "planning_time_s": result.planning_time_s, "cpu_time_s": cpu_s, "steps": result.num_steps,
            "reason": result.reason}


def _timed_plan(*args, **kwargs):
    """plan() and the process CPU time it used [s] (other processes on the machine inflate wall time)."""
    started = time.process_time()
    result = plan(*args, **kwargs)
    return result, time.process_time() - started


def table1_world(env_name: str) -> str:
    """The world file of the paper-faithful table: env*_table1.yaml where the robot's world differs."""
    try:
        return str(resolve(f"{env_name}_table1", "environments"))
    except PlannerUsageError:
        return str(resolve(env_name, "environments"))


def robot_rows(env_names, tasks, timeout_s: float, python_engine: bool = False) -> list:
    """Table I with the robot's foothold model on the shipped worlds (module docstring)."""
    model = FootholdModel()
    rows = []
    for env_name in env_names:
        env = Environment.from_yaml(resolve(env_name, "environments"))
        for scenario in ("scn1", "scn2"):
            for task in ("phi1", "phi2"):
                result, cpu = _timed_plan(env, tasks[task], scenario=scenario, heuristic="levelset",
                                          timeout_s=timeout_s, footholds=model)
                row = {"env": env_name, "scenario": scenario, "task": task, "robot": _row(result, cpu)}
                if result.status == "succeeded":
                    row["robot"]["foothold_failures"] = len(check_plan(env, result.footsteps, model))
                if python_engine:
                    python, cpu = _timed_plan(env, tasks[task], scenario=scenario, heuristic="levelset",
                                              timeout_s=timeout_s, engine="python", footholds=model)
                    row["python_engine"] = _row(python, cpu)
                    row["python_engine"]["same_search"] = (
                        (python.status, python.cost, python.expanded_nodes, python.generated_nodes)
                        == (result.status, result.cost, result.expanded_nodes, result.generated_nodes))
                rows.append(row)
                print(_robot_line(row), flush=True)
    return rows


def _robot_line(row) -> str:
    o = row["robot"]
    text = (f"robot footholds: {row['env']} {row['scenario']} {row['task']}: {o['status']} cost {_fmt(o['cost'])} "
            f"expanded {o['expanded_nodes']} steps {o['steps']} time {o['planning_time_s']:.3f} s")
    if "foothold_failures" in o:
        text += f" foothold failures {o['foothold_failures']}"
    if "python_engine" in row:
        text += f" | python engine {'same search' if row['python_engine']['same_search'] else 'DIFFERENT'}"
    return text


def main(argv=None) -> int:
    """Run the table; prints it and writes the markdown and JSON files."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="bench", help="output folder (default bench/)")
    parser.add_argument("--timeout-s", type=float, default=120.0, help="per-case search limit [s]")
    parser.add_argument("--baseline-budget", type=int, default=10000000,
                        help="node budget of the paper-faithful baseline (expansions; ~3 GB of nodes at 10M)")
    parser.add_argument("--baseline-time-s", type=float, default=60.0,
                        help="time budget of the paper-faithful baseline per case [s]")
    parser.add_argument("--baseline-engine", choices=("compiled", "python"), default="compiled",
                        help="search engine of the baseline (default: the same compiled engine as ours)")
    parser.add_argument("--skip-python-engine", action="store_true",
                        help="do not re-run our planner on the pure-Python engine")
    parser.add_argument("--uniform-timeout-s", type=float, default=120.0,
                        help="limit of the uniform-cost optimum runs on env1 [s]")
    parser.add_argument("--envs", default="env1,env2,env3")
    parser.add_argument("--skip-baseline", action="store_true")
    parser.add_argument("--skip-paper", action="store_true",
                        help="only the table with the robot's foothold model")
    parser.add_argument("--skip-robot", action="store_true",
                        help="only the paper-faithful table")
    parser.add_argument("--robot-python-engine", action="store_true",
                        help="re-run the robot table on the pure-Python engine too (minutes)")
    args = parser.parse_args(argv)
    tasks = load_tasks()
    rows = []
    for env_name in ([] if args.skip_paper else args.envs.split(",")):
        env = Environment.from_yaml(table1_world(env_name))
        for scenario in ("scn1", "scn2"):
            for task in ("phi1", "phi2"):
                ours, cpu = _timed_plan(env, tasks[task], scenario=scenario, heuristic="levelset",
                                        timeout_s=args.timeout_s)
                row = {"env": env_name, "scenario": scenario, "task": task, "ours": _row(ours, cpu),
                       "paper": dict(zip(("cost", "expanded_nodes", "planning_time_s"),
                                         PAPER.get((env_name, scenario, task), (None,) * 3)))}
                if not args.skip_python_engine:
                    python, cpu = _timed_plan(env, tasks[task], scenario=scenario, heuristic="levelset",
                                              timeout_s=args.timeout_s, engine="python")
                    row["python_engine"] = _row(python, cpu)
                    row["python_engine"]["same_search"] = (
                        (python.status, python.cost, python.expanded_nodes, python.generated_nodes)
                        == (ours.status, ours.cost, ours.expanded_nodes, ours.generated_nodes))
                if ours.status == "succeeded" and not args.skip_baseline:
                    base, cpu = _timed_plan(env, tasks[task], scenario=scenario, heuristic="nearest",
                                            duplicate_detection=False, max_expansions=args.baseline_budget,
                                            timeout_s=args.baseline_time_s, engine=args.baseline_engine)
                    row["baseline"] = _row(base, cpu)
                    row["baseline"]["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
                    row["baseline"]["budget_exhausted"] = base.status != "succeeded"
                    row["baseline"]["exhausted"] = ("" if base.status == "succeeded" else
                                                    "nodes" if "budget" in base.reason else "time")
                if env_name == "env1" and ours.status == "succeeded":
                    uniform = plan(env, tasks[task], scenario=scenario, heuristic="none",
                                   timeout_s=args.uniform_timeout_s)
                    row["uniform_cost"] = _row(uniform)
                rows.append(row)
                print(_line(row), flush=True)
    robot = [] if args.skip_robot else robot_rows(args.envs.split(","), tasks, args.timeout_s, args.robot_python_engine)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    meta = {"machine": platform.processor() or platform.machine(), "python": platform.python_version(),
            "date": time.strftime("%Y-%m-%d %H:%M"), "baseline_budget": args.baseline_budget,
            "baseline_engine": args.baseline_engine,
            "load_average_1min_at_end": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
            "baseline_time_s": args.baseline_time_s}
    (out / "table1.json").write_text(json.dumps({"meta": meta, "rows": rows, "robot_rows": robot}, indent=1,
                                                default=str))
    (out / "table1.md").write_text((_markdown(rows, meta) if rows else "# Table I re-measured\n\n")
                                   + _robot_markdown(robot, meta))
    total = sum(r["ours"]["planning_time_s"] for r in rows)
    print(f"total planning time of the {len(rows)} paper-faithful cases: {total:.2f} s")
    if robot:
        print(f"total planning time of the {len(robot)} cases with the robot's footholds: "
              f"{sum(r['robot']['planning_time_s'] for r in robot):.2f} s")
    return 0


def _robot_markdown(rows, meta) -> str:
    if not rows:
        return ""
    model = FootholdModel()
    lines = [
        "## Table I with the robot's foothold model",
        "",
        f"Same run ({meta['date']}). `plan(..., footholds=FootholdModel())` on the worlds the robot walks "
        f"(config/environments/env*.yaml; env1/env2 with widened stairs, docs/planner.md), compiled engine, "
        f"lattice 0.2 m / 0.3 rad (planner.ROBOT_LATTICE). Model: step width {model.step_width_m} m, foot radius "
        f"{model.foot_radius_m} m, level margin {model.level_margin_m} m, edge distance "
        f"{model.step_down_base_m} + {model.step_down_per_drop} h, lateral separation "
        f"{model.lateral_separation_min_m} m, obstacle clearance {model.obstacle_clearance_m} m. "
        "Foothold failures: footholds.check_plan of the plan (0: every robot foothold admissible).",
        "",
        "| env | scn | task | status | cost | expanded | steps | time [s] | CPU [s] | foothold failures "
        "| Python engine |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        o, py = row["robot"], row.get("python_engine")
        py_text = "-" if py is None else ("same search" if py["same_search"] else "DIFFERENT")
        lines.append(f"| {row['env']} | {row['scenario']} | {row['task']} | {o['status']} | {_fmt(o['cost'])} | "
                     f"{o['expanded_nodes']} | {o['steps']} | {o['planning_time_s']:.3f} | {_fmt(o.get('cpu_time_s'))} "
                     f"| {o.get('foothold_failures', '-')} | {py_text} |")
    total = sum(r["robot"]["planning_time_s"] for r in rows)
    lines += ["", f"Total planning time of the {len(rows)} cases with the robot's footholds: {total:.2f} s.", ""]
    return "\n".join(lines)


def _fmt(value, digits=3):
    if value is None:
        return "-"
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    return f"{value:.{digits}f}" if isinstance(value, float) else str(value)


def _line(row) -> str:
    o = row["ours"]
    text = (f"{row['env']} {row['scenario']} {row['task']}: {o['status']} cost {_fmt(o['cost'])} "
            f"expanded {o['expanded_nodes']} time {o['planning_time_s']:.3f} s")
    if "python_engine" in row:
        p = row["python_engine"]
        text += f" | python engine {p['planning_time_s']:.2f} s {'same search' if p['same_search'] else 'DIFFERENT'}"
    if "baseline" in row:
        b = row["baseline"]
        text += f" | baseline {b['status']} exp {b['expanded_nodes']} {b['planning_time_s']:.2f} s"
    if "uniform_cost" in row:
        u = row["uniform_cost"]
        text += f" | uniform {u['status']} cost {_fmt(u['cost'])} exp {u['expanded_nodes']}"
    return text


def _markdown(rows, meta) -> str:
    lines = [
        "# Table I re-measured",
        "",
        f"Generated by `python -m ltl_planner.bench` on {meta['date']} ({meta['machine']}, Python "
        f"{meta['python']}). Paper numbers are from its Table I (other machine, other environments: "
        f"the paper gives no coordinates, so costs are not comparable in absolute value). Baseline = "
        f"paper-faithful A* (nearest-set heuristic, no duplicate detection) with a budget of "
        f"{meta['baseline_budget']} expansions and {meta['baseline_time_s']} s per case, on the "
        f"{meta.get('baseline_engine', 'python')} engine, same machine, same run; where it exhausts a "
        f"budget (N = nodes, T = time) the ratios are lower bounds (marked >=). Python engine = our "
        f"planner on the pure-Python engine (same expansions and cost, checked per row). "
        f"Times are wall clock; CPU is this process's CPU time (1-min load average at the end of the run: "
        f"{_fmt(meta.get('load_average_1min_at_end'), 2)} on this machine's {os.cpu_count()} cores).",
        "",
        "| env | scn | task | cost | expanded | time [s] | CPU [s] | Python engine [s] | paper cost "
        "| paper expanded | paper time [s] | baseline expanded | baseline time [s] | expansions ratio | speed-up "
        "| CPU speed-up | uniform-cost cost |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        o, p = row["ours"], row["paper"]
        b, u = row.get("baseline"), row.get("uniform_cost")
        ratio = speed = cpu_speed = base_exp = base_time = "-"
        if b is not None:
            mark = ">=" if b["budget_exhausted"] else ""
            which = {"nodes": " (N)", "time": " (T)"}.get(b.get("exhausted", ""), "")
            base_exp = f"{mark}{b['expanded_nodes']}{which}"
            base_time = f"{b['planning_time_s']:.2f}"
            ratio = f"{mark}{b['expanded_nodes'] / max(o['expanded_nodes'], 1):.2f}"
            speed = f"{mark}{b['planning_time_s'] / max(o['planning_time_s'], 1e-9):.2f}"
            if b.get("cpu_time_s") and o.get("cpu_time_s"):
                cpu_speed = f"{mark}{b['cpu_time_s'] / max(o['cpu_time_s'], 1e-9):.2f}"
        uniform = "-" if u is None else f"{_fmt(u['cost'])} ({u['status']}, {u['expanded_nodes']} exp)"
        py = row.get("python_engine")
        py_text = "-" if py is None else f"{py['planning_time_s']:.3f}" + ("" if py["same_search"] else " (DIFFERENT)")
        lines.append(
            f"| {row['env']} | {row['scenario']} | {row['task']} | {_fmt(o['cost'])} | {o['expanded_nodes']} | "
            f"{o['planning_time_s']:.3f} | {_fmt(o.get('cpu_time_s'))} | {py_text} | {_fmt(p['cost'])} | "
            f"{_fmt(p['expanded_nodes'])} | "
            f"{_fmt(p['planning_time_s'])} | {base_exp} | {base_time} | {ratio} | {speed} | {cpu_speed} | {uniform} |")
    total = sum(r["ours"]["planning_time_s"] for r in rows)
    lines += ["", f"Total planning time of the {len(rows)} cases: {total:.2f} s (paper: about 270 s)."]
    python_rows = [r["python_engine"] for r in rows if "python_engine" in r]
    if python_rows:
        python_total = sum(p["planning_time_s"] for p in python_rows)
        same = sum(p["same_search"] for p in python_rows)
        lines.append(f"The same {len(python_rows)} searches on the pure-Python engine: {python_total:.2f} s "
                     f"({python_total / max(total, 1e-9):.1f}x the compiled engine); identical expansions and "
                     f"costs in {same} of {len(python_rows)} cases.")
    peaks = [r["baseline"].get("peak_rss_mb") for r in rows if "baseline" in r]
    if peaks and peaks[-1] is not None:
        lines.append(f"Peak resident memory of the process (baseline included): {max(peaks):.0f} MB.")
    lines.append("")
    lines += _targets(rows, total)
    return "\n".join(lines)


def _targets(rows, total) -> list:
    """The issue's targets, each checked against this run (met / NOT met, with the numbers)."""
    def verdict(ok):
        return "met" if ok else "NOT met"

    feasible = [r for r in rows if r["ours"]["status"] == "succeeded"]
    infeasible = [r for r in rows if r["ours"]["status"] == "infeasible"]
    lines = ["Targets of issue 4 against this run:", "",
             f"* all 12 cases under 5 s together: {len(rows)} cases took {total:.2f} s, "
             f"{verdict(total < 5.0 and len(rows) == 12)}"]
    ratios, cpu_ratios = [], []
    for r in feasible:
        b = r.get("baseline")
        if b is None:
            continue
        ratios.append((b["planning_time_s"] / max(r["ours"]["planning_time_s"], 1e-9),
                       b["expanded_nodes"] / max(r["ours"]["expanded_nodes"], 1), b["budget_exhausted"]))
        if b.get("cpu_time_s") and r["ours"].get("cpu_time_s"):
            cpu_ratios.append(b["cpu_time_s"] / max(r["ours"]["cpu_time_s"], 1e-9))
    if ratios:
        worst_t, worst_e = min(t for t, _, _ in ratios), min(e for _, e, _ in ratios)
        bound = " (lower bounds: the baseline exhausted its budget)" if all(x for _, _, x in ratios) else ""
        fast = sum(t >= 20 for t, _, _ in ratios)
        few = sum(e >= 10 for _, e, _ in ratios)
        lines.append(f"* >= 20x faster than the baseline (wall clock): {fast} of {len(ratios)} cases, smallest ratio "
                     f"{worst_t:.2f}{bound}, {verdict(worst_t >= 20)}")
        if cpu_ratios:
            lines.append(f"* >= 20x faster than the baseline (process CPU time, insensitive to other jobs on the "
                         f"machine): {sum(t >= 20 for t in cpu_ratios)} of {len(cpu_ratios)} cases, smallest "
                         f"ratio {min(cpu_ratios):.2f}{bound}, {verdict(min(cpu_ratios) >= 20)}")
        lines.append(f"* >= 10x fewer expansions: {few} of {len(ratios)} cases, smallest ratio "
                     f"{worst_e:.2f}{bound}, {verdict(worst_e >= 10)}")
    if infeasible:
        slowest = max(r["ours"]["planning_time_s"] for r in infeasible)
        lines.append(f"* infeasible cases under 50 ms: slowest {1000 * slowest:.1f} ms, {verdict(slowest < 0.05)}")
    gaps = [(r["ours"]["cost"] / r["uniform_cost"]["cost"] - 1.0) for r in feasible
            if r.get("uniform_cost", {}).get("status") == "succeeded"]
    if gaps:
        text = ", ".join(f"{100 * g:+.2f} %" for g in gaps)
        above, spread = max(gaps), max(abs(g) for g in gaps)
        lines.append(f"* cost vs uniform cost on the same lattice (env1): {text}. Never more than "
                     f"{100 * max(above, 0.0):.2f} % costlier: {verdict(above <= 0.01)}; |gap| <= 1 %: "
                     f"{verdict(spread <= 0.01)} (a negative gap means A* found a cheaper plan than "
                     f"uniform cost: both keep the first state expanded per lattice cell, so neither is "
                     f"exactly optimal, docs/planner.md)")
    return lines + [""]


if __name__ == "__main__":
    raise SystemExit(main())
