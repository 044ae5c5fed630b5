"""Exact fast path for Environment.actions_at (eq. 6) at a search node's stance foot.

actions_at walks every stairs/ramp piece and level in plain Python once per expansion. On a grid
of buckets, a bucket gets its action set precomputed when it lies wholly inside or wholly outside
every level box, stair tread and stairs footprint, wholly inside or wholly outside every piece's
approach zone (distance <= approach_m; the distance to a box is convex, so its maximum over a
bucket is at a corner), and meets no ramp (whose height, hence nearest level, varies). Every
other bucket asks the environment, so the answer is always identical to actions_at.
"""

import numpy as np

from ltl_planner.search.bucket_grid import BucketGrid


class ActionGrid:
    """Buckets of ``bucket_m`` with a known frozenset of environment actions, or None (ask the terrain)."""

    def __init__(self, env, bucket_m: float = 0.25):
        self.env = env
        self.grid = grid = BucketGrid(env, bucket_m)
        self.nx, self.ny = grid.nx, grid.ny
        terrain = env.terrain
        mixed = np.zeros((self.nx, self.ny), dtype=bool)
        boxes = [level.box for level in terrain.levels] + [piece.footprint for piece in terrain.stairs]
        for stairs in terrain.stairs:
            boxes += [box for box, _ in stairs.treads()]
        for box in boxes:
            mixed |= grid.straddles(box)
        for ramp in terrain.ramps:
            mixed |= grid.meets(ramp.footprint)
        corners = [(x, y) for x in (grid.x0, grid.x1) for y in (grid.y0, grid.y1)]
        for piece in (*terrain.stairs, *terrain.ramps):
            f = piece.footprint
            near = grid.distance_to(f)
            far = np.max([f.distance(cx, cy) for cx, cy in corners], axis=0)
            mixed |= (near <= piece.approach_m + 1e-9) & (far >= piece.approach_m - 1e-9)
        # Uniform buckets are filled on first use (a plan visits a small part of the world).
        self.uniform = (~mixed).tolist()
        self.actions = [[None] * self.ny for _ in range(self.nx)]

    def actions_at(self, x: float, y: float) -> frozenset:
        """Same as Environment.actions_at(x, y)."""
        bucket = self.grid.index(x, y)
        if bucket is not None:
            i, j = bucket
            known = self.actions[i][j]
            if known is not None:
                return known
            if self.uniform[i][j]:
                known = self.env.actions_at(x, y)
                self.actions[i][j] = known
                return known
        return self.env.actions_at(x, y)
