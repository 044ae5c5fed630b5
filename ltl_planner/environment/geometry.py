"""Planar shapes of the top view (world frame, metres), with vectorised point tests."""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class AxisBox:
    """Axis-aligned rectangle [min_xy, max_xy] in the world x-y plane [m]."""

    min_xy: tuple
    max_xy: tuple

    def contains(self, x, y) -> np.ndarray:
        """Boolean array: (x, y) inside the closed rectangle."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        return (x >= self.min_xy[0]) & (x <= self.max_xy[0]) & (y >= self.min_xy[1]) & (y <= self.max_xy[1])

    def distance(self, x, y) -> np.ndarray:
        """Euclidean distance [m] from (x, y) to the rectangle (0 inside)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        dx = np.maximum(np.maximum(self.min_xy[0] - x, x - self.max_xy[0]), 0.0)
        dy = np.maximum(np.maximum(self.min_xy[1] - y, y - self.max_xy[1]), 0.0)
        return np.hypot(dx, dy)

    def inflated(self, margin_m: float) -> "AxisBox":
        """The rectangle grown by ``margin_m`` on every side (shrunk when negative)."""
        return AxisBox((self.min_xy[0] - margin_m, self.min_xy[1] - margin_m),
                       (self.max_xy[0] + margin_m, self.max_xy[1] + margin_m))

    @property
    def bounding_box(self) -> "AxisBox":
        return self

    @property
    def centre_xy(self) -> tuple:
        return ((self.min_xy[0] + self.max_xy[0]) / 2, (self.min_xy[1] + self.max_xy[1]) / 2)

    @property
    def size_xy(self) -> tuple:
        return (self.max_xy[0] - self.min_xy[0], self.max_xy[1] - self.min_xy[1])

    def outline(self) -> np.ndarray:
        """(4, 2) corners, counter-clockwise, for plotting."""
        (x0, y0), (x1, y1) = self.min_xy, self.max_xy
        return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


@dataclass(frozen=True)
class Polygon:
    """Simple polygon in the world x-y plane; vertices (x, y) [m] in order (either orientation)."""

    vertices: tuple

    def contains(self, x, y) -> np.ndarray:
        """Boolean array: (x, y) inside (even-odd ray casting; boundary points may go either way)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        inside = np.zeros(np.broadcast(x, y).shape, dtype=bool)
        vertices = self.vertices
        for i in range(len(vertices)):
            (xa, ya), (xb, yb) = vertices[i], vertices[(i + 1) % len(vertices)]
            crosses = (ya > y) != (yb > y)
            with np.errstate(divide="ignore", invalid="ignore"):
                x_cross = xa + (y - ya) * (xb - xa) / (yb - ya)
            inside ^= crosses & (x < x_cross)
        return inside

    @property
    def bounding_box(self) -> AxisBox:
        points = np.asarray(self.vertices)
        return AxisBox(tuple(points.min(axis=0)), tuple(points.max(axis=0)))

    def outline(self) -> np.ndarray:
        return np.asarray(self.vertices, dtype=float)
