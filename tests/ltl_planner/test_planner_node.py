"""planner_node's start for a task that arrives mid-walk, from a StepBoundary message."""

import pytest

from ltl_locomotion_msgs.msg import StepBoundary
from ltl_planner.planner_node import replan_start_from_boundary


@pytest.mark.parametrize("foot, line_y", [(0, 1.2), (1, 1.4)])
def test_the_start_is_on_the_com_line_beside_the_foot_that_lands(foot, line_y):
    boundary = StepBoundary(touchdown_index=5, touchdown_time_s=3.2, stance_foot=foot, heading_rad=0.0,
                            com_height_m=0.64, com_speed_mps=0.55)
    boundary.stance_position.x, boundary.stance_position.y = 2.0, 1.3
    start = replan_start_from_boundary(boundary)
    assert start.position_xy == pytest.approx((2.0, line_y))
    assert (start.heading_rad, start.com_height_m, start.com_speed_mps) == (0.0, 0.64, 0.55)
    assert (start.first_foot, start.touchdown_index) == (foot, 5)
    pose = start.start_pose()
    assert pose.position_xy == pytest.approx((2.0, line_y)) and pose.com_velocity_mps == 0.55
