"""bench.graph_profile: /proc counters of real processes, and one real recorded graph run profiled."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

from bench.graph_profile import descendants, read_process_counters, role_of

REPOSITORY = Path(__file__).resolve().parents[2]


def test_process_counters_grow_with_cpu_work():
    before = read_process_counters(os.getpid())
    deadline = time.process_time() + 0.3
    while time.process_time() < deadline:
        pass
    after = read_process_counters(os.getpid())
    assert after.user_s + after.system_s >= before.user_s + before.system_s + 0.2
    assert after.voluntary >= before.voluntary


def test_an_exited_process_has_no_counters():
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    assert read_process_counters(child.pid) is None


def test_descendants_and_roles_come_from_the_process_tree():
    # A grandchild whose command line names sim_node (the role a graph's simulator gets); the child's own
    # command line only spells it in two halves.
    script = ("import subprocess, sys; p = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(30)', "
              "'sim_' + 'node']); print(p.pid, flush=True); p.wait()")
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    try:
        grandchild = int(child.stdout.readline())
        tree = descendants(os.getpid())
        assert child.pid in tree and grandchild in tree
        # Until its interpreter has exec'd (twice: the ROS wheels' bootstrap re-executes it), the
        # grandchild's command line is its parent's: wait for it rather than read it once.
        deadline = time.monotonic() + 30.0
        while role_of(grandchild) != "sim_node" and time.monotonic() < deadline:
            time.sleep(0.05)
        assert role_of(grandchild) == "sim_node"
        assert role_of(child.pid) is None
    finally:
        subprocess.run(["pkill", "-P", str(child.pid)], check=False)
        child.wait(timeout=30)


def test_a_real_graph_run_is_broken_down_per_tick_and_per_process(tmp_path):
    environment = {key: value for key, value in os.environ.items() if key != "ROS_DOMAIN_ID"}
    result = subprocess.run(
        [sys.executable, "-m", "bench.graph_profile", "--env", "test_small", "--formula", "F red & F G yellow & G !obs",
         "--sim-seconds", "1.5", "--skip-seconds", "0.3", "--keep", str(tmp_path), "--json"],
        cwd=REPOSITORY, env=environment, capture_output=True, text=True, timeout=600, check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    report = json.loads(result.stdout.strip().splitlines()[-1])
    path = report["tick_path"]
    assert path["ticks"] > 500
    # The four parts are the whole tick: their means add up to the mean wall time per tick.
    assert abs(sum(path["mean_parts_ms"].values()) - path["wall_per_tick_mean_ms"]) < 1e-6
    assert path["controller_tick_ms"] > path["qp_solve_ms"] > 0.0
    roles = {entry["role"]: entry for entry in report["processes"]}
    assert {"sim_node", "controller_node", "recorder"} <= set(roles)
    assert roles["sim_node"]["user_ms"] > 0.0 and roles["controller_node"]["user_ms"] > 0.0
    assert path["state_topics"] == ["/sim/state"]
    assert "critical path of one tick" in result.stdout
