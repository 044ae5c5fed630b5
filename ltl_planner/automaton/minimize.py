"""DFA minimisation by Moore's partition refinement over the dense alphabet 2^AP.

The language of a state is fixed by its acceptance and its successors, so
states are split by (block, block of each successor) until stable.  Done in
numpy on the whole N x 2^|AP| table per round, which keeps it in C.
"""

import numpy as np

from ltl_planner.automaton.deadline import Deadline


def minimize(rows: list, accepting: list, initial: int, deadline: Deadline) -> tuple:
    """Return ``(table, accepting, initial)`` of the minimal equivalent DFA.

    Args:
        rows: ``rows[q][letter]`` successor of state q; every state reachable.
        accepting: ``accepting[q]`` whether q is accepting.
        initial: the initial state.
        deadline: the translation's time bound, checked every refinement round.

    Returns:
        table as a tuple of tuples, accepting as a tuple of bools, and the
        initial state, which is always 0.  States are numbered in breadth-first
        order from the initial state (letters in increasing mask order), so the
        numbering is deterministic.
    """
    transitions = np.asarray(rows, dtype=np.int64)
    _, block = np.unique(np.asarray(accepting, dtype=np.int64), return_inverse=True)
    block = block.reshape(-1)
    num_blocks = int(block.max()) + 1
    while True:
        deadline.check("minimisation")
        signature = np.column_stack([block, block[transitions]])
        _, refined = np.unique(signature, axis=0, return_inverse=True)
        refined = refined.reshape(-1)
        count = int(refined.max()) + 1
        block = refined
        if count == num_blocks:
            break
        num_blocks = count
    representative = np.full(num_blocks, -1, dtype=np.int64)
    for q in range(len(rows) - 1, -1, -1):
        representative[block[q]] = q
    quotient = block[transitions[representative]]  # num_blocks x letters
    # Renumber breadth-first from the initial block.
    start = int(block[initial])
    order = {start: 0}
    queue = [start]
    head = 0
    while head < len(queue):
        b = queue[head]
        head += 1
        for t in quotient[b].tolist():
            if t not in order:
                order[t] = len(queue)
                queue.append(t)
    table = tuple(tuple(order[t] for t in quotient[b].tolist()) for b in queue)
    new_accepting = tuple(bool(accepting[int(representative[b])]) for b in queue)
    return table, new_accepting, 0
