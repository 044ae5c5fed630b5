"""Closed-loop walking in real PyBullet (DIRECT) with the real QP controller (issue 5 (a), (b))."""

import pytest

from ltl_locomotion.walk import flat_scenario, run_scenario, stairs_scenario


def test_flat10_walks_ten_steps_without_falling():
    result = run_scenario(flat_scenario())
    assert not result.fell, result.fall_detail
    assert result.steps_completed == 10
    assert result.safe_command_ticks == 0
    # Step-to-step feedback moves the feet off the plan; they must stay near it.
    assert result.foot_error_max_m < 0.35


@pytest.mark.xfail(strict=True, reason="issue 5 not met yet: the robot falls on the stairs")
def test_stairs4_climbs_without_falling():
    result = run_scenario(stairs_scenario())
    assert result.steps_completed == result.steps_planned
    assert not result.fell, result.fall_detail
