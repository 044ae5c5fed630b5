"""The project's own messages cross real DDS between two separate rclpy processes.

One process publishes a FootstepPlan (nested custom type with constants, arrays and a Header),
another subscribes and prints the fields it received as JSON; the test compares them with what was
sent. Both are plain `.venv/bin/python` processes, so this also checks that the interface package
is importable with no environment set by hand.
"""

import json
import os
import subprocess
import sys
import textwrap

import pytest

from ltl_locomotion.ros_domain import lease_free_domain

PUBLISHER = textwrap.dedent(
    """
    import select, sys, time, rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy
    from ltl_locomotion_msgs.msg import Footstep, FootstepPlan
    from geometry_msgs.msg import Point

    rclpy.init()
    node = rclpy.create_node("footstep_plan_publisher")
    qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pub = node.create_publisher(FootstepPlan, "/plan/footsteps", qos)
    plan = FootstepPlan(task="F red & F G yellow & G !green")
    plan.header.frame_id = "world"
    plan.header.stamp.sec, plan.header.stamp.nanosec = 12, 345000000
    for k in range(3):
        plan.footsteps.append(Footstep(
            position=Point(x=0.5 * k, y=(-0.1) ** k, z=0.125 * k),
            heading_rad=0.3 * k, foot=Footstep.LEFT if k % 2 else Footstep.RIGHT,
            start_time_s=0.7 * k, switch_time_s=0.7 * k + 0.35, end_time_s=0.7 * (k + 1),
            automaton_state=k))
    pub.publish(plan)
    # Transient local keeps the sample for a late subscriber; stay up until the test closes our
    # stdin (the subscriber has its message) or 30 s have passed.
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline and not select.select([sys.stdin], [], [], 0.0)[0]:
        rclpy.spin_once(node, timeout_sec=0.05)
    node.destroy_node()
    rclpy.shutdown()
    """
)

SUBSCRIBER = textwrap.dedent(
    """
    import json, sys, time, rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy
    from ltl_locomotion_msgs.msg import FootstepPlan

    rclpy.init()
    node = rclpy.create_node("footstep_plan_subscriber")
    received = []
    qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(FootstepPlan, "/plan/footsteps", received.append, qos)
    deadline = time.monotonic() + 20.0
    while not received and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    if not received:
        sys.exit("no FootstepPlan received within 20 s")
    m = received[0]
    print(json.dumps({
        "task": m.task, "frame_id": m.header.frame_id,
        "stamp": [m.header.stamp.sec, m.header.stamp.nanosec],
        "footsteps": [[f.position.x, f.position.y, f.position.z, f.heading_rad, f.foot,
                       f.start_time_s, f.switch_time_s, f.end_time_s, f.automaton_state]
                      for f in m.footsteps],
    }))
    node.destroy_node()
    rclpy.shutdown()
    """
)


@pytest.fixture
def ros_env():
    """Environment of a fresh process on a DDS domain of its own (no cross-talk with other tests)."""
    lease = lease_free_domain()
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(lease.domain_id)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    yield env
    lease.release()


def test_footstep_plan_fields_survive_dds_between_processes(ros_env):
    subscriber = subprocess.Popen(
        [sys.executable, "-c", SUBSCRIBER], env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    publisher = subprocess.Popen(
        [sys.executable, "-c", PUBLISHER],
        env=ros_env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    out, err = subscriber.communicate(timeout=40)
    publisher.communicate(input="", timeout=40)
    assert subscriber.returncode == 0, err
    assert publisher.returncode == 0
    got = json.loads(out.strip().splitlines()[-1])
    assert got["task"] == "F red & F G yellow & G !green"
    assert got["frame_id"] == "world"
    assert got["stamp"] == [12, 345000000]
    expected = [
        [0.5 * k, (-0.1) ** k, 0.125 * k, 0.3 * k, 0 if k % 2 else 1, 0.7 * k, 0.7 * k + 0.35, 0.7 * (k + 1), k]
        for k in range(3)
    ]
    assert got["footsteps"] == expected
