"""sim_node and controller_node refuse an unknown ``gait`` at start: exit 2 naming the parameter and
the allowed values; the shipped parameter files give both nodes the same gait."""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import REPOSITORY, private_domain_id, ros_environment  # noqa: E402

NODES = [("sim_node", "sim_bridge.sim_node", "controller_node"),
         ("controller_node", "qp_controller.controller_node", "sim_node")]


@pytest.mark.parametrize(("node", "module", "other"), NODES, ids=[n[0] for n in NODES])
def test_an_unknown_gait_exits_2_naming_the_parameter_and_the_gaits(tmp_path, node, module, other):
    params = tmp_path / f"{node}.yaml"
    params.write_text(f"{node}:\n  ros__parameters:\n    gait: walking\n")
    result = subprocess.run(
        [sys.executable, "-m", module, "--ros-args", "-r", f"__node:={node}", "--params-file", str(params)],
        env=ros_environment(private_domain_id(92)), cwd=REPOSITORY, capture_output=True, text=True, timeout=60,
    )
    assert result.returncode == 2, result.stderr[-2000:]
    assert (f"{node}: cannot start: {params} (or a -p override): key '{node}.ros__parameters.gait': expected a "
            f"string in {{robot_paced, as_planned}}, got 'walking'; fix: one of robot_paced, as_planned, as "
            f"{other}'s gait" in result.stderr), result.stderr[-2000:]
    assert "Traceback" not in result.stderr


def test_the_shipped_parameter_files_give_both_nodes_one_gait():
    gaits = {node: yaml.safe_load((REPOSITORY / "config" / "params" / f"{node}.yaml").read_text())[node][
        "ros__parameters"]["gait"] for node in ("sim_node", "controller_node")}
    assert gaits["sim_node"] == gaits["controller_node"], gaits
