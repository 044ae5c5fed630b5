"""DFA minimisation by Moore's partition refinement on the symbolic transitions.

The language of a state is fixed by its acceptance and its successors, so
states are split by (block, blocks of the successors) until stable.  The
successors are decision diagrams over the letter bits (transitions.py), so
"the blocks of the successors" is the state's diagram with every leaf
replaced by its block and then reduced: two states have the same successor
blocks for every letter iff those reduced diagrams are equal.  Each round
computes them for all diagram nodes at once in numpy, one vectorised pass per
letter bit, deepest bit first (an inner node's children test later bits or
are leaves), with equal (bit, low, high) triples numbered alike by
``np.unique``.  The cost of a round is linear in the size of the diagrams;
2^|AP| never appears.
"""

from dataclasses import dataclass

import numpy as np

from ltl_planner.automaton.deadline import CHECK_STRIDE, Deadline
from ltl_planner.automaton.transitions import TransitionDiagram

SMALL_AUTOMATON = 400
"""Up to this many states + diagram nodes the refinement runs in plain Python."""


@dataclass(frozen=True)
class _Level:
    """The inner nodes testing one letter variable, with their children split by kind."""

    var: int
    nodes: np.ndarray  # indices of the inner nodes testing ``var``
    low_is_leaf: np.ndarray
    low_state: np.ndarray  # the state where the low child is a leaf, else 0
    low_node: np.ndarray  # the inner node where it is not, else 0
    high_is_leaf: np.ndarray
    high_state: np.ndarray
    high_node: np.ndarray


def _split(refs: np.ndarray) -> tuple:
    leaf = refs < 0
    return leaf, np.where(leaf, ~refs, 0), np.where(leaf, 0, refs)


def _levels(node_var: np.ndarray, node_low: np.ndarray, node_high: np.ndarray) -> list:
    """The inner nodes grouped by letter variable, deepest first."""
    order = np.argsort(-node_var, kind="stable")
    bits, starts = np.unique(-node_var[order], return_index=True)
    levels = []
    for k, start in enumerate(starts):
        end = starts[k + 1] if k + 1 < len(starts) else len(order)
        nodes = order[start:end]
        levels.append(_Level(int(-bits[k]), nodes, *_split(node_low[nodes]),
                             *_split(node_high[nodes])))
    return levels


def _codes(block: np.ndarray, levels: list, num_nodes: int, record: bool,
           deadline: Deadline) -> tuple:
    """Reduced-diagram codes of every inner node, with leaves replaced by ``block``.

    Codes below ``num_blocks`` are blocks (a node whose diagram reduces to a
    leaf); a code ``c >= num_blocks`` is one reduced inner node.  Returns the
    codes, and with ``record`` the table ``[(var, first code, low*K + high keys)]``
    that defines the inner codes, and K.
    """
    num_blocks = int(block.max()) + 1
    radix = num_blocks + num_nodes + 1
    code = np.zeros(max(num_nodes, 1), dtype=np.int64)
    next_code = num_blocks
    table = []
    for level in levels:
        deadline.check("minimisation")
        c0 = np.where(level.low_is_leaf, block[level.low_state], code[level.low_node])
        c1 = np.where(level.high_is_leaf, block[level.high_state], code[level.high_node])
        same = c0 == c1
        code[level.nodes[same]] = c0[same]
        differ = ~same
        if differ.any():
            keys, inverse = np.unique(c0[differ] * radix + c1[differ], return_inverse=True)
            code[level.nodes[differ]] = next_code + inverse.reshape(-1)
            if record:
                table.append((level.var, next_code, keys))
            next_code += len(keys)
    return code, table, radix


def _root_codes(roots: np.ndarray, block: np.ndarray, code: np.ndarray) -> np.ndarray:
    leaf, state, node = _split(roots)
    return np.where(leaf, block[state], code[node])


def minimize(roots: list, node_var: list, node_low: list, node_high: list, accepting: list,
             deadline: Deadline) -> tuple:
    """Return ``(transitions, accepting)`` of the minimal equivalent DFA.

    Args:
        roots, node_var, node_low, node_high: the automaton's decision diagrams
            (transitions.py's encoding) with ``node_var`` the BDD letter
            variables, increasing along every path; every state reachable from
            state 0, the initial state.
        accepting: ``accepting[q]`` whether q is accepting.
        deadline: the translation's time bound, checked every refinement round.

    Returns:
        a :class:`TransitionDiagram` (still over variables, not bits: see
        TransitionDiagram.relabelled) and a tuple of bools; the initial state
        is 0 (TransitionDiagram.canonical numbers the final automaton).
    """
    if len(roots) + len(node_var) <= SMALL_AUTOMATON:
        return _minimize_small(roots, node_var, node_low, node_high, accepting, deadline)
    root_refs = np.asarray(roots, dtype=np.int64)
    num_nodes = len(node_var)
    levels = _levels(np.asarray(node_var, dtype=np.int64), np.asarray(node_low, dtype=np.int64),
                     np.asarray(node_high, dtype=np.int64))
    _, block = np.unique(np.asarray(accepting, dtype=np.int64), return_inverse=True)
    block = block.reshape(-1)
    num_blocks = int(block.max()) + 1
    while True:
        deadline.check("minimisation")
        code, _, _ = _codes(block, levels, num_nodes, record=False, deadline=deadline)
        successor = _root_codes(root_refs, block, code)
        keys = block * (int(successor.max()) + 1) + successor
        _, refined = np.unique(keys, return_inverse=True)
        block = refined.reshape(-1)
        count = int(block.max()) + 1
        if count == num_blocks:
            break
        num_blocks = count
    deadline.check("minimisation")
    code, table, radix = _codes(block, levels, num_nodes, record=True, deadline=deadline)
    block_root = np.empty(num_blocks, dtype=np.int64)
    block_root[block] = _root_codes(root_refs, block, code)
    block_accepting = np.zeros(num_blocks, dtype=bool)
    block_accepting[block] = np.asarray(accepting, dtype=bool)
    var_of, low_of, high_of = {}, {}, {}
    for var, first, keys in table:
        for k, key in enumerate(keys.tolist()):
            c = first + k
            var_of[c] = var
            low_of[c], high_of[c] = divmod(key, radix)
    return _renumber(int(block[0]), block_root.tolist(), block_accepting.tolist(),
                     num_blocks, var_of, low_of, high_of, deadline)


def _minimize_small(roots: list, node_var: list, node_low: list, node_high: list,
                    accepting: list, deadline: Deadline) -> tuple:
    """The same refinement in plain Python: below SMALL_AUTOMATON, numpy's per-call
    overhead (some 40 calls a round) costs more than the work."""
    order = sorted(range(len(node_var)), key=lambda r: -node_var[r])
    first_of = {}
    block = [first_of.setdefault(bool(a), len(first_of)) for a in accepting]
    num_blocks = len(first_of)
    while True:
        deadline.check("minimisation")
        code = [0] * len(node_var)
        unique: dict = {}

        def value(r: int) -> int:
            return block[~r] if r < 0 else code[r]

        for r in order:
            c0, c1 = value(node_low[r]), value(node_high[r])
            if c0 == c1:
                code[r] = c0
            else:
                code[r] = unique.setdefault((node_var[r], c0, c1), num_blocks + len(unique))
        signature: dict = {}
        refined = [signature.setdefault((block[q], value(roots[q])), len(signature))
                   for q in range(len(roots))]
        stable = len(signature) == num_blocks
        block, num_blocks = refined, len(signature)
        if stable:
            break
    # One more pass with the final blocks defines the quotient's nodes.
    code = [0] * len(node_var)
    unique = {}
    for r in order:
        c0 = block[~node_low[r]] if node_low[r] < 0 else code[node_low[r]]
        c1 = block[~node_high[r]] if node_high[r] < 0 else code[node_high[r]]
        code[r] = c0 if c0 == c1 else unique.setdefault((node_var[r], c0, c1),
                                                        num_blocks + len(unique))
    var_of = {c: v for (v, _, _), c in unique.items()}
    low_of = {c: c0 for (_, c0, _), c in unique.items()}
    high_of = {c: c1 for (_, _, c1), c in unique.items()}
    block_root = [0] * num_blocks
    block_accepting = [False] * num_blocks
    for q, root in enumerate(roots):
        block_root[block[q]] = block[~root] if root < 0 else code[root]
        block_accepting[block[q]] = bool(accepting[q])
    return _renumber(block[0], block_root, block_accepting, num_blocks, var_of, low_of,
                     high_of, deadline)


def _renumber(start: int, block_root: list, block_accepting: list, num_blocks: int,
              var_of: dict, low_of: dict, high_of: dict, deadline: Deadline) -> tuple:
    """The quotient automaton as a TransitionDiagram, the initial block as state 0.

    ``var_of``, ``low_of``, ``high_of``: the quotient's inner nodes by code (codes
    below ``num_blocks`` are blocks, i.e. leaves; children have smaller codes)."""
    deadline.check("minimisation")
    # Every block is reachable (every explored state was); only the initial one's
    # number matters here, translate() numbers the final automaton canonically.
    blocks = [start] + [b for b in range(num_blocks) if b != start]
    number = {b: k for k, b in enumerate(blocks)}
    # Inner nodes reachable from the roots, renumbered children first.
    reachable = set()
    stack = [block_root[b] for b in blocks if block_root[b] >= num_blocks]
    while stack:
        c = stack.pop()
        if c in reachable:
            continue
        if len(reachable) % CHECK_STRIDE == 0:
            deadline.check("minimisation")
        reachable.add(c)
        for child in (low_of[c], high_of[c]):
            if child >= num_blocks and child not in reachable:
                stack.append(child)
    inner = sorted(reachable)
    node_index = {c: k for k, c in enumerate(inner)}

    def ref(c: int) -> int:
        return ~number[c] if c < num_blocks else node_index[c]

    transitions = TransitionDiagram(
        roots=tuple(ref(block_root[b]) for b in blocks),
        node_var=tuple(var_of[c] for c in inner),
        node_low=tuple(ref(low_of[c]) for c in inner),
        node_high=tuple(ref(high_of[c]) for c in inner),
    )
    return transitions, tuple(bool(block_accepting[b]) for b in blocks)
