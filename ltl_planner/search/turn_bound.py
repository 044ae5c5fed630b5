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

import itertools
import math

from ltl_planner.environment.planar_distance import ray_hits_box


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
        def covering(q, targets):
            """Boxes covering the points whose letter moves q into ``targets``; None = everywhere.

            A letter m != 0 needs the CoM inside one region of every proposition of m at once,
            so A_m is covered by the non-empty intersections of one bounding box per bit.
            """
            triggering = [m for m, t in enumerate(table[q]) if t in targets]
            if 0 in triggering:
                return None
            boxes = set()
            for m in triggering:
                choices = [boxes_of_bit[i] for i in range(len(props)) if m >> i & 1]
                for combo in itertools.product(*choices):
                    box = (max(b[0] for b in combo), max(b[1] for b in combo),
                           min(b[2] for b in combo), min(b[3] for b in combo))
                    if box[0] <= box[2] and box[1] <= box[3]:
                        boxes.add(box)
            return sorted(boxes)

        self.boxes = []  # per q: list of boxes, or None (no bound: q accepting or empty letter triggers)
        self.next_boxes = []  # per q: [(boxes reaching q2, boxes where q2 changes or None)]
        for q in range(dfa.num_states):
            if dfa.is_accepting(q) or dfa.is_sink(q):
                self.boxes.append(None)
                self.next_boxes.append(None)
                continue
            successors = {t for t in table[q] if t != q and not dfa.is_sink(t)}
            self.boxes.append(covering(q, successors))
            pairs = []
            for q2 in sorted(successors):
                later = None if dfa.is_accepting(q2) else covering(
                    q2, {t for t in table[q2] if t != q2 and not dfa.is_sink(t)})
                pairs.append((covering(q, {q2}), later))
            self.next_boxes.append(None if any(first is None for first, _ in pairs) else pairs)
        # Arcs of B2 - B1 seen from the origin do not depend on the node: computed once.
        self.next_arcs = []
        for pairs in self.next_boxes:
            if pairs is None:
                self.next_arcs.append(None)
                continue
            arcs = []
            for first, later in pairs:
                per_b1 = None
                if later:
                    per_b1 = {b1: [_arc(0.0, 0.0, (b2[0] - b1[2], b2[1] - b1[3], b2[2] - b1[0], b2[3] - b1[1]))
                                   for b2 in later] for b1 in first}
                arcs.append((first, per_b1))
            self.next_arcs.append(arcs)

    def chain_value(self, q: int, x: float, y: float, heading_rad: float) -> float:
        """Two events: R_00 delta_min times min over q -> q2 of the turn into the boxes B1 of
        q -> q2 plus the smallest angle between the directions into B1 and the directions of
        B2 - B1 (Minkowski difference), B2 the boxes where q2 changes.

        Total turning of a polyline is at least that of any inscribed polyline (dropping a
        vertex never adds turning), so with t1 the first event and t2 the next one it is at
        least angle(psi, t1 - p) + angle(t1 - p, t2 - t1); each term is bounded below
        separately over t1 in B1, t2 in B2, which keeps the sum a lower bound.
        """
        pairs = self.next_arcs[q]
        if pairs is None:
            return self.value(q, x, y, heading_rad)
        best = math.inf
        remainder, two_pi = math.remainder, 2.0 * math.pi
        for first, later_arcs in pairs:
            for b1 in first:
                arc1 = _arc(x, y, b1)
                if arc1 is None:  # already inside B1: both terms may be 0
                    return 0.0
                # The directions into the convex box B1 form the arc (mid +- half): turn to its edge.
                turn = max(0.0, abs(remainder(heading_rad - arc1[0], two_pi)) - arc1[1])
                if turn >= best:
                    continue
                gap = 0.0
                if later_arcs:
                    gap = math.pi
                    for arcs in later_arcs[b1]:
                        gap = min(gap, _arc_gap(arc1, arcs))
                        if gap == 0.0:
                            break
                if turn + gap < best:
                    best = turn + gap
        return self.cost_per_rad * best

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
            if ray_hits_box(x, y, c, s, x0, y0, x1, y1):
                return 0.0
            # The ray misses the convex box: the closest direction into it is a corner's.
            for cx, cy in ((x0, y0), (x1, y0), (x0, y1), (x1, y1)):
                dx, dy = cx - x, cy - y
                angle = abs(math.atan2(c * dy - s * dx, c * dx + s * dy))
                if angle < best:
                    best = angle
        return self.cost_per_rad * best


def _arc(x, y, box):
    """(centre direction, half width) of the directions from (x, y) into ``box``; None when inside.

    From outside a box the two silhouette corners are fixed by which of the 8 outer zones the
    point is in, so the arc takes two atan2 calls.
    """
    x0, y0, x1, y1 = box
    if x < x0:
        if y < y0:
            a, b = (x1, y0), (x0, y1)
        elif y > y1:
            a, b = (x0, y0), (x1, y1)
        else:
            a, b = (x0, y0), (x0, y1)
    elif x > x1:
        if y < y0:
            a, b = (x1, y1), (x0, y0)
        elif y > y1:
            a, b = (x0, y1), (x1, y0)
        else:
            a, b = (x1, y1), (x1, y0)
    elif y < y0:
        a, b = (x1, y0), (x0, y0)
    elif y > y1:
        a, b = (x0, y1), (x1, y1)
    else:
        return None
    angle_a = math.atan2(a[1] - y, a[0] - x)
    span = math.remainder(math.atan2(b[1] - y, b[0] - x) - angle_a, 2.0 * math.pi)
    return (angle_a + span / 2.0, abs(span) / 2.0)


def _arc_gap(a, b) -> float:
    """Smallest angle between a direction of arc a and one of arc b (0 when either is all directions)."""
    if a is None or b is None:
        return 0.0
    apart = abs(math.remainder(a[0] - b[0], 2 * math.pi))
    return max(0.0, apart - a[1] - b[1])
