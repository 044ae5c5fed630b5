"""Closed-loop walking in real PyBullet (DIRECT) with the real QP controller (issue 5 (a), (b))."""

from ltl_locomotion.walk import flat_scenario, run_scenario, stairs_scenario


def test_flat10_walks_ten_steps_without_falling():
    result = run_scenario(flat_scenario())
    assert not result.fell, result.fall_detail
    assert result.steps_completed == 10
    assert result.safe_command_ticks == 0
    # Step-to-step feedback moves the feet off the plan; they must stay near it.
    assert result.foot_error_max_m < 0.2


def test_stairs4_climbs_all_four_stairs_without_falling():
    result = run_scenario(stairs_scenario())
    assert not result.fell, result.fall_detail
    assert result.steps_completed == result.steps_planned == 8
    assert result.safe_command_ticks == 0
    assert result.foot_error_max_m < 0.25
