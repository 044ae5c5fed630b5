"""The launcher's watcher: the run's real-time factor is the whole walk's, not the last period's."""

import sys
from pathlib import Path

import pytest
import rclpy
from builtin_interfaces.msg import Time
from std_msgs.msg import Header

from ltl_locomotion import launch_watch_node
from ltl_locomotion.launch_watch_node import LaunchWatchNode
from ltl_locomotion_msgs.msg import SimDiagnostics

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import private_domain_id  # noqa: E402


def _diagnostics(tick: int, period_factor: float) -> SimDiagnostics:
    return SimDiagnostics(header=Header(stamp=Time(sec=tick // 1000, nanosec=(tick % 1000) * 1_000_000)), tick=tick,
                          real_time_factor=period_factor)


def test_the_real_time_factor_runs_from_the_first_stepped_tick(monkeypatch):
    rclpy.init(domain_id=private_domain_id(91))
    try:
        node = LaunchWatchNode(None)
        wall_s = iter([100.0, 101.0, 140.0, 141.0])
        monkeypatch.setattr(launch_watch_node.time, "monotonic", lambda: next(wall_s))
        node._on_sim_diagnostics(_diagnostics(0, 0.0))  # tick 0, republished while waiting: not the start
        node._on_sim_diagnostics(_diagnostics(100, 0.5))
        # 4.9 s simulated in 39 s of wall time, while the last period alone reported 2.0.
        node._on_sim_diagnostics(_diagnostics(5000, 2.0))
        observation = node.observation()
        assert observation.real_time_factor == pytest.approx(4.9 / 39.0)
        assert observation.sim_time_s == pytest.approx(5.0)
        node.destroy_node()
    finally:
        rclpy.shutdown()
