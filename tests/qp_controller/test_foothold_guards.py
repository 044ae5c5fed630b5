"""Guards that keep a near miss from becoming a fall."""

import numpy as np
import pytest

from qp_controller.foot_placement import (
    PlacementLimits,
    clamp_to_reach,
    guarded_nominal,
    keep_on_level,
    lateral_offset_m,
    level_admissible,
    search_admissible,
)
from qp_controller.gait.touchdown import touchdown_accepted


def step_down(x, y):
    """A 0.15 m tread for x < 1.0, ground beyond."""
    return 0.15 if x < 1.0 else 0.0


def test_a_foothold_next_to_the_riser_it_stepped_off_is_moved_along_the_heading():
    admissible = level_admissible(step_down, 0.0, edge_margin_m=0.06)
    nominal = np.array([1.03, 0.2])
    assert not admissible(nominal)
    found = search_admissible(nominal, 0.0, admissible)
    assert found == pytest.approx([1.06, 0.2])


def test_keep_on_level_never_returns_an_inadmissible_nominal_as_is():
    admissible = level_admissible(step_down, 0.0, edge_margin_m=0.06)
    nominal, target = np.array([1.03, 0.2]), np.array([1.01, 0.25])
    kept = keep_on_level(nominal, target, 0.0, step_down, heading_rad=0.0)
    assert admissible(kept)
    assert not np.allclose(kept, nominal)


def test_a_crossed_nominal_is_moved_to_its_own_side_before_the_reach_box_sees_it():
    limits = PlacementLimits()
    stance, heading = np.array([0.0, 0.0]), 0.0
    # Left foot planned 6 cm to the right of the right stance foot (a crossed step).
    crossed = np.array([0.3, -0.06])
    guarded = guarded_nominal(crossed, stance, heading, True, None, limits)
    assert guarded.was_crossed and guarded.found
    assert lateral_offset_m(guarded.xy, stance, heading, True) >= limits.min_nominal_lateral_m
    # The guarded nominal is inside the (widened) reach box: the clamp does not move it.
    clamped = clamp_to_reach(guarded.xy, stance, heading, True, limits, nominal_xy=guarded.xy)
    assert clamped == pytest.approx(guarded.xy)


def test_a_nominal_with_no_admissible_point_near_it_is_reported_not_found():
    guarded = guarded_nominal(np.array([0.3, 0.2]), np.zeros(2), 0.0, True, lambda xy: False, PlacementLimits())
    assert not guarded.found and guarded.was_inadmissible
    assert guarded.xy == pytest.approx([0.3, 0.2])


def test_an_admissible_uncrossed_nominal_is_kept_exactly():
    nominal = np.array([0.3, 0.2])
    guarded = guarded_nominal(nominal, np.zeros(2), 0.0, True, lambda xy: True, PlacementLimits())
    assert guarded.xy is nominal and guarded.moved_m == 0.0


def test_a_contact_on_an_edge_above_the_target_level_is_not_a_touchdown():
    # The env1 fall: contact at z = 0.310 on a tread edge, target 0.16 (the next tread down).
    assert not touchdown_accepted(True, 0.7, 0.310, 0.16, 0.7, 0.03)
    assert touchdown_accepted(True, 0.7, 0.165, 0.16, 0.7, 0.03)
    assert not touchdown_accepted(True, 0.6, 0.16, 0.16, 0.7, 0.03)
    assert not touchdown_accepted(False, 0.9, 0.16, 0.16, 0.7, 0.03)
