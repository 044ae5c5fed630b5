"""Suite-wide set-up: the whole test process talks on a ROS domain of its own.

Tests that start rclpy in-process (recorder, replay, Foxglove bridge, DDS message tests) use the
environment's ROS_DOMAIN_ID; leasing one here, before any test module initialises rclpy, keeps
them off a user's graph (domain 0 or whatever the shell set) and off a second suite run beside
this one. Graph tests lease a further domain per graph (graph_test_processes.private_domain_id).
"""

import os

from ltl_locomotion.ros_domain import lease_free_domain

_SESSION_LEASE = []


def pytest_configure(config):
    lease = lease_free_domain()
    _SESSION_LEASE.append(lease)
    os.environ["ROS_DOMAIN_ID"] = str(lease.domain_id)
    # Discovery stays on this machine: no multicast to the network, and it is quick.
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"


def pytest_report_header(config):
    return f"ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID')} (leased for this test process)"
