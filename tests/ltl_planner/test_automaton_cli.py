"""CLI ``python -m ltl_planner.automaton``, run as a subprocess."""

import subprocess
import sys

EQ5 = "F red & F G yellow & G !green"


def run_cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "ltl_planner.automaton", *args],
        capture_output=True, text=True, timeout=60, check=False,
    )


def test_prints_states_levels_and_symbolic_edges():
    result = run_cli(EQ5)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "states: 4  initial: 0  accepting: [3]  sinks: [1]  levels: 2" in out
    assert "state 0: initial  level=1" in out
    assert "state 1: sink  level=-" in out
    assert "state 3: accepting  level=0" in out
    assert "  -> 3  [!green & red & yellow]" in out
    assert "  -> 1  [green]" in out


def test_syntax_error_exits_2_with_one_message():
    result = run_cli("F (a & b")
    assert result.returncode == 2
    assert result.stdout == ""
    assert result.stderr == (
        "error: expected ')' at column 9\n"
        "    F (a & b\n"
        "            ^\n"
        "the '(' at column 3 is not closed\n"
    )
    assert "Traceback" not in result.stderr


def test_limit_error_exits_2():
    # "a, then b 15 steps later" remembers 15 letters: 2^15 states.
    result = run_cli("F (a & " + "X " * 15 + "b)")
    assert result.returncode == 2
    assert "needs 20001 automaton states or more, above the limit of 20000" in result.stderr
    assert "Traceback" not in result.stderr


def test_unsatisfiable_is_reported_and_exits_1():
    result = run_cli("F a & G !a")
    assert result.returncode == 1
    assert "UNSATISFIABLE" in result.stdout
    assert "is unsatisfiable on finite traces" in result.stderr


def test_dot_and_hoa_outputs():
    dot = run_cli(EQ5, "--dot")
    assert dot.returncode == 0
    assert dot.stdout.startswith("digraph dfa {")
    assert '0 -> 3 [label="!green & red & yellow"];' in dot.stdout
    hoa = run_cli(EQ5, "--hoa")
    assert hoa.returncode == 0
    assert hoa.stdout.startswith("HOA: v1\n")
    assert 'AP: 3 "green" "red" "yellow"' in hoa.stdout
    assert 'State: 3 "level 0" {0}' in hoa.stdout
    assert hoa.stdout.endswith("--END--\n")


def test_png_without_graphviz_names_the_package(tmp_path):
    env_path = str(tmp_path)  # an empty PATH: no 'dot' can be found
    result = subprocess.run(
        [sys.executable, "-m", "ltl_planner.automaton", EQ5, "--png", str(tmp_path / "a.png")],
        capture_output=True, text=True, timeout=60, check=False, env={"PATH": env_path},
    )
    assert result.returncode == 1
    assert "--png needs Graphviz's 'dot' program" in result.stderr
    assert "apt-get install graphviz" in result.stderr
