"""Negation normal form on finite traces.

Pushes ``!`` down to propositions with the LTLf dualities
``!X f = X[!] !f``, ``!X[!] f = X !f``, ``!(f U g) = !f R !g``,
``!(f R g) = !f U !g`` (weak and strong next swap because "no next
position" makes ``X f`` true and ``X[!] f`` false), and expands ``xor`` and
``<->``.  Both polarities of every node are computed once, in topological
order, so the result is a DAG of at most twice the input size and no
recursion is involved.
"""

from ltl_planner.automaton.deadline import CHECK_STRIDE, Deadline
from ltl_planner.automaton.formula import (
    AND,
    AP,
    EQUIV,
    FALSE,
    NEXT_STRONG,
    NEXT_WEAK,
    NOT,
    OR,
    RELEASE,
    TRUE,
    UNTIL,
    XOR,
    FormulaBuilder,
    Node,
)


def reachable_nodes(root: Node) -> list:
    """All nodes below (and including) ``root``, in id (topological) order."""
    seen = {root.id: root}
    stack = [root]
    while stack:
        node = stack.pop()
        for child in node.args:
            if child.id not in seen:
                seen[child.id] = child
                stack.append(child)
    return [seen[i] for i in sorted(seen)]


def to_nnf(root: Node, builder: FormulaBuilder, deadline: Deadline | None = None) -> Node:
    """Return the negation normal form of ``root`` (built with ``builder``).

    The result only contains TRUE, FALSE, LITERAL, AND, OR, X, X[!], U and R.
    ``deadline``, if given, is checked every CHECK_STRIDE nodes.
    """
    pos: dict = {}
    neg: dict = {}
    b = builder
    for count, node in enumerate(reachable_nodes(root)):
        if deadline is not None and count % CHECK_STRIDE == 0:
            deadline.check("negation normal form")
        kind = node.kind
        args = node.args
        if kind == TRUE:
            p, n = b.true, b.false
        elif kind == FALSE:
            p, n = b.false, b.true
        elif kind == AP:
            p, n = b.literal(node.name, True), b.literal(node.name, False)
        elif kind == NOT:
            p, n = neg[args[0].id], pos[args[0].id]
        elif kind == AND:
            p = b.and_(*(pos[a.id] for a in args))
            n = b.or_(*(neg[a.id] for a in args))
        elif kind == OR:
            p = b.or_(*(pos[a.id] for a in args))
            n = b.and_(*(neg[a.id] for a in args))
        elif kind in (XOR, EQUIV):
            pa, na = pos[args[0].id], neg[args[0].id]
            pb, nb = pos[args[1].id], neg[args[1].id]
            differ = b.or_(b.and_(pa, nb), b.and_(na, pb))
            agree = b.or_(b.and_(pa, pb), b.and_(na, nb))
            p, n = (differ, agree) if kind == XOR else (agree, differ)
        elif kind == NEXT_WEAK:
            p, n = b.next_weak(pos[args[0].id]), b.next_strong(neg[args[0].id])
        elif kind == NEXT_STRONG:
            p, n = b.next_strong(pos[args[0].id]), b.next_weak(neg[args[0].id])
        elif kind == UNTIL:
            p = b.until(pos[args[0].id], pos[args[1].id])
            n = b.release(neg[args[0].id], neg[args[1].id])
        elif kind == RELEASE:
            p = b.release(pos[args[0].id], pos[args[1].id])
            n = b.until(neg[args[0].id], neg[args[1].id])
        else:
            # LITERAL only appears in NNF output; seeing it here is a programming error.
            raise ValueError(f"to_nnf: unexpected node kind {kind!r} (id {node.id})")
        pos[node.id] = p
        neg[node.id] = n
    return pos[root.id]
