"""The gait through the real graph (ltl_launch on test_small, private DDS domain): sim_node and
controller_node on different gaits are caught at the first plan, naming the fix; on one gait the
robot walks the robot-paced plan."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import TEST_WORLD, launcher, private_domain_id  # noqa: E402

TASK = "F G yellow & G !obs"


def test_different_gaits_on_sim_and_controller_are_refused_naming_the_fix():
    process = launcher(["--env", TEST_WORLD, "--task", TASK, "--param", "sim_node.gait:=robot_paced",
                        "--param", "controller_node.gait:=as_planned"], private_domain_id(93))
    try:
        line = process.wait_for_line(r"not walking the plan: the measured CoM .* m is (?P<offset>[0-9.]+) m from where "
                                     r"the simulator's reset for gait 'as_planned' puts it", timeout_s=90)
        assert float(line.group("offset")) > 0.02
        process.wait_for_line(r"fix: give sim_node and controller_node the same gait parameter", timeout_s=30)
        assert "stepping in lockstep" not in process.text()
    finally:
        process.kill_tree()


def test_one_robot_paced_gait_walks_the_plan_in_robot_steps():
    # 3 s of simulation: the initial double support and several 0.4 s steps.
    process = launcher(["--env", TEST_WORLD, "--task", TASK, "--until-done", "--timeout", "3",
                        "--param", "sim_node.gait:=robot_paced", "--param", "controller_node.gait:=robot_paced",
                        "--param", "sim_node.max_ticks:=3000"], private_domain_id(94))
    try:
        steps = process.wait_for_line(r"\[controller_node\]: plan for '[^']*': (?P<steps>\d+) steps", timeout_s=90)
        planned = process.wait_for_line(r"task 1 succeeded: plan of (?P<steps>\d+) steps", timeout_s=30)
        # Each planner step is split into robot steps (2 on one level).
        assert int(steps.group("steps")) > int(planned.group("steps"))
        process.wait_for_line(r"ltl_launch: (TIMEOUT|SATISFIED|FELL|VIOLATED)", timeout_s=120)
        assert "not walking the plan" not in process.text()
        assert "robot fell" not in process.text(), process.text()[-3000:]
    finally:
        process.kill_tree()
