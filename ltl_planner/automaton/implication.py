"""Syntactic implication between NNF formulas on finite traces (state-space reduction).

``implies(f, g)`` returns True only when every non-empty finite trace that
satisfies f also satisfies g (LTLf, weak X and strong X[!]); False means
"not proved", never "disproved".  The rules are the classic syntactic ones
(Somenzi and Bloem, CAV 2000, as used by Spot's simplifier), each of which
holds position by position and therefore on finite traces too:

* ``f => g1 U g2``      if f => g2
* ``f => g1 R g2``      if f => g1 and f => g2
* ``f1 U f2 => g``      if f1 => g and f2 => g
* ``f1 R f2 => g``      if f2 => g
* ``f1 U f2 => g1 U g2`` and ``f1 R f2 => g1 R g2`` if f1 => g1 and f2 => g2
* ``X f => X g``, ``X[!] f => X[!] g``, ``X[!] f => X g`` if f => g
* the usual rules for ``&`` and ``|``, ``false => g``, ``f => true``.

The translation uses it to make automaton states canonical *modulo* these
implications (progression.py), which shrinks the explored state space of
nested U/R formulas by up to an order of magnitude.  The search depth is
bounded (returning "not proved"), so it stays clear of the recursion limit
on deeply nested formulas; that bound only costs reductions, never soundness.
"""

from ltl_planner.automaton.formula import (
    AND,
    FALSE,
    NEXT_STRONG,
    NEXT_WEAK,
    OR,
    RELEASE,
    TRUE,
    UNTIL,
    Node,
)

MAX_DEPTH = 40
"""Deepest chain of rule applications tried before answering "not proved"."""


class ImplicationChecker:
    """Memoised syntactic implication over the nodes of one formula DAG."""

    def __init__(self) -> None:
        self._memo: dict = {}

    def implies(self, f: Node, g: Node, depth: int = 0) -> bool:
        """True if f => g is proved by the rules in the module docstring."""
        if f is g or g.kind == TRUE or f.kind == FALSE:
            return True
        if depth >= MAX_DEPTH:
            return False
        key = (f.id, g.id)
        known = self._memo.get(key)
        if known is not None:
            return known
        d = depth + 1
        imp = self.implies
        fk, gk = f.kind, g.kind
        result = (
            (fk == AND and any(imp(a, g, d) for a in f.args))
            or (fk == OR and all(imp(a, g, d) for a in f.args))
            or (gk == AND and all(imp(f, a, d) for a in g.args))
            or (gk == OR and any(imp(f, a, d) for a in g.args))
            or (gk == UNTIL and imp(f, g.args[1], d))
            or (gk == RELEASE and imp(f, g.args[0], d) and imp(f, g.args[1], d))
            or (fk == UNTIL and imp(f.args[0], g, d) and imp(f.args[1], g, d))
            or (fk == RELEASE and imp(f.args[1], g, d))
            or (fk == gk and fk in (UNTIL, RELEASE)
                and imp(f.args[0], g.args[0], d) and imp(f.args[1], g.args[1], d))
            or (fk in (NEXT_WEAK, NEXT_STRONG) and (gk == fk or gk == NEXT_WEAK)
                and imp(f.args[0], g.args[0], d))
        )
        # A "not proved" reached through the depth bound is memoised too: that
        # only loses reductions, and it keeps the search polynomial.
        self._memo[key] = result
        return result
