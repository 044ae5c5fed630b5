"""Pushes during walking (real PyBullet DIRECT): a small one is ridden out, a huge one is
detected as a fall with its reason, and the Push arithmetic gives exactly the impulse asked for."""

import numpy as np
import pytest

from bench.disturbed_walk import run_disturbed
from sim_bridge.disturbance import LATERAL_IN_WORLD, DisturbanceError, Push


def test_push_force_integrates_to_the_impulse_over_its_ticks():
    push = Push(np.array([0.0, 5.0, 0.0]), start_time_s=1.5, duration_s=0.1)
    forces = np.array([push.force_at_tick(tick) for tick in range(1400, 1700)])
    assert np.count_nonzero(forces[:, 1]) == 100
    np.testing.assert_allclose(forces.sum(axis=0) * 1e-3, [0.0, 5.0, 0.0], rtol=1e-12)
    assert push.force_at_tick(1499)[1] == 0.0
    assert push.force_at_tick(1500)[1] == 50.0
    assert push.force_at_tick(1600)[1] == 0.0


def test_push_rejects_a_zero_duration_naming_the_rule():
    with pytest.raises(DisturbanceError, match=r"Push.duration_s = 0.0 violates duration_s >= time_step_s = 0.001"):
        Push(np.array([1.0, 0.0, 0.0]), 1.0, duration_s=0.0)


def test_small_lateral_push_is_survived():
    result = run_disturbed(push=Push(3.0 * LATERAL_IN_WORLD, 1.5), end_time_s=3.0)
    assert not result.fell, result.fall_detail
    assert result.sim_time_s >= 3.0
    assert result.steps_completed >= 5


def test_huge_lateral_push_is_reported_as_a_fall_and_the_run_stops():
    result = run_disturbed(push=Push(80.0 * LATERAL_IN_WORLD, 1.5), end_time_s=3.0)
    assert result.fell
    assert result.fall_detail.startswith("t=")
    assert any(reason in result.fall_detail for reason in ("base tilt", "base height", "non-foot contact"))
    assert result.sim_time_s < 3.0
