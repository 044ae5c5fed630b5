"""Terrain of an environment: ground, levels, stairs and ramps (paper Sec. III-A/B, eq. 6).

Every piece is axis aligned in the top view. Heights are of the walking surface in world z [m].
Precedence where pieces overlap: ground < levels (file order) < stairs < ramps (file order).
"""

import math
from dataclasses import dataclass

import numpy as np

from ltl_planner.environment.geometry import AxisBox

# Unit vector and yaw [rad] of each allowed stairs/ramp direction (the direction of ascent for
# stairs, of travel from start_height to end_height for ramps).
DIRECTIONS = {
    "+x": ((1.0, 0.0), 0.0),
    "-x": ((-1.0, 0.0), math.pi),
    "+y": ((0.0, 1.0), math.pi / 2),
    "-y": ((0.0, -1.0), -math.pi / 2),
}


def _footprint(start_xy, direction: str, length_m: float, width_m: float, offset_m: float = 0.0) -> AxisBox:
    """Axis box of the strip [offset, offset+length] along ``direction`` from ``start_xy``, ``width`` across."""
    (ux, uy), _ = DIRECTIONS[direction]
    a = np.array(start_xy) + offset_m * np.array([ux, uy])
    b = a + length_m * np.array([ux, uy])
    lateral = np.array([abs(uy), abs(ux)]) * width_m / 2
    lo = np.minimum(a, b) - lateral
    hi = np.maximum(a, b) + lateral
    return AxisBox((float(lo[0]), float(lo[1])), (float(hi[0]), float(hi[1])))


@dataclass(frozen=True)
class Level:
    """A flat level (lower or upper) with its environment action (``ll``, ``gd``, ``ul`` of eq. 6)."""

    name: str
    action: str
    height_m: float
    box: AxisBox


@dataclass(frozen=True)
class Stairs:
    """``count`` treads of depth ``run_m``; tread i (0-based) is at ``base_height_m + (i+1) rise_m``.

    ``start_xy`` is the centre of the bottom edge of the first tread; ``direction`` the ascent.
    """

    name: str
    start_xy: tuple
    direction: str
    count: int
    rise_m: float
    run_m: float
    width_m: float
    base_height_m: float
    action: str
    approach_m: float

    @property
    def footprint(self) -> AxisBox:
        return _footprint(self.start_xy, self.direction, self.count * self.run_m, self.width_m)

    def treads(self) -> list:
        """[(AxisBox, height_m)] of each tread, bottom first."""
        return [
            (_footprint(self.start_xy, self.direction, self.run_m, self.width_m, i * self.run_m),
             self.base_height_m + (i + 1) * self.rise_m)
            for i in range(self.count)
        ]


@dataclass(frozen=True)
class Ramp:
    """A plane from ``start_height_m`` at ``start_xy`` (centre of its start edge) to ``end_height_m``."""

    name: str
    start_xy: tuple
    direction: str
    length_m: float
    width_m: float
    start_height_m: float
    end_height_m: float
    action: str
    approach_m: float

    @property
    def footprint(self) -> AxisBox:
        return _footprint(self.start_xy, self.direction, self.length_m, self.width_m)

    def height(self, x, y) -> np.ndarray:
        """Ramp surface height [m] at (x, y) (extrapolated outside the footprint)."""
        (ux, uy), _ = DIRECTIONS[self.direction]
        s = (np.asarray(x) - self.start_xy[0]) * ux + (np.asarray(y) - self.start_xy[1]) * uy
        return self.start_height_m + (self.end_height_m - self.start_height_m) * s / self.length_m


@dataclass(frozen=True)
class TerrainBox:
    """One solid box of the terrain or an obstacle, for building a simulator world.

    Attributes:
        kind: "ground", "level", "stair_tread", "ramp", "ramp_support" or "obstacle".
        centre_in_world: box centre (x, y, z) [m].
        half_extents_m: half sizes (hx, hy, hz) along the box's own axes [m].
        yaw_rad: rotation about world z [rad].
        pitch_rad: then about the box's own y axis (right-handed; a negative pitch lifts its +x end) [rad].
        name: the piece of the environment file it comes from.
    """

    kind: str
    centre_in_world: tuple
    half_extents_m: tuple
    yaw_rad: float = 0.0
    pitch_rad: float = 0.0
    name: str = ""


@dataclass(frozen=True)
class Terrain:
    """Ground, levels, stairs and ramps of one environment."""

    ground_height_m: float
    ground_action: str
    levels: tuple
    stairs: tuple
    ramps: tuple

    def _compiled(self) -> list:
        """Pieces as plain tuples, highest precedence first, for the scalar lookups of the search."""
        compiled = self.__dict__.get("_compiled_pieces")
        if compiled is None:
            compiled = []
            for ramp in reversed(self.ramps):
                b = ramp.footprint
                compiled.append((b.min_xy[0], b.min_xy[1], b.max_xy[0], b.max_xy[1], None, ramp))
            for stairs in reversed(self.stairs):
                for b, tread_height in reversed(stairs.treads()):
                    compiled.append((b.min_xy[0], b.min_xy[1], b.max_xy[0], b.max_xy[1], tread_height, None))
            for level in reversed(self.levels):
                b = level.box
                compiled.append((b.min_xy[0], b.min_xy[1], b.max_xy[0], b.max_xy[1], level.height_m, None))
            object.__setattr__(self, "_compiled_pieces", compiled)
        return compiled

    def height_scalar(self, x: float, y: float) -> float:
        """height_at for one point, in plain Python (the search calls this per footstep)."""
        for x0, y0, x1, y1, height, ramp in self._compiled():
            if x0 <= x <= x1 and y0 <= y <= y1:
                return height if ramp is None else float(ramp.height(x, y))
        return self.ground_height_m

    def height_at(self, x, y) -> np.ndarray:
        """Walking-surface height [m] at world (x, y); vectorised over arrays."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        height = np.full(np.broadcast(x, y).shape, self.ground_height_m)
        for level in self.levels:
            height = np.where(level.box.contains(x, y), level.height_m, height)
        for stairs in self.stairs:
            for box, tread_height in stairs.treads():
                height = np.where(box.contains(x, y), tread_height, height)
        for ramp in self.ramps:
            height = np.where(ramp.footprint.contains(x, y), ramp.height(x, y), height)
        return height

    def level_action_at(self, x: float, y: float) -> str:
        """The level action (e.g. ll/gd/ul) at (x, y); on stairs and ramps the level nearest in height."""
        for piece in (*self.stairs, *self.ramps):
            x0, y0, x1, y1 = self._footprint_tuple(piece)
            if x0 <= x <= x1 and y0 <= y <= y1:
                z = self.height_scalar(x, y)
                candidates = [(abs(level.height_m - z), level.action) for level in self.levels]
                candidates.append((abs(self.ground_height_m - z), self.ground_action))
                return min(candidates)[1]
        action = self.ground_action
        for level in self.levels:
            b = level.box
            if b.min_xy[0] <= x <= b.max_xy[0] and b.min_xy[1] <= y <= b.max_xy[1]:
                action = level.action
        return action

    def actions_at(self, x: float, y: float) -> frozenset:
        """Environment actions (eq. 6) true for a CoM above (x, y).

        A stairs/ramp action (``st``) holds on the piece and within its ``approach_m`` (one step) of
        it; exactly one level action holds everywhere, so the level actions are mutually exclusive.
        """
        actions = {self.level_action_at(x, y)}
        for piece in (*self.stairs, *self.ramps):
            x0, y0, x1, y1 = self._footprint_tuple(piece)
            dx = max(x0 - x, 0.0, x - x1)
            dy = max(y0 - y, 0.0, y - y1)
            if dx * dx + dy * dy <= piece.approach_m ** 2:
                actions.add(piece.action)
        return frozenset(actions)

    def _footprint_tuple(self, piece) -> tuple:
        cache = self.__dict__.setdefault("_footprint_cache", {})
        key = id(piece)
        if key not in cache:
            b = piece.footprint
            cache[key] = (b.min_xy[0], b.min_xy[1], b.max_xy[0], b.max_xy[1])
        return cache[key]

    @property
    def action_names(self) -> frozenset:
        names = {self.ground_action, *(level.action for level in self.levels)}
        names.update(piece.action for piece in (*self.stairs, *self.ramps))
        return frozenset(names)

    def min_height_m(self) -> float:
        heights = [self.ground_height_m, *(lv.height_m for lv in self.levels)]
        heights += [s.base_height_m for s in self.stairs]
        heights += [min(r.start_height_m, r.end_height_m) for r in self.ramps]
        return min(heights)

    def boxes(self, bounds: AxisBox, floor_z_m: float, slab_thickness_m: float = 0.05) -> list:
        """Non-overlapping solid boxes from ``floor_z_m`` up to the walking surface, over ``bounds``.

        The top view is cut along every edge of every piece; each cell becomes a box of its height,
        and runs of equal cells along x are merged. Ramps become a pitched slab of
        ``slab_thickness_m`` whose top face is the ramp plane, on a support box up to its low end.
        """
        xs = {bounds.min_xy[0], bounds.max_xy[0]}
        ys = {bounds.min_xy[1], bounds.max_xy[1]}
        pieces = [lv.box for lv in self.levels] + [r.footprint for r in self.ramps]
        for stairs in self.stairs:
            pieces += [box for box, _ in stairs.treads()]
        for box in pieces:
            for x in (box.min_xy[0], box.max_xy[0]):
                if bounds.min_xy[0] < x < bounds.max_xy[0]:
                    xs.add(x)
            for y in (box.min_xy[1], box.max_xy[1]):
                if bounds.min_xy[1] < y < bounds.max_xy[1]:
                    ys.add(y)
        xs, ys = sorted(xs), sorted(ys)
        result = []
        for j in range(len(ys) - 1):
            y0, y1 = ys[j], ys[j + 1]
            run = None  # (x0, x1, kind, height)
            for i in range(len(xs) - 1):
                x0, x1 = xs[i], xs[i + 1]
                cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
                kind, height = self._cell_kind(cx, cy)
                if run is not None and run[2] == kind and abs(run[3] - height) < 1e-9 and kind != "ramp":
                    run = (run[0], x1, kind, height)
                    continue
                if run is not None:
                    result.extend(self._cell_box(run, y0, y1, floor_z_m))
                run = (x0, x1, kind, height)
            if run is not None:
                result.extend(self._cell_box(run, y0, y1, floor_z_m))
        for ramp in self.ramps:
            result.append(self._ramp_slab(ramp, slab_thickness_m))
        return result

    def _cell_kind(self, x: float, y: float):
        for ramp in self.ramps:
            if bool(ramp.footprint.contains(x, y)):
                return "ramp", min(ramp.start_height_m, ramp.end_height_m)
        for stairs in self.stairs:
            for box, tread_height in stairs.treads():
                if bool(box.contains(x, y)):
                    return "stair_tread", tread_height
        kind, height = "ground", self.ground_height_m
        for level in self.levels:
            if bool(level.box.contains(x, y)):
                kind, height = "level", level.height_m
        return kind, height

    @staticmethod
    def _cell_box(run, y0: float, y1: float, floor_z_m: float) -> list:
        x0, x1, kind, height = run
        if height - floor_z_m <= 1e-9:
            return []
        return [TerrainBox(
            kind="ramp_support" if kind == "ramp" else kind,
            centre_in_world=((x0 + x1) / 2, (y0 + y1) / 2, (height + floor_z_m) / 2),
            half_extents_m=((x1 - x0) / 2, (y1 - y0) / 2, (height - floor_z_m) / 2),
        )]

    @staticmethod
    def _ramp_slab(ramp: Ramp, thickness_m: float) -> TerrainBox:
        (ux, uy), yaw = DIRECTIONS[ramp.direction]
        rise = ramp.end_height_m - ramp.start_height_m
        slope_length = math.hypot(ramp.length_m, rise)
        pitch = -math.atan2(rise, ramp.length_m)
        mid_height = (ramp.start_height_m + ramp.end_height_m) / 2
        # Centre the slab so that its top face is the ramp plane.
        normal_z = ramp.length_m / slope_length
        normal_along = -rise / slope_length
        cx = ramp.start_xy[0] + ux * ramp.length_m / 2 - ux * normal_along * thickness_m / 2
        cy = ramp.start_xy[1] + uy * ramp.length_m / 2 - uy * normal_along * thickness_m / 2
        cz = mid_height - normal_z * thickness_m / 2
        return TerrainBox("ramp", (cx, cy, cz), (slope_length / 2, ramp.width_m / 2, thickness_m / 2),
                          yaw_rad=yaw, pitch_rad=pitch, name=ramp.name)
