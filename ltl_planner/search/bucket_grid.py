"""A grid of square buckets over the world, for the search's exact fast paths (foot_grid, action_grid).

Both fast paths mark the buckets where an answer is uniform and defer to the environment's own
check everywhere else; this module is what they share: the buckets' bounds (grown by a pad so
that rounding at bucket edges cannot matter), the box tests over all buckets at once, and the
bucket of a point.
"""

import math

import numpy as np

#: Growth of every bucket beyond its edges [m], beyond any pad of its own: rounding cannot matter.
ROUNDING_PAD_M = 1e-6


class BucketGrid:
    """Buckets of ``bucket_m`` [m] over ``env.bounds``, each grown by ``pad_m`` [m] for the box tests.

    Attributes:
        origin: world (x, y) of the first bucket's lower corner [m].
        nx, ny: bucket counts along x and y.
        x0, y0, x1, y1: (nx, ny) arrays of every grown bucket's bounds [m].
    """

    def __init__(self, env, bucket_m: float, pad_m: float = 0.0):
        self.bucket_m = bucket_m
        lo, hi = env.bounds.min_xy, env.bounds.max_xy
        self.origin = lo
        self.nx = int(math.ceil((hi[0] - lo[0]) / bucket_m))
        self.ny = int(math.ceil((hi[1] - lo[1]) / bucket_m))
        pad = pad_m + ROUNDING_PAD_M
        self.x0 = lo[0] + np.arange(self.nx)[:, None] * bucket_m - pad + np.zeros((1, self.ny))
        self.y0 = lo[1] + np.arange(self.ny)[None, :] * bucket_m - pad + np.zeros((self.nx, 1))
        self.x1, self.y1 = self.x0 + bucket_m + 2 * pad, self.y0 + bucket_m + 2 * pad

    def meets(self, box) -> np.ndarray:
        """(nx, ny) mask of the grown buckets that overlap ``box`` (closed bounds)."""
        return ((self.x1 >= box.min_xy[0]) & (self.x0 <= box.max_xy[0])
                & (self.y1 >= box.min_xy[1]) & (self.y0 <= box.max_xy[1]))

    def strictly_inside(self, box) -> np.ndarray:
        """(nx, ny) mask of the grown buckets wholly inside ``box`` (open bounds)."""
        return ((self.x0 > box.min_xy[0]) & (self.x1 < box.max_xy[0])
                & (self.y0 > box.min_xy[1]) & (self.y1 < box.max_xy[1]))

    def straddles(self, box) -> np.ndarray:
        """(nx, ny) mask of the grown buckets that contain a part of ``box``'s boundary."""
        return self.meets(box) & ~self.strictly_inside(box)

    def distance_to(self, box) -> np.ndarray:
        """(nx, ny) top-view distance [m] from each grown bucket to ``box`` (0 where they overlap)."""
        dx = np.maximum(np.maximum(box.min_xy[0] - self.x1, self.x0 - box.max_xy[0]), 0.0)
        dy = np.maximum(np.maximum(box.min_xy[1] - self.y1, self.y0 - box.max_xy[1]), 0.0)
        return np.hypot(dx, dy)

    def centres(self) -> tuple:
        """(x, y) arrays of shape (nx, ny): every bucket's centre [m] (of the bucket, not grown)."""
        cx = self.origin[0] + (np.arange(self.nx) + 0.5) * self.bucket_m
        cy = self.origin[1] + (np.arange(self.ny) + 0.5) * self.bucket_m
        return tuple(np.meshgrid(cx, cy, indexing="ij"))

    def index(self, x: float, y: float):
        """(i, j) of the bucket holding the world point (x, y) [m], or None outside the grid."""
        if x < self.origin[0] or y < self.origin[1]:
            return None  # int() truncates towards zero: just below the origin would read bucket 0
        i = int((x - self.origin[0]) / self.bucket_m)
        j = int((y - self.origin[1]) / self.bucket_m)
        if i < self.nx and j < self.ny:
            return i, j
        return None
