"""Scalar top-view distances between points, segments, quadrilaterals and axis boxes [m].

The foothold rules' inner loops (footholds.py) call these once per obstacle and terrain cell, so
they are plain floats, not the vectorised shapes of geometry.py; the C core (search/_astar_core.c)
repeats them operation for operation.
"""

import math


def point_box_distance(x: float, y: float, x0: float, y0: float, x1: float, y1: float) -> float:
    """Distance [m] from (x, y) to the closed axis box [x0, x1] x [y0, y1] (0 inside)."""
    dx = x0 - x
    if x - x1 > dx:
        dx = x - x1
    if dx < 0.0:
        dx = 0.0
    dy = y0 - y
    if y - y1 > dy:
        dy = y - y1
    if dy < 0.0:
        dy = 0.0
    return math.sqrt(dx * dx + dy * dy)


def _slab_test(ox, oy, dx, dy, t_lo, t_hi, x0, y0, x1, y1, parallel_max) -> bool:
    # Liang-Barsky clip: some t in [t_lo, t_hi] puts (ox, oy) + t (dx, dy) in the closed box; a
    # direction component with |d| <= parallel_max is parallel to that slab.
    for origin, direction, lo, hi in ((ox, dx, x0, x1), (oy, dy, y0, y1)):
        if abs(direction) <= parallel_max:
            if origin < lo or origin > hi:
                return False
            continue
        ta, tb = (lo - origin) / direction, (hi - origin) / direction
        if ta > tb:
            ta, tb = tb, ta
        if ta > t_lo:
            t_lo = ta
        if tb < t_hi:
            t_hi = tb
        if t_lo > t_hi:
            return False
    return True


def segment_hits_box(ax, ay, bx, by, x0, y0, x1, y1) -> bool:
    """The segment a-b meets the closed axis box (the C core's segment_hits_box)."""
    return _slab_test(ax, ay, bx - ax, by - ay, 0.0, 1.0, x0, y0, x1, y1, 0.0)


def ray_hits_box(x, y, c, s, x0, y0, x1, y1) -> bool:
    """The ray (x, y) + t (c, s), t >= 0, meets the closed axis box (components below 1e-15: parallel)."""
    return _slab_test(x, y, c, s, 0.0, math.inf, x0, y0, x1, y1, 1e-15)


def point_segment_distance(px, py, ax, ay, bx, by) -> float:
    """Distance [m] from (px, py) to the segment a-b (a point when a = b)."""
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0
    if length2 > 0.0:
        t = ((px - ax) * dx + (py - ay) * dy) / length2
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
    ex, ey = ax + t * dx - px, ay + t * dy - py
    return math.sqrt(ex * ex + ey * ey)


def segment_box_distance(ax, ay, bx, by, x0, y0, x1, y1) -> float:
    """Distance [m] from segment a-b to a closed axis box (0 when they meet): for disjoint convex
    sets in the plane the minimum is reached at a vertex of one of them."""
    if segment_hits_box(ax, ay, bx, by, x0, y0, x1, y1):
        return 0.0
    d = point_box_distance(ax, ay, x0, y0, x1, y1)
    e = point_box_distance(bx, by, x0, y0, x1, y1)
    if e < d:
        d = e
    for cx, cy in ((x0, y0), (x1, y0), (x0, y1), (x1, y1)):
        e = point_segment_distance(cx, cy, ax, ay, bx, by)
        if e < d:
            d = e
    return d


def quad_bounds(q) -> tuple:
    """(min x, min y, max x, max y) [m] of the quadrilateral ``q`` (x0 y0 .. x3 y3)."""
    lo_x = hi_x = q[0]
    lo_y = hi_y = q[1]
    for k in (2, 4, 6):
        if q[k] < lo_x:
            lo_x = q[k]
        if q[k] > hi_x:
            hi_x = q[k]
        if q[k + 1] < lo_y:
            lo_y = q[k + 1]
        if q[k + 1] > hi_y:
            hi_y = q[k + 1]
    return lo_x, lo_y, hi_x, hi_y


def point_in_quad(px, py, q) -> bool:
    """(px, py) inside the quadrilateral ``q`` (x0 y0 .. x3 y3; boundary points may go either way)."""
    # Even-odd crossing test over the edges (v3 v0), (v0 v1), (v1 v2), (v2 v3).
    inside = False
    jx, jy = q[6], q[7]
    for k in (0, 2, 4, 6):
        ix, iy = q[k], q[k + 1]
        if (iy > py) != (jy > py) and px < (jx - ix) * (py - iy) / (jy - iy) + ix:
            inside = not inside
        jx, jy = ix, iy
    return inside


def quad_box_distance(q, x0, y0, x1, y1) -> float:
    """Distance [m] from the quadrilateral ``q`` (x0 y0 .. x3 y3, a leg sweep) to a closed axis box
    (0 when they meet): its four edges, or 0 when the box lies inside it."""
    if point_in_quad(x0, y0, q):
        return 0.0
    d = segment_box_distance(q[6], q[7], q[0], q[1], x0, y0, x1, y1)
    for k in (0, 2, 4):
        e = segment_box_distance(q[k], q[k + 1], q[k + 2], q[k + 3], x0, y0, x1, y1)
        if e < d:
            d = e
    return d
