"""The take-loop nodes' main: a stopping node waits for its subscribers' acknowledgements first."""

import sys
from pathlib import Path

import rclpy
from rclpy.context import Context
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from ltl_locomotion.node_main import flush_publishers

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import private_domain_id  # noqa: E402


def test_flush_waits_for_a_subscriber_that_never_spins_and_names_nothing_left():
    context = Context()
    rclpy.init(context=context, domain_id=private_domain_id(90))
    try:
        node = rclpy.create_node("flush_test", context=context)
        reliable = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        publisher = node.create_publisher(String, "/flush_test", reliable)
        best_effort = node.create_publisher(String, "/flush_test_best_effort",
                                            QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
        # Received by DDS (and acknowledged) without an executor: what a recorder's reader does.
        node.create_subscription(String, "/flush_test", lambda _message: None, reliable)
        while publisher.get_subscription_count() < 1:
            rclpy.spin_once(node, timeout_sec=0.05)
        for index in range(500):
            publisher.publish(String(data=f"sample {index}"))
        best_effort.publish(String(data="nobody listens"))
        assert flush_publishers(node, timeout_s=30.0) == []
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
