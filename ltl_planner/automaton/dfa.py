"""The task automaton A_phi = (Q, 2^AP, h, q0, Q_S, Q_F) of paper Sec. II-C, with the
level sets Q_0 = Q_F, Q_{i+1} of Sec. V used by the A* heuristic."""

from ltl_planner.automaton.exceptions import AutomatonUsageError, UnsatisfiableFormulaError


class Dfa:
    """Minimal complete DFA over the letters 2^AP, stored as a dense table.

    A letter is a bitmask over :attr:`propositions`: bit i set means
    ``propositions[i]`` is true.  ``table[q][mask]`` is h(q, letter).

    Attributes:
        formula: the LTL text it was translated from.
        propositions: sorted tuple of the formula's atomic propositions.
        table: ``table[q][mask]`` successor state (tuple of tuples, read-only).
        initial: q0 (always 0).
        num_states: |Q|; states are ``0 .. num_states - 1``.
    """

    def __init__(self, formula: str, propositions: tuple, table: tuple, accepting: tuple,
                 initial: int = 0):
        self.formula = formula
        self.propositions = tuple(propositions)
        self.table = table
        self.initial = initial
        self.num_states = len(table)
        self._accepting = tuple(accepting)
        self._bit = {name: i for i, name in enumerate(self.propositions)}
        self._levels = self._compute_levels()

    def _compute_levels(self) -> tuple:
        """Backward breadth-first search from Q_F: level i = fewest steps to Q_F (Sec. V)."""
        predecessors = [set() for _ in range(self.num_states)]
        for q, row in enumerate(self.table):
            for t in set(row):
                predecessors[t].add(q)
        levels = [None] * self.num_states
        frontier = [q for q in range(self.num_states) if self._accepting[q]]
        for q in frontier:
            levels[q] = 0
        level = 0
        while frontier:
            level += 1
            nxt = []
            for t in frontier:
                for q in predecessors[t]:
                    if levels[q] is None:
                        levels[q] = level
                        nxt.append(q)
            frontier = nxt
        return tuple(levels)

    # -- stepping -------------------------------------------------------------
    def step_mask(self, q: int, mask: int) -> int:
        """h(q, letter) for the letter given as a bitmask over :attr:`propositions` (eq. 3).

        The planner's fast path: one table lookup, no argument checks; ``mask``
        must be in ``range(2 ** len(propositions))``.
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
        return self.table[q][self.mask_of(labels)]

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

    def edges(self) -> list:
        """``[(q, t, masks)]``: for each state q and successor t, the sorted letters
        (masks) leading from q to t; q and t in increasing order."""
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
        from ltl_planner.automaton.render import to_dot

        return to_dot(self)

    def to_hoa(self) -> str:
        """HOA v1 text (state-based acceptance; readable by Spot's autfilt)."""
        from ltl_planner.automaton.render import to_hoa

        return to_hoa(self)

    def to_text(self) -> str:
        """Human-readable listing: states, accepting/sink/level, symbolic edges."""
        from ltl_planner.automaton.render import to_text

        return to_text(self)

    def __repr__(self) -> str:
        return (
            f"Dfa({self.formula!r}, states={self.num_states}, "
            f"propositions={self.propositions}, accepting={self.accepting_states}, "
            f"sinks={self.sink_states})"
        )
