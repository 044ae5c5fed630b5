"""Exact fast path for Environment.foot_placement_ok + height_scalar at a footstep (Alg. 1 line 8).

The environment checks a foot with five height probes a margin m apart and a collision test, in
plain Python, several times per expansion. Most footsteps are far from any terrain edge: this
bucket grid marks the buckets whose area grown by m meets no terrain piece boundary, no ramp and
no inflated obstacle or world edge; there the height is constant, the probes agree and the foot
is collision free, so the answer is known without probing. Every other bucket falls back to the
environment's own check, so the result is always identical to it.
"""

import math

import numpy as np


class FootGrid:
    """Buckets of ``bucket_m`` over the world with a known uniform height, or NaN (use the exact check)."""

    def __init__(self, env, bucket_m: float = 0.25):
        self.env = env
        self.bucket_m = bucket_m
        lo, hi = env.bounds.min_xy, env.bounds.max_xy
        self.origin = lo
        self.nx = int(math.ceil((hi[0] - lo[0]) / bucket_m))
        self.ny = int(math.ceil((hi[1] - lo[1]) / bucket_m))
        m = env.robot.foot_edge_margin_m
        # Pad by a little more than the probe margin so that rounding at bucket edges cannot matter.
        pad = m + 1e-6
        bx0 = lo[0] + np.arange(self.nx)[:, None] * bucket_m - pad + np.zeros((1, self.ny))
        by0 = lo[1] + np.arange(self.ny)[None, :] * bucket_m - pad + np.zeros((self.nx, 1))
        bx1, by1 = bx0 + bucket_m + 2 * pad, by0 + bucket_m + 2 * pad
        mixed = np.zeros((self.nx, self.ny), dtype=bool)
        terrain = env.terrain
        pieces = [level.box for level in terrain.levels]
        for stairs in terrain.stairs:
            pieces += [box for box, _ in stairs.treads()]
        for box in pieces:
            meets = (bx1 >= box.min_xy[0]) & (bx0 <= box.max_xy[0]) & (by1 >= box.min_xy[1]) & (by0 <= box.max_xy[1])
            inside = (bx0 > box.min_xy[0]) & (bx1 < box.max_xy[0]) & (by0 > box.min_xy[1]) & (by1 < box.max_xy[1])
            mixed |= meets & ~inside
        clearance = env.robot.clearance_m
        hazards = [ramp.footprint for ramp in terrain.ramps] + [o.box.inflated(clearance) for o in env.obstacles]
        for box in hazards:
            mixed |= (bx1 >= box.min_xy[0]) & (bx0 <= box.max_xy[0]) & (by1 >= box.min_xy[1]) & (by0 <= box.max_xy[1])
        inner = env.bounds.inflated(-clearance)
        mixed |= ~((bx0 > inner.min_xy[0]) & (bx1 < inner.max_xy[0])
                   & (by0 > inner.min_xy[1]) & (by1 < inner.max_xy[1]))
        cx = lo[0] + (np.arange(self.nx) + 0.5) * bucket_m
        cy = lo[1] + (np.arange(self.ny) + 0.5) * bucket_m
        heights = env.height_at(*np.meshgrid(cx, cy, indexing="ij"))
        self.height = np.where(mixed, np.nan, heights).tolist()

    def foot_height(self, x: float, y: float):
        """Terrain height [m] under a valid foot at (x, y), or None when the foot may not stand there."""
        i = int((x - self.origin[0]) / self.bucket_m)
        j = int((y - self.origin[1]) / self.bucket_m)
        if 0 <= i < self.nx and 0 <= j < self.ny:
            height = self.height[i][j]
            if height == height:  # not NaN: uniform bucket
                return height
        env = self.env
        if not env.foot_placement_ok(x, y):
            return None
        return env.terrain.height_scalar(x, y)
