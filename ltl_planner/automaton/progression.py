"""Formula progression (derivatives) for LTLf, the transition function h of the DFA.

An automaton state is a *positive Boolean combination of obligations on the
rest of the trace*.  An obligation (an "atom") is a pair (f, weak): "the
remaining trace is non-empty and satisfies f" (weak=False), or "the remaining
trace is empty or satisfies f" (weak=True).  Reading the letter sigma turns each
NNF formula into such a combination:

* literal -> true/false from sigma;  ``&``/``|`` -> combined results
* ``X f``    -> atom (f, weak)         ``X[!] f`` -> atom (f, strong)
* ``f U g``  -> prog(g) | (prog(f) & atom(f U g, strong))
* ``f R g``  -> prog(g) & (prog(f) | atom(f R g, weak))

Since atoms only ever appear positively, a state is canonically the antichain
of its minimal cubes (sets of atoms): equal Boolean functions get equal
representations, and there are finitely many, so exploration terminates.  A
state is accepting iff it holds on the empty remainder, i.e. some cube has
only weak atoms - this encodes the end-of-trace rules (X true, X[!] false,
G/R/W true, F/U/M false).
"""

import time

from ltl_planner.automaton.exceptions import TranslationLimitError
from ltl_planner.automaton.formula import (
    AND,
    FALSE,
    LITERAL,
    NEXT_STRONG,
    NEXT_WEAK,
    OR,
    RELEASE,
    TRUE,
    UNTIL,
    Node,
)
from ltl_planner.automaton.normal_form import reachable_nodes

MAX_CUBES = 5_000
"""Largest number of cubes in one automaton state's normal form."""

TRUE_STATE = frozenset([frozenset()])
FALSE_STATE = frozenset()


def _check_cube_count(count: int, formula: str) -> None:
    # Checked before building a product, so the limit also bounds the time.
    if count > MAX_CUBES:
        raise TranslationLimitError(
            formula,
            "cubes in one state's normal form",
            count,
            MAX_CUBES,
            "the formula's automaton is too large; simplify the task",
        )


def _minimal(cubes, formula: str) -> frozenset:
    """Antichain of the inclusion-minimal cubes (absorption: a | (a & b) = a)."""
    _check_cube_count(len(cubes), formula)
    if len(cubes) <= 1:
        return frozenset(cubes)
    kept = []
    for cube in sorted(cubes, key=len):
        for k in kept:
            if k <= cube:
                break
        else:
            kept.append(cube)
    return frozenset(kept)


class Progression:
    """Progression of one NNF formula over letters (bitmasks over ``propositions``)."""

    def __init__(self, root: Node, propositions: tuple, formula: str, timeout_s: float):
        self._formula = formula
        self._timeout_s = timeout_s
        self._deadline = time.monotonic() + timeout_s
        self._bit = {name: i for i, name in enumerate(propositions)}
        self._nodes = reachable_nodes(root)
        self._support = {}
        for node in self._nodes:
            mask = 0
            if node.kind == LITERAL:
                mask = 1 << self._bit[node.name]
            for child in node.args:
                mask |= self._support[child.id]
            self._support[node.id] = mask
        self._atom_ids: dict = {}
        self.atom_nodes: list = []
        self.atom_weak: list = []
        self._atom_state: dict = {}
        self._memo: dict = {}
        self._order: dict = {}
        self._state_memo: dict = {}
        self.initial = self.atom(root, weak=False)

    # -- antichain algebra ----------------------------------------------------
    def conj(self, a: frozenset, b: frozenset) -> frozenset:
        """Conjunction of two states."""
        if not a or not b:
            return FALSE_STATE
        if a is TRUE_STATE or a == TRUE_STATE:
            return b
        if b is TRUE_STATE or b == TRUE_STATE:
            return a
        _check_cube_count(len(a) * len(b), self._formula)
        return _minimal({x | y for x in a for y in b}, self._formula)

    def disj(self, a: frozenset, b: frozenset) -> frozenset:
        """Disjunction of two states."""
        if not a:
            return b
        if not b:
            return a
        if a == TRUE_STATE or b == TRUE_STATE:
            return TRUE_STATE
        return _minimal(a | b, self._formula)

    def atom(self, node: Node, weak: bool) -> frozenset:
        """The state made of the single obligation (node, weak)."""
        if node.kind == TRUE and weak:
            return TRUE_STATE
        if node.kind == FALSE and not weak:
            return FALSE_STATE
        key = (node.id, weak)
        state = self._atom_state.get(key)
        if state is None:
            atom_id = len(self.atom_nodes)
            self._atom_ids[key] = atom_id
            self.atom_nodes.append(node)
            self.atom_weak.append(weak)
            state = frozenset([frozenset([atom_id])])
            self._atom_state[key] = state
        return state

    # -- progression ----------------------------------------------------------
    def _descendants(self, node: Node) -> list:
        order = self._order.get(node.id)
        if order is None:
            order = reachable_nodes(node)
            self._order[node.id] = order
        return order

    def progress_node(self, node: Node, letter: int) -> frozenset:
        """prog(node, letter), computed bottom-up over the node's sub-DAG (no recursion)."""
        support = self._support
        memo = self._memo
        key = (node.id, letter & support[node.id])
        result = memo.get(key)
        if result is not None:
            return result
        self.check_deadline()
        for d in self._descendants(node):
            k = (d.id, letter & support[d.id])
            if k in memo:
                continue
            kind = d.kind
            if kind == LITERAL:
                holds = bool(letter >> self._bit[d.name] & 1) == d.positive
                value = TRUE_STATE if holds else FALSE_STATE
            elif kind == TRUE:
                value = TRUE_STATE
            elif kind == FALSE:
                value = FALSE_STATE
            elif kind == AND:
                value = TRUE_STATE
                for c in d.args:
                    value = self.conj(value, memo[(c.id, letter & support[c.id])])
                    if not value:
                        break
            elif kind == OR:
                value = FALSE_STATE
                for c in d.args:
                    value = self.disj(value, memo[(c.id, letter & support[c.id])])
                    if value == TRUE_STATE:
                        break
            elif kind == NEXT_WEAK:
                value = self.atom(d.args[0], weak=True)
            elif kind == NEXT_STRONG:
                value = self.atom(d.args[0], weak=False)
            elif kind == UNTIL:
                f, g = d.args
                now_f = memo[(f.id, letter & support[f.id])]
                now_g = memo[(g.id, letter & support[g.id])]
                value = self.disj(now_g, self.conj(now_f, self.atom(d, weak=False)))
            elif kind == RELEASE:
                f, g = d.args
                now_f = memo[(f.id, letter & support[f.id])]
                now_g = memo[(g.id, letter & support[g.id])]
                value = self.conj(now_g, self.disj(now_f, self.atom(d, weak=True)))
            else:
                raise ValueError(f"progress_node: node kind {kind!r} is not in NNF")
            memo[k] = value
        return memo[key]

    def check_deadline(self) -> None:
        """Raise TranslationLimitError once the translation has run past timeout_s."""
        if time.monotonic() > self._deadline:
            raise TranslationLimitError(
                self._formula,
                "seconds of translation",
                int(self._timeout_s),
                int(self._timeout_s),
                "simplify the task, or pass a larger timeout_s to translate()",
            )

    def support(self, state: frozenset) -> int:
        """Bitmask of the propositions the state's next step depends on."""
        mask = 0
        for cube in state:
            for atom_id in cube:
                mask |= self._support[self.atom_nodes[atom_id].id]
        return mask

    def successor(self, state: frozenset, letter: int) -> frozenset:
        """h(state, letter): progress every obligation of the state by one letter."""
        key = (state, letter)
        result = self._state_memo.get(key)
        if result is not None:
            return result
        result = FALSE_STATE
        for cube in state:
            value = TRUE_STATE
            for atom_id in cube:
                value = self.conj(value, self.progress_node(self.atom_nodes[atom_id], letter))
                if not value:
                    break
            result = self.disj(result, value)
            if result == TRUE_STATE:
                break
        self._state_memo[key] = result
        return result

    def accepting(self, state: frozenset) -> bool:
        """Whether the state holds on the empty remainder of the trace."""
        weak = self.atom_weak
        return any(all(weak[a] for a in cube) for cube in state)
