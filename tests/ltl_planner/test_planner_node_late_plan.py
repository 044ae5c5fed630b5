"""planner_node does not publish a plan that comes after its step boundary: it re-plans, then fails by name.

A real planner_node process over real DDS, on a simulation clock this test drives: a latched
StepBoundary ahead on that clock makes a task a mid-walk re-plan (docs/preemption.md). With
late_plan_margin_s larger than any planning time every plan is "too late", so the node must re-plan
max_late_replans times from the newest boundary and then answer `failed`, naming the fix, and must
never publish one of the late plans.
"""

import sys
import time
from pathlib import Path

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from ltl_locomotion_msgs.msg import FootstepPlan, StepBoundary

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ltl_locomotion"))
from graph_test_processes import TEST_WORLD, TaskClient, launcher, private_domain_id  # noqa: E402

TASK = "F red & F G yellow & G !obs"
PLANNER_READY = r"\[planner_node-\d+\] .*waiting for tasks on /task"


@pytest.fixture
def late_planner():
    domain_id = private_domain_id(91)
    process = launcher(["--env", TEST_WORLD, "--nodes", "planner_node",
                        "--param", "planner_node.late_plan_margin_s:=1000.0",
                        "--param", "planner_node.max_late_replans:=2"], domain_id)
    client = None
    try:
        process.wait_for_line(PLANNER_READY, timeout_s=30)
        client = TaskClient(domain_id)
        yield process, client
    finally:
        if client is not None:
            client.close()
        process.kill_tree()


def test_a_plan_later_than_its_step_boundary_is_replanned_then_failed_with_the_fix(late_planner):
    process, client = late_planner
    node = client.node
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    clock_publisher = node.create_publisher(Clock, "/clock", 10)
    boundary_publisher = node.create_publisher(StepBoundary, "/controller/step_boundary", latched)
    plans = []
    node.create_subscription(FootstepPlan, "/plan/footsteps", plans.append, latched)
    boundary = StepBoundary(task="walk in progress", touchdown_index=4, touchdown_time_s=12.0, stance_foot=0,
                            heading_rad=0.0, com_height_m=0.65, com_speed_mps=0.5)
    boundary.header.frame_id = "world"
    boundary.stance_position.x, boundary.stance_position.y = 1.0, 1.1
    boundary.other_position.x, boundary.other_position.y = 0.8, 0.9
    boundary_publisher.publish(boundary)
    clock = Clock()
    clock.clock.sec = 10
    client.wait_for_planner(timeout_s=60)
    # /clock is best effort for late joiners: keep it ticking while the planner works.
    deadline = time.monotonic() + 60
    client.send(TASK)
    final = None
    while final is None and time.monotonic() < deadline:
        clock_publisher.publish(clock)
        time.sleep(0.02)
        final = next((m for _, m in client.statuses if m.task == TASK and m.state != "planning"), None)
    assert final is not None, [(m.state, m.detail) for _, m in client.statuses]
    planning = [m.detail for _, m in client.statuses if m.task == TASK and m.state == "planning"]
    assert "from step boundary 4 of the walk" in planning[0]
    assert [("re-plan 1 of 2" in d, "re-plan 2 of 2" in d) for d in planning[1:]] == [(True, False), (False, True)]
    assert all("less than late_plan_margin_s = 1000.0 s before that touchdown" in d for d in planning[1:])
    assert final.state == "failed"
    assert "after 2 re-plan(s) (max_late_replans = 2); fix: raise controller_node's replan_lead_s" in final.detail
    assert plans == []  # no late plan was ever published
