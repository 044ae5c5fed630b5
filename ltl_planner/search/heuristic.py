"""Admissible heuristics for the LTL-constrained A* (paper Sec. V), all built on one top-view grid.

* ``nearest``: the paper's first idea: Euclidean distance from the CoM to the cells whose labels
  move the automaton to a lower level set.
* ``levelset_euclidean``: the paper's heuristic: ``nearest`` plus the set-to-set distances between
  the trigger sets of the following level sets down to Q_0.
* ``product``: a shortest path on the product of the automaton with an 8-connected grid of cells
  of size r, respecting obstacles (a maze is not a straight line) and sinks. Admissible because
  any CoM path of length L can be cut into ceil(L / r) pieces of length <= r; consecutive cut
  points lie in 8-adjacent cells, and with each cell's label set dilated by its 8 neighbours every
  automaton event and every non-sink continuation of the true path is available in the relaxed
  graph; hence D <= L / r + 1 moves, and h = r (D - 1) <= L <= cost (rho >= step length).
  Cells count as blocked only when wholly inside an obstacle grown by clearance minus the largest
  gap between two CoM samples, so no point of an accepted path lies in one.
* ``levelset`` (default): max(product, levelset_euclidean).

A start cell with no finite product distance proves the task infeasible (the relaxation only
adds behaviours), which is the millisecond pre-check.
"""

import math

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from ltl_planner.environment.geometry import AxisBox, Polygon

_EPS_COST = 1e-9  # csgraph drops zero-weight edges; events cost this instead of 0


class GridHeuristic:
    """Precomputed heuristic fields over a grid of ``cell_m`` cells for one (environment, automaton)."""

    def __init__(self, env, dfa, table, cell_m: float, max_sample_gap_m: float):
        self.env = env
        self.cell_m = cell_m
        lo, hi = env.bounds.min_xy, env.bounds.max_xy
        self.origin = lo
        self.nx = int(math.ceil((hi[0] - lo[0]) / cell_m))
        self.ny = int(math.ceil((hi[1] - lo[1]) / cell_m))
        self.num_states = dfa.num_states
        self.table = table
        self.accepting = [dfa.is_accepting(q) for q in range(dfa.num_states)]
        self.sink = [dfa.is_sink(q) for q in range(dfa.num_states)]
        self.levels = [dfa.level(q) for q in range(dfa.num_states)]
        xs = lo[0] + (np.arange(self.nx) + 0.5) * cell_m
        ys = lo[1] + (np.arange(self.ny) + 0.5) * cell_m
        self.cx, self.cy = np.meshgrid(xs, ys, indexing="ij")  # (nx, ny)
        self.blocked = self._blocked(max(env.robot.clearance_m - max_sample_gap_m, 0.0))
        self.possible = self._possible_masks(dfa.propositions)  # (nx, ny, 2^n)
        self.possible_dilated = self._dilate(self.possible)
        self.product = self._product_distances()
        self.euclid_nearest, self.euclid_levelset = self._euclidean_fields()

    # --- cells --------------------------------------------------------------------------------
    def cell_of(self, x: float, y: float):
        i = min(max(int((x - self.origin[0]) / self.cell_m), 0), self.nx - 1)
        j = min(max(int((y - self.origin[1]) / self.cell_m), 0), self.ny - 1)
        return i, j

    def _cell_boxes(self):
        h = self.cell_m / 2
        return self.cx - h, self.cy - h, self.cx + h, self.cy + h

    def _blocked(self, margin_m: float) -> np.ndarray:
        x0, y0, x1, y1 = self._cell_boxes()
        blocked = np.zeros(self.cx.shape, dtype=bool)
        for obstacle in self.env.obstacles:
            box = obstacle.box.inflated(margin_m)
            blocked |= ((x0 >= box.min_xy[0]) & (x1 <= box.max_xy[0])
                        & (y0 >= box.min_xy[1]) & (y1 <= box.max_xy[1]))
        return blocked

    def _possible_masks(self, propositions) -> np.ndarray:
        """possible[i, j, m]: label mask m may occur somewhere in cell (i, j) (a superset)."""
        x0, y0, x1, y1 = self._cell_boxes()
        must = np.zeros(self.cx.shape, dtype=np.int64)
        may = np.zeros(self.cx.shape, dtype=np.int64)
        for bit, prop in enumerate(propositions):
            for region in self.env.regions_of(prop):
                box = region.shape.bounding_box
                touches = ((x1 >= box.min_xy[0]) & (x0 <= box.max_xy[0])
                           & (y1 >= box.min_xy[1]) & (y0 <= box.max_xy[1]))
                may |= touches.astype(np.int64) << bit
                if isinstance(region.shape, AxisBox):
                    inside = ((x0 >= box.min_xy[0]) & (x1 <= box.max_xy[0])
                              & (y0 >= box.min_xy[1]) & (y1 <= box.max_xy[1]))
                    must |= inside.astype(np.int64) << bit
                elif isinstance(region.shape, Polygon):
                    pass  # never forced on: a superset of the possible labels stays admissible
        masks = np.arange(1 << len(propositions), dtype=np.int64)
        return ((masks[None, None, :] & must[..., None]) == must[..., None]) & \
               ((masks[None, None, :] & ~may[..., None]) == 0)

    @staticmethod
    def _dilate(possible: np.ndarray) -> np.ndarray:
        footprint = np.ones((3, 3, 1), dtype=bool)
        return ndimage.binary_dilation(possible, structure=footprint)

    # --- product-graph distances ----------------------------------------------------------------
    def _product_distances(self) -> np.ndarray:
        nq, nx, ny = self.num_states, self.nx, self.ny
        ncell = nx * ny
        index = np.arange(ncell).reshape(nx, ny)
        free = ~self.blocked
        rows, cols, weights = [], [], []
        table = np.asarray(self.table)  # (Q, 2^n)
        for q in range(nq):
            if self.sink[q] or self.accepting[q]:
                continue
            targets = table[q]  # next state per mask
            ok_mask = np.array([not self.sink[t] for t in targets])
            stay_ok = (self.possible_dilated & ok_mask[None, None, :]).any(axis=2) & free
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    if di == 0 and dj == 0:
                        continue
                    src_i = slice(max(0, -di), nx - max(0, di))
                    src_j = slice(max(0, -dj), ny - max(0, dj))
                    dst_i = slice(max(0, di), nx - max(0, -di))
                    dst_j = slice(max(0, dj), ny - max(0, -dj))
                    src, dst = index[src_i, src_j], index[dst_i, dst_j]
                    allowed = stay_ok[dst_i, dst_j] & free[src_i, src_j]
                    rows.append(q * ncell + src[allowed])
                    cols.append(q * ncell + dst[allowed])
                    weights.append(np.ones(int(allowed.sum())))
            for q2 in set(int(t) for t in targets):
                if q2 == q or self.sink[q2]:
                    continue
                event = (self.possible_dilated & (targets == q2)[None, None, :]).any(axis=2) & free
                cells = index[event]
                rows.append(q * ncell + cells)
                cols.append(q2 * ncell + cells)
                weights.append(np.full(cells.size, _EPS_COST))
        sources = [q * ncell + c for q in range(nq) if self.accepting[q] for c in index[free]]
        distances = np.full(nq * ncell, np.inf)
        if rows and sources:
            rows_a, cols_a, w_a = np.concatenate(rows), np.concatenate(cols), np.concatenate(weights)
            # Distances *to* the accepting cells: run Dijkstra on the reversed graph.
            graph = coo_matrix((w_a, (cols_a, rows_a)), shape=(nq * ncell, nq * ncell)).tocsr()
            distances = dijkstra(graph, directed=True, indices=np.array(sources), min_only=True)
        elif sources:
            distances[np.array(sources)] = 0.0
        distances = np.round(distances)  # event edges add only 1e-9 each
        return distances.reshape(nq, nx, ny)

    def product_value(self, q: int, x: float, y: float) -> float:
        """r * (D - 1) clipped at 0, +inf when no accepting state is reachable even in the relaxation."""
        i, j = self.cell_of(x, y)
        d = self.product[q, i, j]
        if self.accepting[q]:
            return 0.0
        return self.cell_m * max(d - 1.0, 0.0)

    # --- Euclidean level-set heuristic of the paper ---------------------------------------------
    def _euclidean_fields(self):
        nq = self.num_states
        table = np.asarray(self.table)
        diag = self.cell_m * math.sqrt(2.0)
        nearest = np.zeros((nq, self.nx, self.ny))
        level_trigger = {}
        for q in range(nq):
            level = self.levels[q]
            if level is None or level == 0:
                continue
            lower = np.array([self.levels[t] is not None and self.levels[t] < level for t in table[q]])
            trigger = (self.possible & lower[None, None, :]).any(axis=2)
            level_trigger.setdefault(level, np.zeros_like(trigger))
            level_trigger[level] |= trigger
        # The automaton may wander inside a level set, so the set to reach is where *any* state of
        # the level can drop to the next one (a per-state set would not be a lower bound).
        level_field = {level: self._distance_to(trigger, diag) for level, trigger in level_trigger.items()}
        for q in range(nq):
            if self.levels[q] in level_field:
                nearest[q] = level_field[self.levels[q]]
        # Set-to-set distance from the cells where level j+1 is left to those where level j is left.
        max_level = max([lv for lv in self.levels if lv is not None] or [0])
        chain = [0.0] * (max_level + 2)
        for j in range(1, max_level):
            if j in level_trigger and j + 1 in level_trigger and level_trigger[j].any():
                gap = level_field[j][level_trigger[j + 1]]
                chain[j] = float(gap.min()) if gap.size else math.inf
        levelset = nearest.copy()
        for q in range(nq):
            level = self.levels[q]
            if level is None or level <= 1:
                continue
            levelset[q] += sum(chain[j] for j in range(1, level))
        return nearest, levelset

    def _distance_to(self, target: np.ndarray, diag_m: float) -> np.ndarray:
        if not target.any():
            return np.full(target.shape, np.inf)
        field = ndimage.distance_transform_edt(~target) * self.cell_m
        return np.maximum(field - diag_m, 0.0)

    def value(self, kind: str, q: int, x: float, y: float) -> float:
        """The heuristic ``kind`` at automaton state q and CoM (x, y) [same unit as the cost]."""
        if kind == "none" or self.accepting[q]:
            return 0.0
        i, j = self.cell_of(x, y)
        if kind == "nearest":
            return float(self.euclid_nearest[q, i, j])
        if kind == "levelset_euclidean":
            return float(self.euclid_levelset[q, i, j])
        product = self.product_value(q, x, y)
        if kind == "product":
            return product
        return max(product, float(self.euclid_levelset[q, i, j]))

    def field(self, kind: str) -> np.ndarray:
        """The heuristic ``kind`` as a (num_states, nx, ny) array: ``value`` at every cell (accepting rows 0)."""
        if kind == "none":
            return np.zeros((self.num_states, self.nx, self.ny))
        with np.errstate(invalid="ignore"):
            product = self.cell_m * np.maximum(self.product - 1.0, 0.0)
        fields = {"nearest": self.euclid_nearest, "levelset_euclidean": self.euclid_levelset,
                  "product": product}
        field = fields.get(kind)
        if field is None:
            field = np.maximum(product, self.euclid_levelset)
        field = np.array(field, dtype=float)
        for q in range(self.num_states):
            if self.accepting[q]:
                field[q] = 0.0
        return field

    def lookup(self, kind: str):
        """``value`` for one ``kind`` as a closure over a precomputed table (same numbers, ~5x faster).

        The search calls it once per generated node; the field is combined once here and read
        as nested lists, so a call is two clamped index computations and three list reads.
        """
        if kind == "none":
            return lambda q, x, y: 0.0
        field = self.field(kind)
        table = field.tolist()
        ox, oy, cell = self.origin[0], self.origin[1], self.cell_m
        last_i, last_j = self.nx - 1, self.ny - 1

        def value(q: int, x: float, y: float) -> float:
            i = int((x - ox) / cell)  # exactly cell_of's arithmetic
            j = int((y - oy) / cell)
            i = 0 if i < 0 else (last_i if i > last_i else i)
            j = 0 if j < 0 else (last_j if j > last_j else j)
            return table[q][i][j]

        return value

    def reachable(self, q: int, x: float, y: float) -> bool:
        """False proves that no plan exists from this state (relaxation has no accepting path)."""
        i, j = self.cell_of(x, y)
        return bool(np.isfinite(self.product[q, i, j]))
