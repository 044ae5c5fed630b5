"""planar_distance: the scalar top-view tests of the foothold rules and the turn bound."""

import math
import random

import pytest

from ltl_planner.environment.planar_distance import (
    point_box_distance,
    point_in_quad,
    point_segment_distance,
    quad_bounds,
    quad_box_distance,
    ray_hits_box,
    segment_box_distance,
    segment_hits_box,
)

BOX = (1.0, 1.0, 2.0, 3.0)  # x0, y0, x1, y1 [m]


def test_point_box_distance_is_zero_inside_and_euclidean_outside():
    assert point_box_distance(1.5, 2.0, *BOX) == 0.0
    assert point_box_distance(0.0, 2.0, *BOX) == 1.0
    assert point_box_distance(5.0, 7.0, *BOX) == 5.0  # to the corner (2, 3): 3-4-5


@pytest.mark.parametrize(("segment", "hits"), [
    ((0.0, 0.0, 3.0, 4.0), True),      # crosses the box
    ((0.0, 1.0, 1.0, 1.0), True),      # ends on its edge (closed box)
    ((0.0, 0.0, 0.9, 5.0), False),     # passes left of it
    ((1.5, 0.0, 1.5, 0.5), False),     # vertical, stops short
    ((1.5, 0.0, 1.5, 1.0), True),      # vertical, ends on the edge
])
def test_segment_hits_box(segment, hits):
    assert segment_hits_box(*segment, *BOX) is hits


def test_a_ray_meets_what_lies_ahead_of_it_only():
    assert ray_hits_box(0.0, 2.0, 1.0, 0.0, *BOX)
    assert not ray_hits_box(0.0, 2.0, -1.0, 0.0, *BOX)
    assert not ray_hits_box(0.0, 0.0, 1.0, 0.0, *BOX)  # parallel to the box's bottom, below it
    assert ray_hits_box(0.0, 0.0, 1.0, 1.0, *BOX)       # through the corner (1, 1)


def _sampled_segment_box_distance(ax, ay, bx, by, box, samples=2001):
    return min(point_box_distance(ax + (bx - ax) * k / (samples - 1), ay + (by - ay) * k / (samples - 1), *box)
               for k in range(samples))


def test_segment_box_distance_matches_a_dense_sampling_of_the_segment():
    rng = random.Random(7)
    for _ in range(200):
        ax, ay, bx, by = (rng.uniform(-2.0, 5.0) for _ in range(4))
        exact = segment_box_distance(ax, ay, bx, by, *BOX)
        sampled = _sampled_segment_box_distance(ax, ay, bx, by, BOX)
        # Sampling can only overestimate, by at most half a sample spacing.
        spacing = math.hypot(bx - ax, by - ay) / 2000
        assert exact <= sampled + 1e-12
        assert sampled - exact <= spacing, (ax, ay, bx, by, exact, sampled)


def test_point_segment_distance_of_a_degenerate_segment_is_the_point_distance():
    assert point_segment_distance(3.0, 4.0, 0.0, 0.0, 0.0, 0.0) == 5.0
    assert point_segment_distance(1.0, 1.0, 0.0, 0.0, 2.0, 0.0) == 1.0


def test_quad_box_distance_is_zero_when_the_box_is_inside_the_quad_and_the_edge_distance_outside():
    big = (0.0, 0.0, 4.0, 0.0, 4.0, 4.0, 0.0, 4.0)
    assert quad_bounds(big) == (0.0, 0.0, 4.0, 4.0)
    assert point_in_quad(2.0, 2.0, big) and not point_in_quad(5.0, 2.0, big)
    assert quad_box_distance(big, *BOX) == 0.0
    small = (3.0, 1.0, 4.0, 1.0, 4.0, 2.0, 3.0, 2.0)
    assert quad_box_distance(small, *BOX) == 1.0
