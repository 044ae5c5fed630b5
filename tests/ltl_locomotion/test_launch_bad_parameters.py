"""Each node started on a bad ROS parameter file exits 2 naming file, key and fix, before it starts."""

import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import REPOSITORY, private_domain_id, ros_environment  # noqa: E402

CASES = [
    ("sim_node", "sim_bridge.sim_node", "command_timeout_s: fast", "expected a number, got 'fast'; fix: a wall-clock"),
    ("sim_node", "sim_bridge.sim_node", "max_consecutive_missed_commands: 0", "expected an integer >= 1, got 0"),
    ("controller_node", "qp_controller.controller_node", "diagnostics_stride: [1]", "expected an integer, got [1]"),
    ("task_monitor", "ltl_planner.task_monitor_node", "sample_stride: 1.5", "expected an integer, got 1.5"),
]


@pytest.mark.parametrize(("node", "module", "line", "expected"), CASES,
                         ids=[f"{case[0]}-{case[2].split(':')[0]}" for case in CASES])
def test_a_node_on_a_bad_params_file_exits_2_naming_file_key_and_fix(tmp_path, node, module, line, expected):
    params = tmp_path / f"{node}.yaml"
    params.write_text(f"{node}:\n  ros__parameters:\n    {line}\n")
    key = line.split(":")[0]
    result = subprocess.run(
        [sys.executable, "-m", module, "--ros-args", "-r", f"__node:={node}", "--params-file", str(params)],
        env=ros_environment(private_domain_id(80)), cwd=REPOSITORY, capture_output=True, text=True, timeout=60,
    )
    assert result.returncode == 2, result.stderr[-2000:]
    assert (f"{node}: cannot start: {params} (or a -p override): key '{node}.ros__parameters.{key}': {expected}"
            in result.stderr), result.stderr[-2000:]
    assert "Traceback" not in result.stderr
