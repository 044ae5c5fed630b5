"""Synchronous product of two DFAs with symbolic transitions (the compositional step).

For a conjunction (or disjunction) of formulas, the minimal DFAs of the
operands are built separately and combined here: a product state is a pair
(q1, q2), accepting iff both (either) are, and its transition diagram is the
two operands' diagrams applied to each other (Bryant's apply on decision
diagrams whose leaves are states, memoised over pairs of references).  This
is how MONA and Lydia (De Giacomo & Favorito, ICAPS 2021) keep conjunctions
cheap: each operand is minimised before the product, and the product is
minimised again before the next one, so the subset blow-up of progressing the
whole formula at once never appears.  Pairs with no way to acceptance (a sink
operand of a conjunction, both sinks of a disjunction) collapse into one
state on the spot.
"""

from dataclasses import dataclass

from ltl_planner.automaton.deadline import CHECK_STRIDE, Deadline
from ltl_planner.automaton.exceptions import TranslationLimitError
from ltl_planner.automaton.transitions import MAX_DIAGRAM_NODES, TransitionDiagram

AND = "and"
OR = "or"

_NO_VAR = 1 << 30  # a leaf tests no variable: below every real one


@dataclass(frozen=True)
class Automaton:
    """A minimal DFA during the translation: diagrams over BDD variables, not bits yet.

    Attributes:
        transitions: the decision diagrams (transitions.py's encoding).
        accepting: ``accepting[q]`` whether q is accepting.
    """

    transitions: TransitionDiagram
    accepting: tuple

    @property
    def num_states(self) -> int:
        """Number of states."""
        return len(self.accepting)

    def dead_states(self) -> list:
        """``dead[q]``: no accepting state is reachable from q.  The automaton is
        minimal, so that is at most one state, the non-accepting one whose every
        letter loops back to it (no successor enumeration needed)."""
        roots = self.transitions.roots
        return [not self.accepting[q] and roots[q] == ~q for q in range(self.num_states)]


def product(first: Automaton, second: Automaton, op: str, formula: str, max_states: int,
            deadline: Deadline) -> tuple:
    """The reachable product of two automata, not yet minimal.

    Args:
        first, second: the operands, over the same letter variables.
        op: AND (accept when both accept) or OR (when either does).
        formula: the LTL text, for the limit error.
        max_states: most product states before TranslationLimitError.
        deadline: the translation's time bound.

    Returns:
        ``(roots, node_var, node_low, node_high, accepting)``, the input of
        :func:`ltl_planner.automaton.minimize.minimize`; state 0 is (q0, q0).
    """
    t1, t2 = first.transitions, second.transitions
    var1, low1, high1 = t1.node_var, t1.node_low, t1.node_high
    var2, low2, high2 = t2.node_var, t2.node_low, t2.node_high
    dead1, dead2 = first.dead_states(), second.dead_states()
    acc1, acc2 = first.accepting, second.accepting
    pairs = [(0, 0)]
    index = {(0, 0): 0}
    sink_pair = (-1, -1)  # every pair that cannot reach acceptance

    def leaf(q1: int, q2: int) -> int:
        if (dead1[q1] or dead2[q2]) if op == AND else (dead1[q1] and dead2[q2]):
            key = sink_pair
        else:
            key = (q1, q2)
        t = index.get(key)
        if t is None:
            t = len(pairs)
            if t >= max_states:
                raise TranslationLimitError(
                    formula, "automaton states", t + 1, max_states,
                    "simplify the task or split it into several goals",
                )
            index[key] = t
            pairs.append(key)
        return ~t

    memo: dict = {}
    unique: dict = {}
    node_var: list = []
    node_low: list = []
    node_high: list = []
    work = [0]

    def apply(r1: int, r2: int) -> int:
        root = (r1, r2)
        result = memo.get(root)
        if result is not None:
            return result
        stack = [root]
        while stack:
            work[0] += 1
            if work[0] >= CHECK_STRIDE:
                work[0] = 0
                deadline.check("the product of sub-automata")
            key = stack[-1]
            if key in memo:
                stack.pop()
                continue
            a, b = key
            if a < 0 and b < 0:
                memo[key] = leaf(~a, ~b)
                stack.pop()
                continue
            va = var1[a] if a >= 0 else _NO_VAR
            vb = var2[b] if b >= 0 else _NO_VAR
            v = va if va < vb else vb
            a0, a1 = (low1[a], high1[a]) if va == v else (a, a)
            b0, b1 = (low2[b], high2[b]) if vb == v else (b, b)
            m0 = memo.get((a0, b0))
            m1 = memo.get((a1, b1))
            if m0 is None or m1 is None:
                if m0 is None:
                    stack.append((a0, b0))
                if m1 is None:
                    stack.append((a1, b1))
                continue
            stack.pop()
            if m0 == m1:
                memo[key] = m0
                continue
            triple = (v, m0, m1)
            r = unique.get(triple)
            if r is None:
                r = len(node_var)
                if r >= MAX_DIAGRAM_NODES:
                    raise TranslationLimitError(
                        formula, "transition diagram nodes", r + 1, MAX_DIAGRAM_NODES,
                        "the automaton's transitions are too large; simplify the task",
                    )
                unique[triple] = r
                node_var.append(v)
                node_low.append(m0)
                node_high.append(m1)
            memo[key] = r
        return memo[root]

    roots = []
    accepting = []
    k = 0
    while k < len(pairs):
        deadline.check("the product of sub-automata")
        q1, q2 = pairs[k]
        k += 1
        if q1 < 0:
            # The collapsed sink: one self-loop, never accepting.
            roots.append(~index[sink_pair])
            accepting.append(False)
            continue
        roots.append(apply(t1.roots[q1], t2.roots[q2]))
        accepting.append(acc1[q1] and acc2[q2] if op == AND else acc1[q1] or acc2[q2])
    return roots, node_var, node_low, node_high, accepting
