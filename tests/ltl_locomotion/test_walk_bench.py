"""walk_bench: task selection, the per-run row, and one real graph run whose plan is refused
(reported as a run with 0 steps, not skipped)."""

import math

import pytest

from ltl_locomotion import walk_bench
from ltl_locomotion.walk_bench import BenchArgumentError, BenchRun, format_row, parse_tasks, totals

TASKS = {"phi1": "F blue", "phi2": "F red"}
ENVIRONMENTS = ["env1", "env2", "test_small"]


def test_tasks_are_env_task_pairs_checked_against_the_config():
    assert parse_tasks("env1:phi1, env2:phi2", TASKS, ENVIRONMENTS) == [("env1", "phi1"), ("env2", "phi2")]
    with pytest.raises(BenchArgumentError, match=r"'env1': must be ENV:TASK such as env1:phi1"):
        parse_tasks("env1", TASKS, ENVIRONMENTS)
    with pytest.raises(BenchArgumentError, match=r"environment 'env9' is not in config/environments \(env1, env2, "
                                                 r"test_small\); fix: use one of them"):
        parse_tasks("env9:phi1", TASKS, ENVIRONMENTS)
    with pytest.raises(BenchArgumentError, match=r"task 'phi3' is not in config/tasks.yaml \(phi1, phi2\)"):
        parse_tasks("env1:phi3", TASKS, ENVIRONMENTS)


def _run(**changes) -> BenchRun:
    values = dict(environment="env1", task="phi1", run=1, outcome="FELL (x)", exit_code=1, plan_status="succeeded",
                  steps_walked=84, robot_steps_planned=108, planner_steps=55, fell=True, fall_detail="x",
                  verdict="pending", sim_time_s=34.2,
                  wall_time_s=180.0, safe_command_ticks=3, safe_command_ticks_total=40, missed_commands=0,
                  min_leg_terrain_distance_m=-0.002,
                  closest_leg_link="left_shank", min_swing_clearance_m=0.006, min_landed_edge_distance_m=0.05,
                  max_dcm_error_m=0.96, bag="b.mcap", log="b.log")
    values.update(changes)
    return BenchRun(**values)


def test_a_row_shows_the_fall_and_the_distances_in_millimetres():
    row = format_row(_run())
    assert row.split()[:6] == ["env1", "phi1", "1", "84/108", "true", "pending"]
    assert " -2 " in row and row.endswith("FELL (x)")
    assert format_row(_run(min_leg_terrain_distance_m=math.nan)).split()[10] == "-"


def test_totals_count_against_the_target():
    runs = [_run(), _run(fell=False, verdict="satisfied", safe_command_ticks=0, min_leg_terrain_distance_m=0.03),
            _run(plan_status="infeasible", steps_walked=0, fell=False, safe_command_ticks=0,
                 min_leg_terrain_distance_m=math.nan)]
    assert totals(runs) == {"runs": 3, "satisfied": 1, "falls": 1, "no_plan": 1, "safe_command_ticks": 3,
                            "min_leg_terrain_distance_m": -0.002}
    assert _run(max_dcm_error_m=math.nan).as_json()["max_dcm_error_m"] is None


def test_a_task_the_planner_refuses_is_a_reported_run_of_zero_steps(tmp_path, capsys):
    # test_small has no blue region: phi1 names it, so the planner rejects the task.
    code = walk_bench.main(["--runs", "1", "--tasks", "test_small:phi1", "--timeout", "5", "--plan-timeout", "60",
                            "--out", str(tmp_path), "--json"])
    lines = capsys.readouterr().out.splitlines()
    assert code == 1
    row = lines[1]
    assert row.split()[:5] == ["test_small", "phi1", "1", "0/0", "false"], row
    assert "PLANNER REJECTED" in row and "blue" in row, row
    assert lines[2].startswith("satisfied 0/1, falls 0, no plan 1"), lines[2]
    assert (tmp_path / "test_small_phi1_run1.mcap").exists()
