import pytest

from ltl_locomotion.walk import flat_scenario, run_scenario, stairs_scenario


@pytest.mark.xfail(strict=True, reason="issue 5 not met yet: the robot falls (see docs/robot_and_control.md)")
def test_flat10_walks_without_falling():
    result = run_scenario(flat_scenario())
    assert result.steps_completed == 10
    assert not result.fell, result.fall_detail


@pytest.mark.xfail(strict=True, reason="issue 5 not met yet: the robot falls on the stairs")
def test_stairs4_climbs_without_falling():
    result = run_scenario(stairs_scenario())
    assert result.steps_completed == result.steps_planned
    assert not result.fell, result.fall_detail
