"""Admissible lower bound on the turning cost still to pay (the u^T R u term of eq. 18).

Argument (docs/planner.md, Heuristics). The CoM path of a plan is the polyline of the stance
feet p_k -> p_k+1 (y = 0 in every step frame, eq. 1), walked with heading psi_k, and
psi_k+1 = psi_k + delta psi_k. Let p be the current foot, psi its heading, and t the first CoM
sample at which the automaton leaves q for a non-sink state (it must, unless q is accepting).
Let a+ and a- be how far the headings of the prefix up to t swing left and right of psi; the
prefix turns at least a+ + a- in total. If a+ + a- < pi every heading lies in a convex cone of
directions that contains psi, hence so does the displacement t - p (a positive combination of
them), and the angle beta between psi and t - p is at most max(a+, a-). Otherwise the turning is
at least pi >= beta. So the total turning is at least beta >= the smallest angle between psi and
the direction to any point of T_q, the set where some label moves q to a non-sink state other
than q. Each step pays R_00 delta psi^2 >= R_00 delta_min |delta psi| where delta_min is the
smallest non-zero allowed |delta psi| (0.3 rad), so the turning cost is at least
R_00 delta_min beta. This bounds a cost term that the distance heuristics (which bound
sum rho >= sum l_k, the path length) do not use, so the two add up and stay admissible.

T_q is over-approximated (which keeps the bound a lower bound) by region bounding boxes: a
triggering letter m != 0 needs the CoM inside a region of one of m's propositions. When the
empty letter itself triggers, T_q is almost everywhere and the bound is 0.
"""

import math


class TurnBound:
    """Per automaton state, the boxes covering T_q, and the per-radian turning cost."""

    def __init__(self, env, dfa, table, cost_per_rad: float):
        self.cost_per_rad = cost_per_rad
        props = dfa.propositions
        boxes_of_bit = []
        for prop in props:
            boxes = []
            for region in env.regions_of(prop):
                b = region.shape.bounding_box
                boxes.append((b.min_xy[0], b.min_xy[1], b.max_xy[0], b.max_xy[1]))
            boxes_of_bit.append(boxes)
        self.boxes = []  # per q: list of boxes, or None (no bound: q accepting or empty letter triggers)
        for q in range(dfa.num_states):
            if dfa.is_accepting(q) or dfa.is_sink(q):
                self.boxes.append(None)
                continue
            triggering = [m for m, t in enumerate(table[q]) if t != q and not dfa.is_sink(t)]
            if 0 in triggering:
                self.boxes.append(None)
                continue
            bits = set()
            for m in triggering:
                # A smallest covering: the bit with the fewest regions (any one bit covers A_m).
                candidates = [i for i in range(len(props)) if m >> i & 1]
                bits.add(min(candidates, key=lambda i: len(boxes_of_bit[i])))
            self.boxes.append([box for i in sorted(bits) for box in boxes_of_bit[i]])

    def value(self, q: int, x: float, y: float, heading_rad: float) -> float:
        """R_00 delta_min times the smallest angle from ``heading_rad`` to a box of T_q [cost]."""
        boxes = self.boxes[q]
        if not boxes:
            return 0.0
        c, s = math.cos(heading_rad), math.sin(heading_rad)
        best = math.pi
        for x0, y0, x1, y1 in boxes:
            if x0 <= x <= x1 and y0 <= y <= y1:
                return 0.0
            if _ray_hits_box(x, y, c, s, x0, y0, x1, y1):
                return 0.0
            # The ray misses the convex box: the closest direction into it is a corner's.
            for cx, cy in ((x0, y0), (x1, y0), (x0, y1), (x1, y1)):
                dx, dy = cx - x, cy - y
                angle = abs(math.atan2(c * dy - s * dx, c * dx + s * dy))
                if angle < best:
                    best = angle
        return self.cost_per_rad * best


def _ray_hits_box(x, y, c, s, x0, y0, x1, y1) -> bool:
    """Slab test: the ray (x, y) + t (c, s), t >= 0, meets the closed box."""
    t_lo, t_hi = 0.0, math.inf
    for origin, direction, lo, hi in ((x, c, x0, x1), (y, s, y0, y1)):
        if abs(direction) < 1e-15:
            if origin < lo or origin > hi:
                return False
            continue
        ta, tb = (lo - origin) / direction, (hi - origin) / direction
        if ta > tb:
            ta, tb = tb, ta
        t_lo, t_hi = max(t_lo, ta), min(t_hi, tb)
        if t_lo > t_hi:
            return False
    return True
