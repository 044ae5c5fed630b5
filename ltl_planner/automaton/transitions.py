"""The transition function h as per-state decision diagrams over the letter bits.

The alphabet is 2^AP, so a dense table has 2^|AP| columns per state; the
diagrams instead cost what the automaton itself needs.  Each state q has a
root *reference*; a reference ``r >= 0`` is an inner node that tests bit
``node_var[r]`` of the letter (bit i = proposition i) and continues with
``node_low[r]`` (bit clear) or ``node_high[r]`` (bit set); a reference ``r < 0``
is the leaf "successor state ``~r``".  No bit is tested twice on a path, no inner
node has two equal children (the diagram is reduced), so a state's diagram tests exactly the
propositions its successor depends on and at most once each.  The tested bits follow the translation's variable order
(propositions by first occurrence in the formula), not necessarily increasing.
Inner nodes are shared between states and numbered children first.
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ltl_planner.automaton.deadline import Deadline

MAX_DIAGRAM_NODES = 2_000_000
"""Most decision-diagram nodes one exploration or product may create (about 200 MB):
a DFA can be small in states and still have exponentially large transitions
(G p1 & F p2 & ... & F pk: 3^k nodes)."""

DENSE_STEP_PROPOSITIONS = 12
"""Up to this many propositions (and Dfa's MAX_TABLE_ENTRIES), ``Dfa.step_mask`` is one
lookup in the dense table, as the planner's hot loop expects, and the renderings list
the letters of each edge; above, ``step_mask`` walks the state's decision diagram (at
most one test per proposition the state reads) and edges are drawn from its paths."""


@dataclass(frozen=True)
class TransitionDiagram:
    """h(q, letter) for every state, as shared reduced decision diagrams.

    Attributes:
        roots: ``roots[q]`` reference of state q's diagram.
        node_var: ``node_var[r]`` letter bit tested by inner node r.
        node_low: ``node_low[r]`` reference followed when that bit is 0.
        node_high: ``node_high[r]`` reference followed when that bit is 1.
    """

    roots: tuple
    node_var: tuple
    node_low: tuple
    node_high: tuple

    def relabelled(self, bit_of_var: tuple) -> "TransitionDiagram":
        """The same diagrams with each node's BDD variable v replaced by its letter bit
        ``bit_of_var[v]`` (the translation orders variables by first occurrence in
        the formula, letters are bitmasks over the sorted propositions)."""
        return TransitionDiagram(self.roots, tuple(bit_of_var[v] for v in self.node_var),
                                 self.node_low, self.node_high)

    @property
    def num_states(self) -> int:
        """Number of states (one root each)."""
        return len(self.roots)

    def step(self, q: int, mask: int) -> int:
        """h(q, letter) for the letter ``mask``; at most one test per proposition q reads."""
        r = self.roots[q]
        var, low, high = self.node_var, self.node_low, self.node_high
        while r >= 0:
            r = high[r] if mask >> var[r] & 1 else low[r]
        return ~r

    def _first_letter_below(self, deadline: Deadline | None = None) -> tuple:
        """Per inner node, ``{t: smallest letter from the node to leaf t}`` (bits the
        paths do not test are 0).  Memoised per node, bottom-up: counting paths
        instead would be exponential for a guard like a parity.  Computed once."""
        cached = self.__dict__.get("_first_letter_cache")
        if cached is not None:
            return cached
        below: list = []
        var, low, high = self.node_var, self.node_low, self.node_high
        for r in range(len(var)):
            if deadline is not None and r % 256 == 0:
                deadline.check("numbering the states")
            result = {~low[r]: 0} if low[r] < 0 else dict(below[low[r]])
            bit = 1 << var[r]
            for t, mask in ({~high[r]: 0} if high[r] < 0 else below[high[r]]).items():
                mask |= bit
                if t not in result or mask < result[t]:
                    result[t] = mask
            below.append(result)
        # A cache, not state: the diagram itself stays frozen.
        self.__dict__["_first_letter_cache"] = tuple(below)
        return self.__dict__["_first_letter_cache"]

    def first_letters(self, q: int, deadline: Deadline | None = None) -> list:
        """``[(t, mask)]``: each successor t of q with the smallest letter leading to it,
        sorted by that letter (the order in which a scan of the letters meets them)."""
        r = self.roots[q]
        best = {~r: 0} if r < 0 else self._first_letter_below(deadline)[r]
        return sorted(best.items(), key=lambda item: item[1])

    @cached_property
    def _targets_below(self) -> tuple:
        """Per inner node, the set of leaf states below it (bottom-up, as above)."""
        below: list = []
        low, high = self.node_low, self.node_high
        for r in range(len(low)):
            lo, hi = low[r], high[r]
            a = {~lo} if lo < 0 else below[lo]
            b = {~hi} if hi < 0 else below[hi]
            below.append(a | b if a is not b else a)
        return tuple(below)

    def successors(self, q: int) -> tuple:
        """The distinct successor states of q, sorted."""
        r = self.roots[q]
        return (~r,) if r < 0 else tuple(sorted(self._targets_below[r]))

    def diagram_order(self, q: int, seen_nodes: set | None = None) -> list:
        """The successors of q in the order a depth-first walk of its diagram meets
        them (low child first): canonical, since the reduced diagram is.

        ``seen_nodes``: nodes walked before (updated); their leaves are left out,
        so a caller numbering states walks each shared node once in all."""
        result = []
        seen_states = set()
        seen_nodes = set() if seen_nodes is None else seen_nodes
        low, high = self.node_low, self.node_high
        stack = [self.roots[q]]
        while stack:
            r = stack.pop()
            if r < 0:
                if ~r not in seen_states:
                    seen_states.add(~r)
                    result.append(~r)
            elif r not in seen_nodes:
                seen_nodes.add(r)
                stack.append(high[r])
                stack.append(low[r])
        return result

    @cached_property
    def _arrays(self) -> tuple:
        # A dummy last node so that indexing with a leaf's -1 stays in bounds.
        return (np.asarray(self.node_var + (0,), dtype=np.int64),
                np.asarray(self.node_low + (-1,), dtype=np.int64),
                np.asarray(self.node_high + (-1,), dtype=np.int64))

    def _dense_rows(self, states, num_bits: int) -> np.ndarray:
        """Rows ``h(q, m)`` for m < 2**num_bits of the given states (int64 array)."""
        masks = np.arange(1 << num_bits, dtype=np.int64)
        var, low, high = self._arrays
        roots = np.asarray([self.roots[q] for q in states], dtype=np.int64)
        r = np.repeat(roots[:, None], masks.size, axis=1)
        letters = np.broadcast_to(masks, r.shape)
        inner = r >= 0
        # Each pass moves every letter one node down; paths test at most num_bits bits.
        while inner.any():
            at = r[inner]
            bit = (letters[inner] >> var[at]) & 1
            r[inner] = np.where(bit == 1, high[at], low[at])
            inner = r >= 0
        return ~r

    def canonical(self, by_letters: bool, deadline: Deadline | None = None) -> tuple:
        """``(diagram, old_of_new)``: states renumbered breadth-first from state 0, so
        that equal languages give equal numberings; ``old_of_new[k]`` is the old
        number of new state k.  Only for diagrams over letter bits.

        Args:
            by_letters: take the successors of a state in the order of the
                smallest letter leading to them, as a scan of the dense table meets
                them (:meth:`first_letters`: its cost grows with the number of
                successors below each node); else in :meth:`diagram_order`, each
                node walked once for all states (a node met again only leads to
                states already numbered), so it costs the diagram's size.
            deadline: checked every 256 states, if given.
        """
        order = {0: 0}
        queue = [0]
        head = 0
        walked: set = set()
        while head < len(queue):
            if deadline is not None and head % 256 == 0:
                deadline.check("numbering the states")
            q = queue[head]
            head += 1
            targets = [t for t, _ in self.first_letters(q, deadline)] if by_letters \
                else self.diagram_order(q, walked)
            for t in targets:
                if t not in order:
                    order[t] = len(queue)
                    queue.append(t)

        def leaf(r: int) -> int:
            return ~order[~r] if r < 0 else r

        diagram = TransitionDiagram(
            roots=tuple(leaf(self.roots[q]) for q in queue),
            node_var=self.node_var,
            node_low=tuple(leaf(r) for r in self.node_low),
            node_high=tuple(leaf(r) for r in self.node_high),
        )
        return diagram, queue

    def cubes(self, q: int) -> list:
        """``[(t, value, care)]``: the paths of q's diagram as disjoint cubes; a letter m
        follows the path iff ``m & care == value``; together they cover every letter."""
        result = []
        var, low, high = self.node_var, self.node_low, self.node_high
        stack = [(self.roots[q], 0, 0)]
        while stack:
            r, value, care = stack.pop()
            if r < 0:
                result.append((~r, value, care))
                continue
            bit = 1 << var[r]
            stack.append((high[r], value | bit, care | bit))
            stack.append((low[r], value, care | bit))
        return result

    def dense(self, num_bits: int) -> np.ndarray:
        """The dense table, ``(num_states, 2**num_bits)`` int64: row q, column m = h(q, m)."""
        table = np.empty((self.num_states, 1 << num_bits), dtype=np.int64)
        chunk = max(1, (1 << 20) >> num_bits)  # about 1 M entries per pass
        for start in range(0, self.num_states, chunk):
            states = range(start, min(start + chunk, self.num_states))
            table[start:start + len(states)] = self._dense_rows(states, num_bits)
        return table
