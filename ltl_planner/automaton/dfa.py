"""The task automaton A_phi = (Q, 2^AP, h, q0, Q_S, Q_F) of paper Sec. II-C, with the
level sets Q_0 = Q_F, Q_{i+1} of Sec. V used by the A* heuristic."""

from functools import cached_property

from ltl_planner.automaton.deadline import Deadline
from ltl_planner.automaton.exceptions import AutomatonUsageError, UnsatisfiableFormulaError
from ltl_planner.automaton.render import to_dot, to_hoa, to_text
from ltl_planner.automaton.transitions import DENSE_STEP_PROPOSITIONS, TransitionDiagram

MAX_TABLE_PROPOSITIONS = 16
"""Most propositions for which :attr:`Dfa.table` (2^|AP| columns per state) is built."""

MAX_TABLE_ENTRIES = 1 << 22
"""Most entries (states x 2^|AP|) of :attr:`Dfa.table`, about 35 MB of tuples."""


def compute_levels(transitions: TransitionDiagram, accepting: tuple,
                   deadline: Deadline | None = None) -> tuple:
    """Backward breadth-first search from Q_F: level i = fewest steps to Q_F (Sec. V).

    Runs on the decision diagrams, not on successor lists (a state can have
    exponentially many successors): a diagram node is labelled once, with the
    smallest level of a state below it, and a state's level is one more than
    its root's; linear in states + nodes."""
    tr = transitions
    num_states = tr.num_states
    num_nodes = len(tr.node_var)
    # Parents in the diagrams: for a node, the nodes above it and the states
    # whose root it is; for a state, the same for the leaf that names it.
    node_parents = [[] for _ in range(num_nodes)]
    leaf_parents = [[] for _ in range(num_states)]
    node_roots = [[] for _ in range(num_nodes)]
    leaf_roots = [[] for _ in range(num_states)]
    for r in range(num_nodes):
        for child in (tr.node_low[r], tr.node_high[r]):
            (leaf_parents[~child] if child < 0 else node_parents[child]).append(r)
    for q, root in enumerate(tr.roots):
        (leaf_roots[~root] if root < 0 else node_roots[root]).append(q)
    levels = [None] * num_states
    node_done = [False] * num_nodes
    frontier = [q for q in range(num_states) if accepting[q]]
    for q in frontier:
        levels[q] = 0
    level = 0
    while frontier:
        if deadline is not None:
            deadline.check("the level sets")
        level += 1
        nxt = []
        # Nodes that reach a state of the frontier, first reached now.
        stack = []
        for t in frontier:
            for q in leaf_roots[t]:
                if levels[q] is None:
                    levels[q] = level
                    nxt.append(q)
            for r in leaf_parents[t]:
                if not node_done[r]:
                    node_done[r] = True
                    stack.append(r)
        while stack:
            r = stack.pop()
            for q in node_roots[r]:
                if levels[q] is None:
                    levels[q] = level
                    nxt.append(q)
            for parent in node_parents[r]:
                if not node_done[parent]:
                    node_done[parent] = True
                    stack.append(parent)
        frontier = nxt
    return tuple(levels)


class Dfa:
    """Minimal complete DFA over the letters 2^AP, with symbolic transitions.

    A letter is a bitmask over :attr:`propositions`: bit i set means
    ``propositions[i]`` is true.  The transitions are per-state decision
    diagrams over the letter bits (:attr:`transitions`), so any number of
    propositions is fine; ``table[q][mask]`` is the dense view of h(q, letter)
    for small proposition sets.

    Attributes:
        formula: the LTL text it was translated from.
        propositions: sorted tuple of the formula's atomic propositions.
        transitions: the :class:`TransitionDiagram` of h.
        initial: q0 (always 0).
        num_states: |Q|; states are ``0 .. num_states - 1``.
    """

    def __init__(self, formula: str, propositions: tuple, transitions: TransitionDiagram,
                 accepting: tuple, initial: int = 0, levels: tuple | None = None):
        self.formula = formula
        self.propositions = tuple(propositions)
        self.transitions = transitions
        self.initial = initial
        self.num_states = transitions.num_states
        self._accepting = tuple(accepting)
        self._bit = {name: i for i, name in enumerate(self.propositions)}
        # translate() computes them under its time bound and passes them in.
        self._levels = levels if levels is not None else compute_levels(transitions, accepting)
        if not self._dense_step:
            # An instance attribute, so the dense case keeps its one-lookup method.
            self.step_mask = transitions.step

    @property
    def _dense_step(self) -> bool:
        n = len(self.propositions)
        return n <= DENSE_STEP_PROPOSITIONS and self.num_states << n <= MAX_TABLE_ENTRIES

    @cached_property
    def table(self) -> tuple:
        """``table[q][mask]``: successor of q for every letter (tuple of tuples, read-only).

        Built on first use from the decision diagrams.

        Raises:
            AutomatonUsageError: more than MAX_TABLE_PROPOSITIONS propositions or
                more than MAX_TABLE_ENTRIES entries.
        """
        n = len(self.propositions)
        entries = self.num_states << n
        if n > MAX_TABLE_PROPOSITIONS or entries > MAX_TABLE_ENTRIES:
            raise AutomatonUsageError(
                n,
                f"the dense table of this automaton would have 2^{n} columns x "
                f"{self.num_states} states = {entries} entries, above the limit of "
                f"2^{MAX_TABLE_PROPOSITIONS} columns (MAX_TABLE_PROPOSITIONS) and "
                f"{MAX_TABLE_ENTRIES} entries (MAX_TABLE_ENTRIES); step with "
                "dfa.step_mask(q, mask) or dfa.step(q, labels), and read the transitions "
                "with dfa.guards() or dfa.transitions",
            )
        return tuple(tuple(row) for row in self.transitions.dense(n).tolist())

    # -- stepping -------------------------------------------------------------
    def step_mask(self, q: int, mask: int) -> int:
        """h(q, letter) for the letter given as a bitmask over :attr:`propositions` (eq. 3).

        The planner's fast path, no argument checks; ``mask`` must be in
        ``range(2 ** len(propositions))``.  One dense-table lookup for small
        proposition sets (DENSE_STEP_PROPOSITIONS); above, a walk down q's
        decision diagram (replaced in ``__init__``).
        """
        return self.table[q][mask]

    def mask_of(self, labels) -> int:
        """Bitmask of the true propositions in ``labels`` (names outside the formula are
        ignored: the formula's truth does not depend on them)."""
        if isinstance(labels, str):
            raise AutomatonUsageError(
                labels,
                f"labels must be an iterable of proposition names, got the string {labels!r}; "
                f"write [{labels!r}] for a single proposition",
            )
        bit = self._bit
        mask = 0
        for name in labels:
            i = bit.get(name)
            if i is not None:
                mask |= 1 << i
        return mask

    def step(self, q: int, labels) -> int:
        """h(q, l) for the label set ``labels`` (iterable of the true propositions, eq. 3)."""
        if not isinstance(q, int) or not 0 <= q < self.num_states:
            raise AutomatonUsageError(
                q, f"state {q!r} is not a state of this automaton; states are 0..{self.num_states - 1}"
            )
        return self.step_mask(q, self.mask_of(labels))

    # -- state classes ----------------------------------------------------------
    def is_accepting(self, q: int) -> bool:
        """Whether q is in Q_F: a trace that ends here satisfies the formula."""
        return self._accepting[q]

    def is_sink(self, q: int) -> bool:
        """Whether q is in Q_S: not accepting and no accepting state is reachable."""
        return self._levels[q] is None

    def level(self, q: int):
        """Level set index of q (0 for Q_F, i for Q_i, Sec. V), or None for a sink."""
        return self._levels[q]

    @property
    def accepting_states(self) -> tuple:
        """Q_F, sorted."""
        return tuple(q for q in range(self.num_states) if self._accepting[q])

    @property
    def sink_states(self) -> tuple:
        """Q_S, sorted (at most one state, since the automaton is minimal)."""
        return tuple(q for q in range(self.num_states) if self._levels[q] is None)

    @property
    def num_levels(self) -> int:
        """Number of non-empty level sets (0 when the formula is unsatisfiable)."""
        finite = [lv for lv in self._levels if lv is not None]
        return max(finite) + 1 if finite else 0

    @property
    def is_unsatisfiable(self) -> bool:
        """True when no finite trace satisfies the formula (q0 is a sink)."""
        return self.is_sink(self.initial)

    def require_satisfiable(self) -> "Dfa":
        """Return self, or raise UnsatisfiableFormulaError if q0 is a sink."""
        if self.is_unsatisfiable:
            raise UnsatisfiableFormulaError(self.formula)
        return self

    def accepts(self, trace) -> bool:
        """Whether the non-empty trace (a sequence of label sets) satisfies the formula."""
        q = self.initial
        for labels in trace:
            q = self.step(q, labels)
        return self._accepting[q]

    def successors(self, q: int) -> tuple:
        """The distinct successor states of q, sorted."""
        return self.transitions.successors(q)

    def guards(self) -> list:
        """``[(q, t, cubes)]``: for each state q and successor t, disjoint cubes
        ``(value, care)`` (letter m matches iff ``m & care == value``) covering the
        letters from q to t; q and t in increasing order.  Any number of propositions."""
        result = []
        for q in range(self.num_states):
            by_target: dict = {}
            for t, value, care in self.transitions.cubes(q):
                by_target.setdefault(t, []).append((value, care))
            for t in sorted(by_target):
                result.append((q, t, sorted(by_target[t], key=lambda c: (c[1], c[0]))))
        return result

    def edges(self) -> list:
        """``[(q, t, masks)]``: for each state q and successor t, the sorted letters
        (masks) leading from q to t; q and t in increasing order.  Needs the dense
        :attr:`table` (raises AutomatonUsageError above its limits; use guards())."""
        result = []
        for q, row in enumerate(self.table):
            by_target: dict = {}
            for mask, t in enumerate(row):
                by_target.setdefault(t, []).append(mask)
            for t in sorted(by_target):
                result.append((q, t, by_target[t]))
        return result

    def to_dot(self) -> str:
        """Graphviz text with guards written as Boolean formulas (like paper Fig. 2)."""

        return to_dot(self)

    def to_hoa(self) -> str:
        """HOA v1 text (state-based acceptance; readable by Spot's autfilt)."""

        return to_hoa(self)

    def to_text(self) -> str:
        """Human-readable listing: states, accepting/sink/level, symbolic edges."""

        return to_text(self)

    def __repr__(self) -> str:
        shown = self.formula if len(self.formula) <= 72 else self.formula[:72] + "..."
        return (
            f"Dfa({shown!r}, states={self.num_states}, "
            f"propositions={self.propositions}, accepting={self.accepting_states}, "
            f"sinks={self.sink_states})"
        )
