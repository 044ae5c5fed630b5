"""Every command README.md shows runs from the venv's bin/ as a user types it.

The commands are read from README.md itself (its indented code blocks and `inline code`) and from
the Makefile's recipes, so the documentation, the Makefile and setup.py's entry points cannot drift
apart: a command README shows must be installed, an installed console script must be in README,
and each answers ``--help`` with its usage. The children get a user's environment: no
LD_LIBRARY_PATH and no bootstrap marker of the ROS wheels' re-exec, run from outside the checkout.
"""

import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from importlib import metadata
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[2]
BIN = Path(sys.prefix) / "bin"
# Package and interface names README also writes in code, not commands.
NOT_COMMANDS = {"ltl_locomotion", "ltl_locomotion_msgs", "ltl_planner", "ltl_share"}
# A command's --help imports rclpy, pinocchio or pybullet: seconds on a busy machine, never minutes.
HELP_TIMEOUT_S = 120


def _console_scripts() -> set:
    return {entry.name for entry in metadata.distribution("ltl_locomotion").entry_points
            if entry.group == "console_scripts"}


def _readme_code() -> str:
    """README's indented code lines and `inline code`, joined."""
    text = (REPOSITORY / "README.md").read_text(encoding="utf-8")
    blocks = [line for line in text.splitlines() if line.startswith("    ")]
    inline = re.findall(r"`([^`\n]+)`", text)
    return "\n".join(blocks + inline)


def _readme_commands(scripts: set) -> set:
    """Commands README shows: every ltl_* word in code, and every console script name it uses."""
    code = _readme_code()
    words = set(re.findall(r"(?<![\w/.-])(?:\.venv/bin/)?([a-z][a-z0-9_]*)", code))
    named = {word for word in words if word.startswith("ltl_")} - NOT_COMMANDS
    return named | (words & scripts)


def _user_environment() -> dict:
    environment = {key: value for key, value in os.environ.items()
                   if key not in ("LD_LIBRARY_PATH", "_ROS_WHEELS_BOOTSTRAP_COMPLETE", "PYTHONPATH")}
    environment["PYTHONUNBUFFERED"] = "1"
    return environment


def _run(argv: list, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(argv, cwd=cwd, env=_user_environment(), capture_output=True, text=True,
                          timeout=HELP_TIMEOUT_S, stdin=subprocess.DEVNULL)


def test_every_command_readme_shows_is_installed_and_every_console_script_is_documented():
    scripts = _console_scripts()
    shown = _readme_commands(scripts)
    missing = sorted(name for name in shown if not (BIN / name).is_file())
    assert not missing, f"README shows {missing}, not in {BIN} after make setup"
    undocumented = sorted(scripts - shown)
    assert not undocumented, f"console scripts {undocumented} are installed but README.md never shows them"
    # The nodes and the tools the issue names are among them.
    assert {"ltl_launch", "ltl_send_task", "ltl_replay", "ltl_report", "ltl_walk", "ltl_automaton",
            "ltl_plan_bench", "ltl_plan_plot", "planner_node", "controller_node", "sim_node",
            "task_monitor"} <= shown


def test_every_executable_the_makefile_runs_is_installed():
    makefile = (REPOSITORY / "Makefile").read_text(encoding="utf-8")
    used = set(re.findall(r"\$\(VENV\)/bin/([A-Za-z0-9_.-]+)", makefile))
    assert "ltl_launch" in used and "ltl_report" in used, used
    missing = sorted(name for name in used if not (BIN / name).is_file())
    assert not missing, f"the Makefile runs {missing}, not in {BIN}"


def test_every_readme_command_answers_help_with_its_usage(tmp_path):
    commands = sorted(_readme_commands(_console_scripts()))
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = dict(zip(commands, pool.map(lambda name: _run([str(BIN / name), "--help"], tmp_path), commands)))
    failures = {name: (result.returncode, (result.stdout + result.stderr)[-600:])
                for name, result in results.items()
                if result.returncode != 0 or "usage: " not in result.stdout}
    assert not failures, failures
    # A node's help lists its parameters from its parameter file, defaults included.
    assert "timeout_s: 60.0" in results["planner_node"].stdout, results["planner_node"].stdout
    assert "gait:" in results["sim_node"].stdout, results["sim_node"].stdout


def test_ltl_automaton_translates_a_task_through_its_console_script(tmp_path):
    result = _run([str(BIN / "ltl_automaton"), "F a"], tmp_path)
    assert result.returncode == 0, result.stderr
    assert "states" in result.stdout.lower() and "a" in result.stdout, result.stdout


@pytest.mark.parametrize("bad", ["F a &"])
def test_ltl_automaton_names_a_syntax_error_and_exits_2(tmp_path, bad):
    result = _run([str(BIN / "ltl_automaton"), bad], tmp_path)
    assert result.returncode == 2, (result.returncode, result.stdout, result.stderr)
    assert "column" in result.stderr and "Traceback" not in result.stderr, result.stderr
