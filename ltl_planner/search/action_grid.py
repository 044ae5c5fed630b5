"""Exact fast path for Environment.actions_at (eq. 6) at a search node's stance foot.

actions_at walks every stairs/ramp piece and level in plain Python once per expansion. On a grid
of buckets, a bucket gets its action set precomputed when it lies wholly inside or wholly outside
every level box, stair tread and stairs footprint, wholly inside or wholly outside every piece's
approach zone (distance <= approach_m; the distance to a box is convex, so its maximum over a
bucket is at a corner), and meets no ramp (whose height, hence nearest level, varies). Every
other bucket asks the environment, so the answer is always identical to actions_at.
"""

import math

import numpy as np


class ActionGrid:
    """Buckets of ``bucket_m`` with a known frozenset of environment actions, or None (ask the terrain)."""

    def __init__(self, env, bucket_m: float = 0.25):
        self.env = env
        self.bucket_m = bucket_m
        lo, hi = env.bounds.min_xy, env.bounds.max_xy
        self.origin = lo
        self.nx = int(math.ceil((hi[0] - lo[0]) / bucket_m))
        self.ny = int(math.ceil((hi[1] - lo[1]) / bucket_m))
        pad = 1e-6  # rounding at bucket edges cannot matter
        bx0 = lo[0] + np.arange(self.nx)[:, None] * bucket_m - pad + np.zeros((1, self.ny))
        by0 = lo[1] + np.arange(self.ny)[None, :] * bucket_m - pad + np.zeros((self.nx, 1))
        bx1, by1 = bx0 + bucket_m + 2 * pad, by0 + bucket_m + 2 * pad
        terrain = env.terrain
        mixed = np.zeros((self.nx, self.ny), dtype=bool)
        boxes = [level.box for level in terrain.levels] + [piece.footprint for piece in terrain.stairs]
        for stairs in terrain.stairs:
            boxes += [box for box, _ in stairs.treads()]
        for box in boxes:
            mixed |= _straddles(box, bx0, by0, bx1, by1)
        for ramp in terrain.ramps:
            f = ramp.footprint
            mixed |= (bx1 >= f.min_xy[0]) & (bx0 <= f.max_xy[0]) & (by1 >= f.min_xy[1]) & (by0 <= f.max_xy[1])
        for piece in (*terrain.stairs, *terrain.ramps):
            f = piece.footprint
            near = _box_distance(f, bx0, by0, bx1, by1)
            far = np.max([f.distance(cx, cy) for cx in (bx0, bx1) for cy in (by0, by1)], axis=0)
            mixed |= (near <= piece.approach_m + 1e-9) & (far >= piece.approach_m - 1e-9)
        # Uniform buckets are filled on first use (a plan visits a small part of the world).
        self.uniform = (~mixed).tolist()
        self.actions = [[None] * self.ny for _ in range(self.nx)]

    def actions_at(self, x: float, y: float) -> frozenset:
        """Same as Environment.actions_at(x, y)."""
        i = int((x - self.origin[0]) / self.bucket_m)
        j = int((y - self.origin[1]) / self.bucket_m)
        if 0 <= i < self.nx and 0 <= j < self.ny and x >= self.origin[0] and y >= self.origin[1]:
            known = self.actions[i][j]
            if known is not None:
                return known
            if self.uniform[i][j]:
                known = self.env.actions_at(x, y)
                self.actions[i][j] = known
                return known
        return self.env.actions_at(x, y)


def _straddles(box, bx0, by0, bx1, by1) -> np.ndarray:
    meets = (bx1 >= box.min_xy[0]) & (bx0 <= box.max_xy[0]) & (by1 >= box.min_xy[1]) & (by0 <= box.max_xy[1])
    inside = (bx0 > box.min_xy[0]) & (bx1 < box.max_xy[0]) & (by0 > box.min_xy[1]) & (by1 < box.max_xy[1])
    return meets & ~inside


def _box_distance(box, bx0, by0, bx1, by1) -> np.ndarray:
    dx = np.maximum(np.maximum(box.min_xy[0] - bx1, bx0 - box.max_xy[0]), 0.0)
    dy = np.maximum(np.maximum(box.min_xy[1] - by1, by0 - box.max_xy[1]), 0.0)
    return np.hypot(dx, dy)
