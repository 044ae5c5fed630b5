"""The compiled search engine: the same A* as astar.py + successors.py, run by _astar_core.c.

Both engines expand the same nodes in the same order and return the same plan (checked on every
Table I case by tests/ltl_planner/test_search_compiled.py); the compiled one exists because the
Python engine needs 20-35 us per expansion and Table I expands ~700k nodes (docs/planner.md).

What the C core gets, flattened here once per search: the automaton table, the heuristic field of
GridHeuristic, the turning bound's boxes and arcs, obstacles and regions, the terrain pieces (for
its own exact ports of Terrain.height_scalar, Environment.foot_placement_ok and
Terrain.actions_at; the bucket grids of the Python engine are not needed at C speed), and the
lattice constants. What stays in Python behind callbacks: the keyframe rules and primitives (one
template per start speed, start height and action set, built on first use exactly as
SuccessorGenerator._template does), the step cost per distinct rise, and ``should_stop``.
"""

import importlib
import math

import numpy as np

from ltl_planner.environment import footholds
from ltl_planner.environment.environment import MAX_FOOT_SLOPE
from ltl_planner.environment.terrain import DIRECTIONS
from ltl_planner.exceptions import PlannerUsageError
from ltl_planner.search.astar import SearchOutcome
from ltl_planner.search.successors import SearchNode

_CHECK_EVERY = 128  # expansions between should_stop / timeout polls, as in astar.astar


def load_core():
    """The compiled module, or raise PlannerUsageError saying how to build it."""
    try:
        return importlib.import_module("ltl_planner.search._astar_core")
    except ImportError as error:
        raise PlannerUsageError(
            f"the compiled search engine ltl_planner.search._astar_core is not built ({error}); build it with "
            "`make setup` (or `pip install -e .` / `colcon build` in a ROS workspace), or pass engine=\"python\" "
            "to plan() for the pure-Python engine") from error


def core_available() -> bool:
    """True when the compiled engine can be imported."""
    try:
        load_core()
    except PlannerUsageError:
        return False
    return True


class _Probe:
    """The attributes SuccessorGenerator._template reads from a node."""

    __slots__ = ("x", "y", "v0", "z0")

    def __init__(self, x, y, v0, z0):
        self.x, self.y, self.v0, self.z0 = x, y, v0, z0


def _turn_arrays(turn, num_states: int) -> dict:
    """TurnBound (search/turn_bound.py) as flat arrays; see turn_chain in _astar_core.c."""
    mode = np.zeros(num_states, dtype=np.int64)
    value_starts, value_boxes = [0], []
    pair_starts, pair_has_later = [0], []
    b1_starts, b1_boxes = [0], []
    arc_starts, arcs = [0], []
    for q in range(num_states):
        boxes = [] if turn is None else (turn.boxes[q] or [])
        value_boxes.extend(boxes)
        value_starts.append(len(value_boxes))
        pairs = None if turn is None else turn.next_arcs[q]
        if pairs is not None:
            mode[q] = 1
            for first, per_b1 in pairs:
                pair_has_later.append(1 if per_b1 else 0)
                for b1 in first:
                    b1_boxes.append(b1)
                    for arc in (per_b1[b1] if per_b1 else []):
                        arcs.append((0.0, 0.0, 1.0) if arc is None else (arc[0], arc[1], 0.0))
                    arc_starts.append(len(arcs))
                b1_starts.append(len(b1_boxes))
        pair_starts.append(len(pair_has_later))
    return {
        "turn_mode": mode,
        "turn_value_box_starts": np.array(value_starts, dtype=np.int64),
        "turn_value_boxes": np.array(value_boxes, dtype=float).reshape(-1),
        "turn_pair_starts": np.array(pair_starts, dtype=np.int64),
        "turn_pair_has_later": np.array(pair_has_later, dtype=np.int64),
        "turn_b1_starts": np.array(b1_starts, dtype=np.int64),
        "turn_b1": np.array(b1_boxes, dtype=float).reshape(-1),
        "turn_arc_starts": np.array(arc_starts, dtype=np.int64),
        "turn_arcs": np.array(arcs, dtype=float).reshape(-1),
    }


def _terrain_arrays(env) -> dict:
    """Terrain and collision data for the C ports of height_scalar, foot_placement_ok, actions_at."""
    terrain = env.terrain
    names = sorted(terrain.action_names)  # bit i = names[i]; index order = string order (ties)
    bit = {name: i for i, name in enumerate(names)}
    pieces = []
    for x0, y0, x1, y1, height, ramp in terrain._compiled():
        if ramp is None:
            pieces.append((x0, y0, x1, y1, height, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0))
        else:
            (ux, uy), _ = DIRECTIONS[ramp.direction]
            pieces.append((x0, y0, x1, y1, 0.0, 1.0, ramp.start_xy[0], ramp.start_xy[1], ux, uy,
                           ramp.start_height_m, ramp.end_height_m, ramp.length_m))
    levels = [(*level.box.min_xy, *level.box.max_xy, level.height_m, float(bit[level.action]))
              for level in terrain.levels]
    slopes = [(*piece.footprint.min_xy, *piece.footprint.max_xy, piece.approach_m, float(bit[piece.action]))
              for piece in (*terrain.stairs, *terrain.ramps)]
    raw_obstacles = [(*o.box.min_xy, *o.box.max_xy) for o in env.obstacles]
    return {
        "terrain_pieces": np.array(pieces, dtype=float).reshape(-1),
        "levels": np.array(levels, dtype=float).reshape(-1),
        "slopes": np.array(slopes, dtype=float).reshape(-1),
        "raw_obstacles": np.array(raw_obstacles, dtype=float).reshape(-1),
        "ground_height": float(terrain.ground_height_m), "ground_action": float(bit[terrain.ground_action]),
        "bounds_x0": float(env.bounds.min_xy[0]), "bounds_y0": float(env.bounds.min_xy[1]),
        "bounds_x1": float(env.bounds.max_xy[0]), "bounds_y1": float(env.bounds.max_xy[1]),
        "clearance": float(env.robot.clearance_m), "foot_edge_margin": float(env.robot.foot_edge_margin_m),
        "max_foot_slope": float(MAX_FOOT_SLOPE),
    }


def _foothold_arrays(foothold_map) -> dict:
    """The FootholdMap (footholds.py) of the search, for the C port of footholds.step_ok; disabled when None."""
    fm = foothold_map
    if fm is None:
        empty_d, empty_q = np.zeros(0, dtype=float), np.zeros(1, dtype=np.int64)
        arrays = {"foothold_pieces": empty_d, "foothold_ramps": empty_d, "foothold_cells": empty_d,
                  "foothold_bucket_starts": empty_q, "foothold_bucket_cells": np.zeros(0, dtype=np.int64),
                  "foothold_bucket_uniform": np.zeros(0, dtype=np.int64)}
        numbers = dict.fromkeys(("foothold_half_width", "foothold_drop_edge", "foothold_base", "foothold_per_drop",
                                 "foothold_lateral_min", "foothold_clearance", "foothold_bucket",
                                 "foothold_tolerance", "foothold_max_slope", "foothold_nx", "foothold_ny",
                                 "foothold_leg_ahead", "foothold_leg_behind", "foothold_leg_clearance",
                                 "foothold_step_to_rise", "foothold_drop_margin_per_drop"), 0.0)
        return {"foothold_enabled": 0.0, **arrays, **numbers}
    model = fm.model
    starts = np.cumsum([0] + [len(cells) for cells in fm.bucket_cells]).astype(np.int64)
    return {
        "foothold_enabled": 1.0,
        "foothold_pieces": np.array(fm.pieces, dtype=float).reshape(-1),
        "foothold_ramps": np.array(fm.ramp_rows, dtype=float).reshape(-1),
        "foothold_cells": np.array(fm.cells, dtype=float).reshape(-1),
        "foothold_bucket_starts": starts,
        "foothold_bucket_cells": np.array([k for cells in fm.bucket_cells for k in cells], dtype=np.int64),
        "foothold_bucket_uniform": np.array(fm.bucket_uniform, dtype=np.int64),
        "foothold_half_width": float(model.half_width_m), "foothold_drop_edge": float(fm.drop_edge_m),
        "foothold_base": float(model.step_down_base_m), "foothold_per_drop": float(model.step_down_per_drop),
        "foothold_lateral_min": float(model.lateral_separation_min_m),
        "foothold_clearance": float(model.obstacle_clearance_m), "foothold_bucket": float(footholds._BUCKET_M),
        "foothold_tolerance": float(footholds.HEIGHT_TOLERANCE_M),
        "foothold_max_slope": float(MAX_FOOT_SLOPE),
        "foothold_nx": float(fm.nx), "foothold_ny": float(fm.ny),
        "foothold_leg_ahead": float(model.leg_ahead_m), "foothold_leg_behind": float(model.leg_behind_m),
        "foothold_leg_clearance": float(model.leg_clearance_m), "foothold_step_to_rise": float(model.step_to_rise_m),
        "foothold_drop_margin_per_drop": float(model.drop_margin_per_drop),
    }


def probe_steps(env, model, rows) -> list:
    """C step_ok (footholds.step_ok's port) of rows [(previous Contact or None, a, b)]; for tests."""
    flat = []
    for previous, a, b in rows:
        flat.extend([0.0 if previous is None else 1.0, *(a if previous is None else previous), *a, *b])
    problem = {**_terrain_arrays(env), **_foothold_arrays(footholds.foothold_map(env, model))}
    return load_core().probe_steps(problem, np.array(flat, dtype=float))


def probe_terrain(env, xs, ys) -> list:
    """[(foot_ok, height, actions frozenset)] from the C ports of foot_placement_ok + height_scalar and
    actions_at at the points (xs, ys); for tests against the Environment."""
    names = sorted(env.terrain.action_names)
    rows = load_core().probe_terrain(_terrain_arrays(env), np.ascontiguousarray(xs, dtype=float),
                                     np.ascontiguousarray(ys, dtype=float))
    return [(bool(ok), height, frozenset(n for i, n in enumerate(names) if mask >> i & 1))
            for ok, height, mask in rows]


class CompiledSearch:
    """One search of a PlanningProblem with the compiled core (see the module docstring)."""

    def __init__(self, problem, heuristic_kind: str, with_turn_bound: bool, lattice):
        self.core = load_core()
        self.generator = generator = problem.generator
        runner, grid = problem.runner, problem.grid
        self._variants = []       # variant id -> (keyframe, primitive)
        self._variant_ids = {}    # id(primitive) -> variant id
        regions, polygon_starts, vertices = [], [0], []
        for bit, (x0, y0, x1, y1), polygon in generator.region_tests:
            regions.append((float(bit), x0, y0, x1, y1))
            if polygon is not None:
                vertices.extend(tuple(v) for v in polygon.vertices)
            polygon_starts.append(len(vertices))
        field = grid.field(heuristic_kind)
        turn = problem.turn if with_turn_bound else None
        bins = 1 if lattice is None else max(1, round(2 * math.pi / lattice.heading_rad))
        self.problem = {
            "table": np.array(runner.table, dtype=np.int64),
            "sink": np.array(runner.sink, dtype=np.uint8),
            "accepting": np.array(runner.accepting, dtype=np.uint8),
            "field": np.ascontiguousarray(field, dtype=float),
            "heuristic_origin_x": float(grid.origin[0]), "heuristic_origin_y": float(grid.origin[1]),
            "heuristic_cell": float(grid.cell_m),
            "turn_cost_per_rad": 0.0 if turn is None else float(turn.cost_per_rad),
            **_turn_arrays(turn, len(runner.table)),
            "inner_x0": generator.inner[0], "inner_y0": generator.inner[1],
            "inner_x1": generator.inner[2], "inner_y1": generator.inner[3],
            "obstacles": np.array(generator.obstacle_boxes, dtype=float).reshape(-1),
            "regions": np.array(regions, dtype=float).reshape(-1),
            "region_polygon_starts": np.array(polygon_starts, dtype=np.int64),
            "polygon_vertices": np.array(vertices, dtype=float).reshape(-1),
            "max_rise": float(generator.max_rise),
            **_terrain_arrays(generator.env),
            **_foothold_arrays(generator.foothold_map),
            "inv_position": 0.0 if lattice is None else 1.0 / lattice.position_m,
            "inv_heading": 0.0 if lattice is None else 1.0 / lattice.heading_rad,
            "dims": (len(runner.table), len(runner.table[0]), grid.nx, grid.ny, bins, lattice is not None,
                     turn is not None),
        }

    # --- callbacks (called by the C core with the GIL held) --------------------------------------
    def _template(self, v0: float, z0: float, action_mask: int, x: float, y: float):
        groups, samples, starts, reach = self.generator._template(_Probe(x, y, v0, z0))
        group_rows, variant_starts, dpsi, ids = [], [0], [], []
        for length, v1, z1, _, variants in groups:
            group_rows.append((length, v1, z1))
            for keyframe, primitive in variants:
                index = self._variant_ids.get(id(primitive))
                if index is None:
                    index = self._variant_ids[id(primitive)] = len(self._variants)
                    self._variants.append((keyframe, primitive))
                dpsi.append(keyframe.heading_change_rad)
                ids.append(index)
            variant_starts.append(len(ids))
        return (np.ascontiguousarray(samples, dtype=float), np.asarray(starts, dtype=np.int64),
                np.array(group_rows, dtype=float).reshape(-1), np.array(variant_starts, dtype=np.int64),
                np.array(dpsi, dtype=float), np.array(ids, dtype=np.int64), float(reach))

    def _cost(self, variant_id: int, rise: float) -> float:
        generator = self.generator
        _, primitive = self._variants[variant_id]
        key = (id(primitive), round(rise, 9))
        cost = generator._cost_cache.get(key)
        if cost is None:
            cost = generator._cost_cache[key] = primitive.step_cost(rise, generator.r_matrix, generator.g_matrix)
        return float(cost)

    # --- the search ------------------------------------------------------------------------------
    def run(self, start: SearchNode, timeout_s=None, max_expansions=None, should_stop=None) -> SearchOutcome:
        """Same contract as astar.astar (statuses, counts, reasons); ``goal`` a SearchNode chain."""
        callbacks = (self._template, self._cost, should_stop)
        status, expanded, generated, _, chain = self.core.search(
            self.problem, (start.q, start.x, start.y, start.z, start.heading, start.v0, start.z0), callbacks,
            -1.0 if timeout_s is None else float(timeout_s), -1 if max_expansions is None else int(max_expansions),
            _CHECK_EVERY)
        if status == "start_infeasible":
            return SearchOutcome("infeasible", None, 0, 1, "the start state cannot reach acceptance")
        if status == "succeeded":
            return SearchOutcome(status, self._nodes(start, chain), expanded, generated)
        reason = {
            "cancelled": "cancelled by the caller",
            "timeout": f"no plan within {timeout_s} s",
            "budget": f"node budget of {max_expansions} expansions exhausted",
            "infeasible": "search space exhausted: no sequence of motion primitives satisfies the task",
        }[status]
        return SearchOutcome(status, None, expanded, generated, reason)

    def _nodes(self, start: SearchNode, chain: list) -> SearchNode:
        node = start
        for q, x, y, z, heading, v0, z0, g, rise, cost, variant in chain[1:]:
            keyframe, primitive = self._variants[variant]
            node = SearchNode(q, x, y, z, heading, v0, z0, g, node, keyframe, primitive, rise, cost)
        return node
