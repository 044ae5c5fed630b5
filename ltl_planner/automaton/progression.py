"""Symbolic formula progression for LTLf: the transition function h of the DFA (Sec. II-C).

An automaton state is a Boolean combination of *obligations on the rest of
the trace*, stored as a BDD (:mod:`ltl_planner.automaton.bdd`) over two
kinds of state variables:

* ``N``: "the rest of the trace is non-empty";
* ``Y_f`` for each obligation formula f: "the rest is empty, or satisfies f".

"The rest is non-empty and satisfies f" (a strong obligation) is ``N & Y_f``,
so the weak and the strong reading of one formula share a variable and the
absorptions ``(f, strong) | (f, weak) = (f, weak)`` and
``(f, strong) & (f, weak) = (f, strong)`` hold by construction.

Progression through one letter is computed *once per formula node and for
all letters at the same time*: P(f) is a BDD over the letter variables (one per
proposition, first in the variable order) and the state variables:

* literal -> its letter variable;  ``&``/``|`` -> conjunction/disjunction
* ``X f``    -> ``Y_f``            ``X[!] f`` -> ``N & Y_f``
* ``f U g``  -> ``P(g) | (P(f) & N & Y_{f U g})``
* ``f R g``  -> ``P(g) & (P(f) | Y_{f R g})``

The successor of a state S is S with every ``Y_f`` replaced by P(f) and N by
true (reading a letter proves the rest was non-empty).  Since the letter
variables come first in the order, the result's top part is a decision
diagram over the letters whose sub-BDDs are the successor states: the
exploration (translate.py) reads the transitions off it, with no enumeration
of the 2^|AP| letters.  A state is accepting iff it holds on the
empty rest: N false, every ``Y_f`` true (end-of-trace rules: X, G, R, W true;
X[!], F, U, M false).  The initial state is ``N & Y_phi``, never accepting.

BDD canonicity identifies equal Boolean functions, not equal languages:
``Y_{a U b} & Y_b`` and ``Y_b`` are different functions yet, since b implies
a U b, the same obligation.  Every state is therefore conjoined with the
valid clauses ``!Y_f | Y_g`` for the obligation pairs with f => g
(:mod:`ltl_planner.automaton.implication`), which makes such states one BDD;
on nested U/R formulas this cuts the explored states several-fold
(docs/automaton.md).  Minimisation (minimize.py) then
merges whatever language-equivalent states remain.
"""

from ltl_planner.automaton.bdd import TRUE, BddManager
from ltl_planner.automaton.formula import (
    AND,
    FALSE,
    LITERAL,
    NEXT_STRONG,
    NEXT_WEAK,
    OR,
    RELEASE,
    UNTIL,
    Node,
)
from ltl_planner.automaton.formula import TRUE as TRUE_KIND
from ltl_planner.automaton.implication import ImplicationChecker
from ltl_planner.automaton.normal_form import reachable_nodes

MAX_OBLIGATIONS_FOR_IMPLICATIONS = 300
"""Above this many obligation formulas the pairwise implication search is skipped
(it costs time quadratic in their number; the automaton is the same, only its
exploration is larger)."""


class Progression:
    """Symbolic progression of one NNF formula.

    Args:
        root: the formula in negation normal form.
        letter_var: proposition name -> its BDD variable, ``0 .. len - 1`` (the
            letter variables come first in the order).
        bdd: the translation's BDD manager.  Several progressions may share it:
            their state variables reuse the same indices, which is harmless
            because BDDs of different progressions are never combined.
    """

    def __init__(self, root: Node, letter_var: dict, bdd: BddManager):
        self.bdd = bdd
        self.num_letter_vars = len(letter_var)
        bit = letter_var
        nodes = reachable_nodes(root)
        # State variables after the letter variables, so that cofactoring a
        # successor BDD on the letters leaves BDDs over state variables only.
        self.nonempty_var = self.num_letter_vars
        obligations = {root.id: root}
        for node in nodes:
            if node.kind in (NEXT_WEAK, NEXT_STRONG):
                child = node.args[0]
                obligations[child.id] = child
            elif node.kind in (UNTIL, RELEASE):
                obligations[node.id] = node
        # Inner obligations (smaller ids) nearer the BDD root: the faster order
        # on the benchmark's nested formulas (docs/automaton.md).
        self._var_of = {}
        for offset, node_id in enumerate(sorted(obligations)):
            self._var_of[node_id] = self.nonempty_var + 1 + offset
        num_vars = self.nonempty_var + 1 + len(obligations)
        b = self.bdd
        nonempty = b.variable(self.nonempty_var)
        self._care = self._implication_care_set(obligations)
        care = self._care
        # Every leaf of P is conjoined with the (valid) implication clauses, so every
        # P(f) is P(f) & care: the successors are the same once canonical() conjoins
        # care anyway, but the BDDs stay small where the clauses collapse them
        # (p1 U (p2 U ... U pk): 2^k nodes without, k with).
        progressed = {}
        for node in nodes:
            b.charge(1)
            kind = node.kind
            if kind == LITERAL:
                value = b.conj(b.variable(bit[node.name], node.positive), care)
            elif kind == TRUE_KIND:
                value = care
            elif kind == FALSE:
                value = 0
            elif kind == AND:
                value = TRUE
                for child in node.args:
                    value = b.conj(value, progressed[child.id])
            elif kind == OR:
                value = 0
                for child in node.args:
                    value = b.disj(value, progressed[child.id])
            elif kind == NEXT_WEAK:
                value = b.conj(b.variable(self._var_of[node.args[0].id]), care)
            elif kind == NEXT_STRONG:
                value = b.conj(b.conj(nonempty, b.variable(self._var_of[node.args[0].id])), care)
            elif kind == UNTIL:
                f, g = node.args
                pending = b.conj(nonempty, b.variable(self._var_of[node.id]))
                value = b.disj(progressed[g.id], b.conj(progressed[f.id], pending))
            elif kind == RELEASE:
                f, g = node.args
                pending = b.conj(b.variable(self._var_of[node.id]), care)
                value = b.conj(progressed[g.id], b.disj(progressed[f.id], pending))
            else:
                raise ValueError(f"Progression: node kind {kind!r} is not in NNF (id {node.id})")
            progressed[node.id] = value
        self._substitution = [b.variable(v) for v in range(self.num_letter_vars)]
        self._substitution.append(TRUE)  # N: the letter just read was the rest's first
        self._substitution.extend([0] * len(obligations))
        for node_id, v in self._var_of.items():
            self._substitution[v] = progressed[node_id]
        if len(self._substitution) != num_vars:
            raise ValueError("Progression: substitution does not cover every variable")
        self._compose_cache: dict = {}
        self._care_cache: dict = {}
        self.initial = self.canonical(b.conj(nonempty, b.variable(self._var_of[root.id])))

    def _implication_care_set(self, obligations: dict) -> int:
        """Conjunction of ``!Y_f | Y_g`` over the obligation pairs with f => g.

        Each clause is true of every trace (if f implies g, "empty or f" implies
        "empty or g"), so conjoining it to a state does not change the state's
        language; two states that differ only where the clauses are false are
        then the same BDD, which BDD canonicity alone would not see.
        """
        b = self.bdd
        care = TRUE
        if len(obligations) > MAX_OBLIGATIONS_FOR_IMPLICATIONS:
            return care
        checker = ImplicationChecker()
        for f_id, f in sorted(obligations.items()):
            for g_id, g in sorted(obligations.items()):
                # One implication search can cost many rule applications: a clock
                # read per pair is cheap next to it.
                b.check_deadline()
                if f_id != g_id and checker.implies(f, g):
                    clause = b.disj(b.variable(self._var_of[f_id], False),
                                    b.variable(self._var_of[g_id]))
                    care = b.conj(care, clause)
        return care

    def canonical(self, state: int) -> int:
        """The state BDD conjoined with the implication clauses (same language;
        memoised, since most successors are states already seen)."""
        result = self._care_cache.get(state)
        if result is None:
            result = self.bdd.conj(state, self._care)
            self._care_cache[state] = result
        return result

    def after(self, state: int) -> int:
        """The state after one letter, for all letters at once: a BDD whose top part
        tests letter variables and whose sub-BDDs below them are the successor states
        (before :meth:`canonical`)."""
        return self.bdd.compose(state, self._substitution, self._compose_cache)

    def accepting(self, state: int) -> bool:
        """Whether the state holds on the empty rest of the trace (N false, all Y_f true)."""
        nonempty_var = self.nonempty_var
        return self.bdd.evaluate(state, lambda v: v != nonempty_var)
