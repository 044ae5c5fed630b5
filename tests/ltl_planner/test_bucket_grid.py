"""The bucket grid the search's fast paths share: bounds, box masks, the bucket of a point."""

from types import SimpleNamespace

import numpy as np

from ltl_planner.environment.geometry import AxisBox
from ltl_planner.search.bucket_grid import ROUNDING_PAD_M, BucketGrid

# A 2 m x 1 m world starting at (-1, 0): 4 x 2 buckets of 0.5 m.
WORLD = SimpleNamespace(bounds=AxisBox((-1.0, 0.0), (1.0, 1.0)))


def test_buckets_cover_the_world_grown_by_their_pad():
    grid = BucketGrid(WORLD, 0.5, pad_m=0.1)
    assert (grid.nx, grid.ny) == (4, 2)
    pad = 0.1 + ROUNDING_PAD_M
    assert np.isclose(grid.x0[0, 0], -1.0 - pad) and np.isclose(grid.x1[3, 0], 1.0 + pad)
    assert np.isclose(grid.y0[0, 1], 0.5 - pad) and np.isclose(grid.y1[0, 1], 1.0 + pad)
    x, y = grid.centres()
    assert np.allclose(x[:, 0], [-0.75, -0.25, 0.25, 0.75]) and np.allclose(y[0], [0.25, 0.75])


def test_a_point_just_below_the_origin_is_in_no_bucket():
    grid = BucketGrid(WORLD, 0.5)
    assert grid.index(-1.0, 0.0) == (0, 0)
    assert grid.index(0.99, 0.99) == (3, 1)
    # int() truncates towards zero: -1e-9 past the origin must not read bucket 0.
    assert grid.index(-1.0 - 1e-9, 0.2) is None
    assert grid.index(0.2, -1e-9) is None
    assert grid.index(1.0, 0.2) is None and grid.index(0.2, 1.0) is None


def test_masks_of_a_box_inside_one_bucket_and_across_two():
    grid = BucketGrid(WORLD, 0.5)
    small = AxisBox((0.1, 0.1), (0.2, 0.2))  # inside bucket (2, 0)
    assert np.argwhere(grid.meets(small)).tolist() == [[2, 0]]
    assert np.argwhere(grid.straddles(small)).tolist() == [[2, 0]]
    assert not grid.strictly_inside(small).any()
    wide = AxisBox((-2.0, -2.0), (0.3, 2.0))  # holds buckets 0 and 1 wholly, its edge crosses bucket 2
    assert np.argwhere(grid.strictly_inside(wide)[:, 0]).ravel().tolist() == [0, 1]
    assert np.argwhere(grid.straddles(wide)[:, 0]).ravel().tolist() == [2]
    distance = grid.distance_to(small)
    assert distance[2, 0] == 0.0 and np.isclose(distance[0, 0], 0.1 + 0.5 - ROUNDING_PAD_M)
