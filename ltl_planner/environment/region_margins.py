"""Task regions with a margin for the walking robot's CoM tracking error.

The planner labels its own CoM c(t) (Sec. II-C), but the robot walks a robot-paced CoM that sways
and cuts corners by several centimetres; a plan that grazes a region it must avoid is then
violated by the walk (env1 phi1 passed a corner of `obs` at 0 m and the measured CoM entered it).
With the robot's foothold model the planner therefore plans against regions moved by a margin,
according to how the task uses each proposition (its signs in negation normal form):

- only negated (``G !obs``): the region grows by the margin, so the plan keeps that far away;
- only asserted (``F G yellow``): the region shrinks by the margin (at most to a quarter of its
  narrowest width), so the plan reaches that far inside;
- both, or neither: the region is left as it is (growing it would block a goal, shrinking it would
  let the robot graze what it avoids; no margin is right for both).
"""

from dataclasses import replace

import numpy as np

from ltl_planner.environment.geometry import AxisBox, Polygon

#: Largest share of a region's narrowest width that shrinking may take from each side [-].
MAX_SHRINK_SHARE = 0.25


def offset_region_shape(shape, margin_m: float):
    """``shape`` grown by ``margin_m`` [m] on every side (shrunk when negative).

    Boxes shrink at most MAX_SHRINK_SHARE of their narrowest width per side; polygons are offset
    edge by edge (exact for convex polygons, which is what the environment files use).
    """
    if isinstance(shape, AxisBox):
        if margin_m < 0.0:
            width = min(shape.max_xy[0] - shape.min_xy[0], shape.max_xy[1] - shape.min_xy[1])
            margin_m = max(margin_m, -MAX_SHRINK_SHARE * width)
        return shape.inflated(margin_m)
    if isinstance(shape, Polygon):
        return _offset_polygon(shape, margin_m)
    return shape


def _offset_polygon(polygon: Polygon, margin_m: float) -> Polygon:
    points = np.asarray(polygon.vertices, dtype=float)
    box = polygon.bounding_box
    if margin_m < 0.0:
        width = min(box.max_xy[0] - box.min_xy[0], box.max_xy[1] - box.min_xy[1])
        margin_m = max(margin_m, -MAX_SHRINK_SHARE * width)
    x, y = points[:, 0], points[:, 1]
    # Counter-clockwise vertices have their outward normal on the right of each edge.
    orientation = 1.0 if 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)) > 0.0 else -1.0
    edges = np.roll(points, -1, axis=0) - points
    normals = orientation * np.stack([edges[:, 1], -edges[:, 0]], axis=1) / np.linalg.norm(edges, axis=1)[:, None]
    previous = np.roll(normals, 1, axis=0)
    # Vertex i moves along the bisector of its two edge normals, by margin / cos(half the turn).
    bisector = previous + normals
    scale = margin_m / (1.0 + np.sum(previous * normals, axis=1))
    moved = points + bisector * scale[:, None]
    return Polygon(tuple((float(px), float(py)) for px, py in moved))


def with_task_region_margins(environment, polarities: dict, margin_m: float):
    """``environment`` with each region moved by ``margin_m`` [m] as its proposition's signs ask.

    ``polarities``: proposition -> the signs it occurs with (ltl_planner.automaton.proposition_polarities).
    """
    if margin_m <= 0.0:
        return environment
    regions = []
    for region in environment.regions:
        signs = polarities.get(region.prop, frozenset())
        if signs == frozenset({False}):
            regions.append(replace(region, shape=offset_region_shape(region.shape, margin_m)))
        elif signs == frozenset({True}):
            regions.append(replace(region, shape=offset_region_shape(region.shape, -margin_m)))
        else:
            regions.append(region)
    return replace(environment, regions=tuple(regions))
