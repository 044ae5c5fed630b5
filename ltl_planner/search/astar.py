"""A* / uniform-cost search over the successors of Alg. 1 (paper Sec. V)."""

import heapq
import itertools
import time
from dataclasses import dataclass


@dataclass
class SearchOutcome:
    """What the search loop found. ``goal`` is the accepting node or None."""

    status: str  # "succeeded" | "infeasible" | "timeout" | "budget" | "cancelled"
    goal: object
    expanded_nodes: int
    generated_nodes: int
    reason: str = ""


def astar(start, generator, heuristic, lattice=None, timeout_s=None, max_expansions=None,
          should_stop=None, check_every: int = 128) -> SearchOutcome:
    """Best-first search on f = g + h; goal test on expansion so the first goal popped is optimal.

    ``heuristic(node) -> float`` (inf prunes the node), ``lattice`` a Lattice or None for no
    duplicate detection (a tree search, as in the paper-faithful baseline). Ties on f prefer the
    larger g (deeper nodes), then insertion order.
    """
    started = time.perf_counter()
    counter = itertools.count()
    h0 = heuristic(start)
    if h0 == float("inf"):
        return SearchOutcome("infeasible", None, 0, 1, "the start state cannot reach acceptance")
    key_of = None if lattice is None else lattice.key_function()
    open_heap = [(h0, -start.g, next(counter), start, None if key_of is None else key_of(start))]
    best_g = {}
    closed = set()
    if lattice is not None:
        best_g[open_heap[0][4]] = start.g
    runner = generator.runner
    admit = None
    if lattice is not None:
        values_key = lattice.values_key_function()
        infinity = float("inf")

        def admit(q, x, y, heading_rad, v0_mps, z0_m, g):
            # Duplicate detection before the child node is even built (most children are pruned).
            key = values_key(q, x, y, heading_rad, v0_mps, z0_m)
            if key in closed or best_g.get(key, infinity) <= g:
                return None
            best_g[key] = g
            return key
    expanded = 0
    generated = 1
    while open_heap:
        _, _, _, node, key = heapq.heappop(open_heap)
        if key is not None:
            if key in closed:
                continue
            closed.add(key)
        if runner.accepting[node.q]:
            return SearchOutcome("succeeded", node, expanded, generated)
        expanded += 1
        if expanded % check_every == 0:
            if should_stop is not None and should_stop():
                return SearchOutcome("cancelled", None, expanded, generated, "cancelled by the caller")
            if timeout_s is not None and time.perf_counter() - started > timeout_s:
                return SearchOutcome("timeout", None, expanded, generated, f"no plan within {timeout_s} s")
        if max_expansions is not None and expanded > max_expansions:
            return SearchOutcome("budget", None, expanded - 1, generated,
                                 f"node budget of {max_expansions} expansions exhausted")
        for child, key in generator.expand_admitted(node, admit):
            h = heuristic(child)
            if h == float("inf"):
                continue
            generated += 1
            heapq.heappush(open_heap, (child.g + h, -child.g, next(counter), child, key))
    return SearchOutcome("infeasible", None, expanded, generated,
                         "search space exhausted: no sequence of motion primitives satisfies the task")

