"""Hash-consed LTL formula DAG (the syntax of paper Sec. II-C, eq. 5, 16, 17).

A :class:`FormulaBuilder` interns every node, so structurally equal
subformulas are the same object and a formula is a DAG whose size is linear
in its text.  Node ids increase in creation order and children are always
created before their parents, so sorting nodes by id gives a topological
order: every algorithm downstream walks that order instead of recursing,
which keeps deeply nested formulas clear of Python's recursion limit.

Derived operators are rewritten at construction (they hold on finite traces
as on infinite ones, since they only relate positions of the same trace):
``F a = true U a``, ``G a = false R a``, ``a W b = b R (b | a)``,
``a M b = b U (b & a)``, ``a -> b = !a | b``.  ``!``, ``xor`` and ``<->`` are
kept and removed by :mod:`ltl_planner.automaton.normal_form`.
"""

from dataclasses import dataclass, field

# Node kinds.  Strings rather than an Enum: they are compared in hot loops.
TRUE = "true"
FALSE = "false"
AP = "ap"
NOT = "not"
AND = "and"
OR = "or"
XOR = "xor"
EQUIV = "equiv"
NEXT_WEAK = "X"  # X f: no next position, or f holds at the next position
NEXT_STRONG = "X[!]"  # X[!] f: a next position exists and f holds there
UNTIL = "U"
RELEASE = "R"
LITERAL = "lit"  # only in negation normal form: a proposition or its negation


@dataclass(frozen=True, eq=False)
class Node:
    """One interned formula node; compare with ``is`` (hash-consing makes it exact).

    Attributes:
        kind: one of the module-level kind constants.
        args: child nodes (sorted by id for the commutative AND/OR/XOR/EQUIV).
        name: proposition name for AP and LITERAL nodes, else "".
        positive: for LITERAL nodes, whether the proposition is asserted.
        id: creation index; children have smaller ids than their parents.
        depth: operator nesting depth (a proposition has depth 1).
        propositions: names of the atomic propositions occurring below.
    """

    kind: str
    args: tuple
    name: str
    positive: bool
    id: int
    depth: int
    propositions: frozenset = field(repr=False)

    def __hash__(self) -> int:
        return self.id


class FormulaBuilder:
    """Creates interned nodes, applying the derived-operator rewrites above.

    One builder per translation: the intern table is owned by the caller and
    dropped with it, rather than living in a global cache.
    """

    def __init__(self) -> None:
        self._table: dict = {}
        self._nodes: list = []
        self.true = self._intern(TRUE, (), "", True)
        self.false = self._intern(FALSE, (), "", True)

    @property
    def nodes(self) -> list:
        """All nodes created so far, in id (topological) order."""
        return self._nodes

    def _intern(self, kind: str, args: tuple, name: str, positive: bool) -> Node:
        key = (kind, tuple(a.id for a in args), name, positive)
        node = self._table.get(key)
        if node is None:
            props = frozenset([name]) if kind in (AP, LITERAL) else frozenset()
            for a in args:
                props = props | a.propositions
            depth = 1 + max((a.depth for a in args), default=0)
            node = Node(kind, args, name, positive, len(self._nodes), depth, props)
            self._nodes.append(node)
            self._table[key] = node
        return node

    # -- leaves ---------------------------------------------------------------
    def ap(self, name: str) -> Node:
        """Atomic proposition ``name``."""
        return self._intern(AP, (), name, True)

    def literal(self, name: str, positive: bool) -> Node:
        """Proposition or negated proposition (negation normal form only)."""
        return self._intern(LITERAL, (), name, positive)

    # -- Boolean --------------------------------------------------------------
    def not_(self, a: Node) -> Node:
        """``!a`` with constant folding and ``!!a = a``."""
        if a is self.true:
            return self.false
        if a is self.false:
            return self.true
        if a.kind == NOT:
            return a.args[0]
        return self._intern(NOT, (a,), "", True)

    def _nary(self, kind: str, operands, unit: Node, zero: Node) -> Node:
        flat = {}
        stack = list(operands)
        while stack:
            a = stack.pop()
            if a is zero:
                return zero
            if a is unit:
                continue
            if a.kind == kind:
                stack.extend(a.args)
            else:
                flat[a.id] = a
        if not flat:
            return unit
        if len(flat) == 1:
            return next(iter(flat.values()))
        return self._intern(kind, tuple(flat[i] for i in sorted(flat)), "", True)

    def and_(self, *operands: Node) -> Node:
        """Conjunction, flattened, deduplicated and sorted (so ``a & b is b & a``)."""
        return self._nary(AND, operands, self.true, self.false)

    def or_(self, *operands: Node) -> Node:
        """Disjunction, flattened, deduplicated and sorted."""
        return self._nary(OR, operands, self.false, self.true)

    def implies(self, a: Node, b: Node) -> Node:
        """``a -> b`` as ``!a | b``."""
        return self.or_(self.not_(a), b)

    def xor(self, a: Node, b: Node) -> Node:
        """Exclusive or, with constant folding."""
        if a is self.false:
            return b
        if b is self.false:
            return a
        if a is self.true:
            return self.not_(b)
        if b is self.true:
            return self.not_(a)
        if a is b:
            return self.false
        return self._intern(XOR, tuple(sorted((a, b), key=lambda n: n.id)), "", True)

    def equiv(self, a: Node, b: Node) -> Node:
        """``a <-> b``, with constant folding."""
        if a is self.true:
            return b
        if b is self.true:
            return a
        if a is self.false:
            return self.not_(b)
        if b is self.false:
            return self.not_(a)
        if a is b:
            return self.true
        return self._intern(EQUIV, tuple(sorted((a, b), key=lambda n: n.id)), "", True)

    # -- temporal -------------------------------------------------------------
    def next_weak(self, a: Node) -> Node:
        """``X a``; ``X true = true`` (weak next is true at the last position)."""
        if a is self.true:
            return a
        return self._intern(NEXT_WEAK, (a,), "", True)

    def next_strong(self, a: Node) -> Node:
        """``X[!] a``; ``X[!] false = false``."""
        if a is self.false:
            return a
        return self._intern(NEXT_STRONG, (a,), "", True)

    def until(self, a: Node, b: Node) -> Node:
        """``a U b``: b holds at some position of the trace, a at all positions before."""
        if b is self.true or b is self.false or a is self.false:
            return b
        if a is b:
            return b
        # F F b = F b: keeps "F F F ... b" from growing one automaton atom per F.
        if a is self.true and b.kind == UNTIL and b.args[0] is self.true:
            return b
        return self._intern(UNTIL, (a, b), "", True)

    def release(self, a: Node, b: Node) -> Node:
        """``a R b``: b holds up to and including the first position where a holds
        (or on the whole trace if a never holds)."""
        if b is self.true or b is self.false or a is self.true:
            return b
        if a is b:
            return b
        # G G b = G b.
        if a is self.false and b.kind == RELEASE and b.args[0] is self.false:
            return b
        return self._intern(RELEASE, (a, b), "", True)

    def eventually(self, a: Node) -> Node:
        """``F a = true U a``."""
        return self.until(self.true, a)

    def always(self, a: Node) -> Node:
        """``G a = false R a``."""
        return self.release(self.false, a)

    def weak_until(self, a: Node, b: Node) -> Node:
        """``a W b = (a U b) | G a = b R (b | a)``."""
        return self.release(b, self.or_(b, a))

    def strong_release(self, a: Node, b: Node) -> Node:
        """``a M b = (a R b) & F a = b U (b & a)``."""
        return self.until(b, self.and_(b, a))
