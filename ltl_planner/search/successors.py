"""SUCCESSORS of Algorithm 1: primitives applied to a search state, sampled and checked (Sec. V)."""

import math

import numpy as np

from ltl_planner.environment.footholds import Contact, foothold_map, previous_contact, step_ok
from ltl_planner.environment.geometry import AxisBox
from ltl_planner.search.action_grid import ActionGrid
from ltl_planner.search.foot_grid import FootGrid


class SearchNode:
    """One state (q(t_k), s_k, c(t_k)) of the shortest-path problem, with its back pointer."""

    __slots__ = ("q", "x", "y", "z", "heading", "v0", "z0", "g", "parent", "keyframe", "primitive",
                 "rise", "step_cost", "steps")

    def __init__(self, q, x, y, z, heading, v0, z0, g, parent=None, keyframe=None, primitive=None,
                 rise=0.0, step_cost=0.0):
        self.q, self.x, self.y, self.z, self.heading = q, x, y, z, heading
        self.v0, self.z0, self.g = v0, z0, g
        self.parent, self.keyframe, self.primitive = parent, keyframe, primitive
        self.rise, self.step_cost = rise, step_cost
        self.steps = 0 if parent is None else parent.steps + 1


class AutomatonRunner:
    """The DFA as a table; runs label masks sample by sample (eq. 3) stopping at a sink."""

    def __init__(self, dfa):
        self.table = [[dfa.step_mask(q, m) for m in range(1 << len(dfa.propositions))]
                      for q in range(dfa.num_states)]
        self.sink = [dfa.is_sink(q) for q in range(dfa.num_states)]
        self.initial = dfa.initial
        self.accepting = [dfa.is_accepting(q) for q in range(dfa.num_states)]
        self._power = {}

    def run_runs(self, q: int, letters, lengths) -> int:
        """State after reading ``lengths[i]`` copies of ``letters[i]`` in order, -1 on a sink.

        Equal consecutive letters are read at once through h^n(q, m), memoised: the sequence
        q, h(q, m), h(h(q, m), m), ... is eventually periodic, so this is exact. A sink is
        absorbing (no accepting state is reachable from a successor of a state that has none),
        so checking the state after each run finds every sink entered inside the run.
        """
        power, table = self._power, self.table
        for m, n in zip(letters, lengths):
            key = (q, m, n)
            r = power.get(key)
            if r is None:
                r = q
                for _ in range(n):
                    r = table[r][m]
                power[key] = r
            q = r
            if self.sink[q]:
                return -1
        return q

    def run(self, q: int, masks) -> int:
        """State after reading every mask, or -1 when a sink is entered (Alg. 1 line 8)."""
        table, sink = self.table, self.sink
        previous = -1
        for mask in masks.tolist():
            if mask == previous and table[q][mask] == q:
                continue
            q = table[q][mask]
            if sink[q]:
                return -1
            previous = mask
        return q

    def trace(self, q: int, masks) -> list:
        """The state after each mask (no early stop)."""
        states = []
        for mask in masks.tolist():
            q = self.table[q][mask]
            states.append(q)
        return states


class SuccessorGenerator:
    """Vectorised Alg. 1 for one environment, rule set, primitive library and automaton."""

    def __init__(self, env, rules, library, runner, propositions, r_matrix, g_matrix, footholds=None):
        """``footholds``: a FootholdModel to check the robot's feet (footholds.step_ok) instead of the
        paper's contact point (Environment.foot_placement_ok); None keeps the paper's check (Table I)."""
        self.env = env
        self.footholds = footholds
        self.foothold_map = None if footholds is None else foothold_map(env, footholds)
        self.rules = rules
        self.library = library
        self.runner = runner
        self.r_matrix = r_matrix
        self.g_matrix = g_matrix
        self._pattern_cache = {}
        self._cost_cache = {}
        clearance = env.robot.clearance_m
        inner = env.bounds.inflated(-clearance)
        self.inner = (inner.min_xy[0], inner.min_xy[1], inner.max_xy[0], inner.max_xy[1])
        box_regions = [(i, r) for i, p in enumerate(propositions) for r in env.regions_of(p)
                       if isinstance(r.shape, AxisBox)]
        self.region_lo = np.array([r.shape.min_xy for _, r in box_regions]).reshape(-1, 2)
        self.region_hi = np.array([r.shape.max_xy for _, r in box_regions]).reshape(-1, 2)
        self.region_bits = np.array([1 << i for i, _ in box_regions], dtype=np.int64)
        self.polygon_regions = [(1 << i, r.shape) for i, p in enumerate(propositions)
                                for r in env.regions_of(p) if not isinstance(r.shape, AxisBox)]
        self.max_rise = env.robot.max_step_rise_m
        self._templates = {}
        self._feet = None
        self._actions = None
        boxes = [o.box.inflated(clearance) for o in env.obstacles]
        self.obstacle_boxes = [(b.min_xy[0], b.min_xy[1], b.max_xy[0], b.max_xy[1]) for b in boxes]
        # (bit, bounding box, Polygon or None for an exact axis box) of every region of the formula.
        self.region_tests = []
        for i, p in enumerate(propositions):
            for r in env.regions_of(p):
                bb = r.shape.bounding_box
                self.region_tests.append((1 << i, (bb.min_xy[0], bb.min_xy[1], bb.max_xy[0], bb.max_xy[1]),
                                          None if isinstance(r.shape, AxisBox) else r.shape))

    def label_masks(self, xs, ys) -> np.ndarray:
        """Label bit masks at CoM samples (same semantics as Environment.label_masks, stacked)."""
        if len(self.region_bits):
            inside = ((xs[:, None] >= self.region_lo[:, 0]) & (xs[:, None] <= self.region_hi[:, 0])
                      & (ys[:, None] >= self.region_lo[:, 1]) & (ys[:, None] <= self.region_hi[:, 1]))
            masks = (inside * self.region_bits).sum(axis=1) if inside.any() else np.zeros(len(xs), np.int64)
        else:
            masks = np.zeros(len(xs), dtype=np.int64)
        for bit, polygon in self.polygon_regions:
            masks = masks | (polygon.contains(xs, ys).astype(np.int64) * bit)
        return masks

    def keyframes(self, node: SearchNode) -> dict:
        """Theta_k at the node grouped by trajectory: {(l, v1, z1, z_zeta): [keyframes differing in dpsi]}."""
        actions = self.env.actions_at(node.x, node.y)
        groups = self._pattern_cache.get(actions)
        if groups is None:
            keyframes = self.rules.keyframes_at(actions, (node.x, node.y), self.env.keyframe_values)
            groups = {}
            for keyframe in keyframes:
                key = (keyframe.step_length_m, keyframe.apex_velocity_mps, keyframe.apex_height_m,
                       keyframe.switch_height_m)
                groups.setdefault(key, []).append(keyframe)
            self._pattern_cache[actions] = groups
        return groups

    @property
    def feet(self) -> FootGrid:
        """Built on the first expansion, so an infeasible task (pre-check) never pays for it."""
        if self._feet is None:
            self._feet = FootGrid(self.env)
        return self._feet

    @property
    def actions(self) -> ActionGrid:
        if self._actions is None:
            self._actions = ActionGrid(self.env)
        return self._actions

    def _template(self, node: SearchNode):
        """Per (v0, z0, environment actions): the usable primitives and their samples, concatenated.

        Primitives are invariant to the start pose (Sec. IV), so everything that does not depend on
        (x, y, psi) is computed once here; an expansion then only rotates and translates one array.
        """
        actions = self.actions.actions_at(node.x, node.y)
        key = (node.v0, node.z0, actions)
        template = self._templates.get(key)
        if template is None:
            groups = []
            for (length, v1, z1, _), keyframes in self.keyframes(node).items():
                primitive = self.library.get(node.v0, node.z0, keyframes[0])
                if primitive is None:
                    continue
                variants = [(k, self.library.get(node.v0, node.z0, k)) for k in keyframes]
                groups.append((length, v1, z1, primitive, variants))
            if groups:
                samples = np.concatenate([g[3].x for g in groups])
                starts = np.cumsum([0] + [len(g[3].x) for g in groups])
            else:
                samples, starts = np.zeros(0), np.zeros(1, dtype=np.int64)
            # Local x of every sample lies in [0, max l] (x is monotone, x(t_k+1) = l).
            reach = max([g[0] for g in groups] + [float(samples.max()) if len(samples) else 0.0])
            template = (groups, samples, starts, reach)
            self._templates[key] = template
        return template

    def expand(self, node: SearchNode) -> list:
        """Children (SearchNode) of ``node``: Alg. 1 lines 3-11, all primitives in one numpy pass."""
        return [child for child, _ in self.expand_admitted(node, None)]

    def expand_admitted(self, node: SearchNode, admit) -> list:
        """[(child, key)] of ``node`` that ``admit(q, x, y, heading, v0, z0, g) -> key or None`` lets
        through (None admits all, key None); the search's duplicate detection, applied before a
        child SearchNode is built."""
        groups, samples, starts, reach = self._template(node)
        if not groups:
            return []
        c, s = math.cos(node.heading), math.sin(node.heading)
        # Bounding box of the samples from the segment they lie on (a superset: only a prefilter).
        ex, ey = reach * c, reach * s
        x_lo, x_hi = (node.x + ex, node.x) if ex < 0 else (node.x, node.x + ex)
        y_lo, y_hi = (node.y + ey, node.y) if ey < 0 else (node.y, node.y + ey)
        x0, y0, x1, y1 = self.inner
        near_edge = x_lo < x0 or x_hi > x1 or y_lo < y0 or y_hi > y1
        obstacles = [b for b in self.obstacle_boxes if b[0] <= x_hi and x_lo <= b[2] and b[1] <= y_hi and y_lo <= b[3]]
        regions = [t for t in self.region_tests
                   if t[1][0] <= x_hi and x_lo <= t[1][2] and t[1][1] <= y_hi and y_lo <= t[1][3]]
        bad_group = None
        masks = None
        if near_edge or obstacles or regions:
            # Only now are the world samples needed (most expansions are far from everything).
            xs = node.x + c * samples
            ys = node.y + s * samples
            bad = None
            if near_edge:
                bad = (xs < x0) | (xs > x1) | (ys < y0) | (ys > y1)
            for ox0, oy0, ox1, oy1 in obstacles:
                hit = (xs >= ox0) & (xs <= ox1) & (ys >= oy0) & (ys <= oy1)
                bad = hit if bad is None else bad | hit
            if bad is not None:
                bad_group = np.logical_or.reduceat(bad, starts[:-1])
            for bit, (rx0, ry0, rx1, ry1), polygon in regions:
                inside = polygon.contains(xs, ys) if polygon is not None else (
                    (xs >= rx0) & (xs <= rx1) & (ys >= ry0) & (ys <= ry1))
                if masks is None:
                    masks = np.zeros(len(xs), dtype=np.int64)
                masks[inside] |= bit
        children = []
        runner = self.runner
        fm = self.foothold_map
        if fm is None:
            foot_height = self.feet.foot_height
        else:
            # Robot feet: the line point is no foot, only the level of its contact (footholds.py).
            foot_height = self.env.terrain.height_scalar
            here = Contact(node.x, node.y, node.z, node.heading)
            parent = node.parent
            previous = None if parent is None else previous_contact(
                Contact(parent.x, parent.y, parent.z, parent.heading), here, fm.model)
        for gi, (length, v1, z1, primitive, variants) in enumerate(groups):
            if bad_group is not None and bad_group[gi]:
                continue
            nx, ny = node.x + length * c, node.y + length * s
            nz = foot_height(nx, ny)
            if nz is None:
                continue
            rise = nz - node.z
            if abs(rise) > self.max_rise:
                continue
            a, b = int(starts[gi]), int(starts[gi + 1])
            if masks is None:
                q_end = runner.run_runs(node.q, (0,), (b - a,))
            else:
                segment = masks[a:b]
                cuts = np.flatnonzero(segment[1:] != segment[:-1]) + 1
                if not len(cuts):
                    q_end = runner.run_runs(node.q, (int(segment[0]),), (b - a,))
                else:
                    bounds = [0, *cuts.tolist(), b - a]
                    letters = segment[bounds[:-1]].tolist()
                    lengths = [bounds[i + 1] - bounds[i] for i in range(len(letters))]
                    q_end = runner.run_runs(node.q, letters, lengths)
            if q_end < 0:
                continue
            for keyframe, primitive_k in variants:
                heading = node.heading + keyframe.heading_change_rad
                if fm is not None and not step_ok(fm, previous, here, Contact(nx, ny, nz, heading)):
                    continue
                cost_key = (id(primitive_k), round(rise, 9))
                cost = self._cost_cache.get(cost_key)
                if cost is None:
                    cost = primitive_k.step_cost(rise, self.r_matrix, self.g_matrix)
                    self._cost_cache[cost_key] = cost
                g = node.g + cost
                key = None
                if admit is not None:
                    key = admit(q_end, nx, ny, heading, v1, z1, g)
                    if key is None:
                        continue
                children.append((SearchNode(q_end, nx, ny, nz, heading, v1, z1, g, node, keyframe, primitive_k,
                                            rise, cost), key))
        return children
