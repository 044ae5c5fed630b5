"""Exact fast path for Environment.foot_placement_ok + height_scalar at a footstep (Alg. 1 line 8).

The environment checks a foot with five height probes a margin m apart and a collision test, in
plain Python, several times per expansion. Most footsteps are far from any terrain edge: this
bucket grid marks the buckets whose area grown by m meets no terrain piece boundary, no ramp and
no inflated obstacle or world edge; there the height is constant, the probes agree and the foot
is collision free, so the answer is known without probing. Every other bucket falls back to the
environment's own check, so the result is always identical to it.
"""

import numpy as np

from ltl_planner.search.bucket_grid import BucketGrid


class FootGrid:
    """Buckets of ``bucket_m`` over the world with a known uniform height, or NaN (use the exact check)."""

    def __init__(self, env, bucket_m: float = 0.25):
        self.env = env
        # Grown by the probe margin: a bucket is uniform only if every probe of its feet is.
        self.grid = grid = BucketGrid(env, bucket_m, pad_m=env.robot.foot_edge_margin_m)
        self.nx, self.ny = grid.nx, grid.ny
        mixed = np.zeros((self.nx, self.ny), dtype=bool)
        terrain = env.terrain
        pieces = [level.box for level in terrain.levels]
        for stairs in terrain.stairs:
            pieces += [box for box, _ in stairs.treads()]
        for box in pieces:
            mixed |= grid.straddles(box)
        clearance = env.robot.clearance_m
        hazards = [ramp.footprint for ramp in terrain.ramps] + [o.box.inflated(clearance) for o in env.obstacles]
        for box in hazards:
            mixed |= grid.meets(box)
        mixed |= ~grid.strictly_inside(env.bounds.inflated(-clearance))
        heights = env.height_at(*grid.centres())
        self.height = np.where(mixed, np.nan, heights).tolist()

    def foot_height(self, x: float, y: float):
        """Terrain height [m] under a valid foot at (x, y), or None when the foot may not stand there."""
        bucket = self.grid.index(x, y)
        if bucket is not None:
            height = self.height[bucket[0]][bucket[1]]
            if height == height:  # not NaN: uniform bucket
                return height
        env = self.env
        if not env.foot_placement_ok(x, y):
            return None
        return env.terrain.height_scalar(x, y)
