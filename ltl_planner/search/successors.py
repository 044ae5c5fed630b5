"""SUCCESSORS of Algorithm 1: primitives applied to a search state, sampled and checked (Sec. V)."""

import math

import numpy as np

from ltl_planner.environment.geometry import AxisBox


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

    def __init__(self, env, rules, library, runner, propositions, r_matrix, g_matrix):
        self.env = env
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
        boxes = [o.box.inflated(clearance) for o in env.obstacles]
        self.obstacle_lo = np.array([b.min_xy for b in boxes]).reshape(-1, 2)
        self.obstacle_hi = np.array([b.max_xy for b in boxes]).reshape(-1, 2)
        box_regions = [(i, r) for i, p in enumerate(propositions) for r in env.regions_of(p)
                       if isinstance(r.shape, AxisBox)]
        self.region_lo = np.array([r.shape.min_xy for _, r in box_regions]).reshape(-1, 2)
        self.region_hi = np.array([r.shape.max_xy for _, r in box_regions]).reshape(-1, 2)
        self.region_bits = np.array([1 << i for i, _ in box_regions], dtype=np.int64)
        self.polygon_regions = [(1 << i, r.shape) for i, p in enumerate(propositions)
                                for r in env.regions_of(p) if not isinstance(r.shape, AxisBox)]
        self.max_rise = env.robot.max_step_rise_m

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

    def collides(self, xs, ys) -> bool:
        """Any sample outside the world (less clearance) or inside an inflated obstacle."""
        x0, y0, x1, y1 = self.inner
        if xs.min() < x0 or xs.max() > x1 or ys.min() < y0 or ys.max() > y1:
            return True
        if not len(self.obstacle_lo):
            return False
        hit = ((xs[:, None] >= self.obstacle_lo[:, 0]) & (xs[:, None] <= self.obstacle_hi[:, 0])
               & (ys[:, None] >= self.obstacle_lo[:, 1]) & (ys[:, None] <= self.obstacle_hi[:, 1]))
        return bool(hit.any())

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

    def expand(self, node: SearchNode) -> list:
        """Children (SearchNode) of ``node``: Alg. 1 lines 3-11."""
        children = []
        c, s = math.cos(node.heading), math.sin(node.heading)
        env = self.env
        for (length, v1, z1, _), keyframes in self.keyframes(node).items():
            primitive = self.library.get(node.v0, node.z0, keyframes[0])
            if primitive is None:
                continue
            nx, ny = node.x + length * c, node.y + length * s
            if not env.foot_placement_ok(nx, ny):
                continue
            nz = env.terrain.height_scalar(nx, ny)
            rise = nz - node.z
            if abs(rise) > self.max_rise:
                continue
            xs = node.x + c * primitive.x
            ys = node.y + s * primitive.x
            if self.collides(xs, ys):
                continue
            q_end = self.runner.run(node.q, self.label_masks(xs, ys))
            if q_end < 0:
                continue
            for keyframe in keyframes:
                primitive_k = self.library.get(node.v0, node.z0, keyframe)
                cost_key = (primitive_k, round(rise, 9))
                cost = self._cost_cache.get(cost_key)
                if cost is None:
                    cost = primitive_k.step_cost(rise, self.r_matrix, self.g_matrix)
                    self._cost_cache[cost_key] = cost
                children.append(SearchNode(q_end, nx, ny, nz, node.heading + keyframe.heading_change_rad,
                                           v1, z1, node.g + cost, node, keyframe, primitive_k, rise, cost))
        return children
