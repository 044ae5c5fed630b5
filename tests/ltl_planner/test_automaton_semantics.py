"""translate() against an independent, direct evaluator of finite-trace LTL (LTLf).

The evaluator below is written from the definitions on a non-empty trace
w[0..n-1], with its own formula trees; the formulas reach the automaton as
text, so the parser is exercised too.  Minimality is checked by a separate
partition refinement on the produced table.
"""

import functools
import itertools

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ltl_planner.automaton import translate

PROPS = ("a", "b", "c", "d")

UNARY = ("!", "X", "X[!]", "F", "G")
BINARY = ("&", "|", "->", "<->", "xor", "U", "R", "W", "M")
# Spellings the parser must accept for each operator.
SPELLINGS = {
    "!": ("!", "~", "\u00ac"),
    "X": ("X", "\u25cb"),
    "X[!]": ("X[!]",),
    "F": ("F", "<>", "\u25c7"),
    "G": ("G", "[]", "\u25a1"),
    "&": ("&", "&&", "/\\", "\u2227"),
    "|": ("|", "||", "\\/", "\u2228"),
    "->": ("->", "=>", "\u2192"),
    "<->": ("<->", "<=>", "\u2194"),
    "xor": ("xor", "^"),
    "U": ("U",),
    "R": ("R", "V"),
    "W": ("W",),
    "M": ("M",),
}


def holds(f, trace, i):
    """Whether formula tree f holds at position i of the non-empty finite trace."""
    return _holds(f, tuple(trace), i)


@functools.lru_cache(maxsize=None)
def _holds(f, trace, i):
    n = len(trace)
    op = f[0]
    if op == "ap":
        return f[1] in trace[i]
    if op == "true":
        return True
    if op == "false":
        return False
    if op == "!":
        return not _holds(f[1], trace, i)
    if op == "X":
        return i + 1 >= n or _holds(f[1], trace, i + 1)
    if op == "X[!]":
        return i + 1 < n and _holds(f[1], trace, i + 1)
    if op == "F":
        return any(_holds(f[1], trace, j) for j in range(i, n))
    if op == "G":
        return all(_holds(f[1], trace, j) for j in range(i, n))
    a, b = f[1], f[2]
    if op == "&":
        return _holds(a, trace, i) and _holds(b, trace, i)
    if op == "|":
        return _holds(a, trace, i) or _holds(b, trace, i)
    if op == "->":
        return (not _holds(a, trace, i)) or _holds(b, trace, i)
    if op == "<->":
        return _holds(a, trace, i) == _holds(b, trace, i)
    if op == "xor":
        return _holds(a, trace, i) != _holds(b, trace, i)
    if op == "U":
        return any(
            _holds(b, trace, j) and all(_holds(a, trace, k) for k in range(i, j))
            for j in range(i, n)
        )
    if op == "R":
        return all(
            _holds(b, trace, j) or any(_holds(a, trace, k) for k in range(i, j))
            for j in range(i, n)
        )
    if op == "W":  # a U b, or a at every remaining position
        return _holds(("U", a, b), trace, i) or all(_holds(a, trace, j) for j in range(i, n))
    if op == "M":  # b up to and including a position where a holds, which exists
        return any(
            _holds(a, trace, j) and all(_holds(b, trace, k) for k in range(i, j + 1))
            for j in range(i, n)
        )
    raise ValueError(op)


@st.composite
def formulas(draw, depth):
    """(tree, text) with tree depth exactly ``depth`` along its first branch."""
    if depth <= 1:
        choice = draw(st.sampled_from(PROPS + ("true", "false", "1", "0", '"a"')))
        if choice in ("true", "1"):
            return ("true",), choice
        if choice in ("false", "0"):
            return ("false",), choice
        name = choice.strip('"')
        return ("ap", name), choice
    if draw(st.integers(0, 2)) == 0:
        op = draw(st.sampled_from(UNARY))
        sub, text = draw(formulas(depth - 1))
        spelling = draw(st.sampled_from(SPELLINGS[op]))
        return (op, sub), f"{spelling}({text})"
    op = draw(st.sampled_from(BINARY))
    left, ltext = draw(formulas(depth - 1))
    right, rtext = draw(formulas(draw(st.integers(1, depth - 1))))
    if draw(st.booleans()):
        (left, ltext), (right, rtext) = (right, rtext), (left, ltext)
    spelling = draw(st.sampled_from(SPELLINGS[op]))
    return (op, left, right), f"({ltext}) {spelling} ({rtext})"


letters = st.frozensets(st.sampled_from(PROPS))
traces = st.lists(letters, min_size=1, max_size=10).map(tuple)


@settings(max_examples=300, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(1, 6).flatmap(formulas), st.lists(traces, min_size=12, max_size=12))
def test_dfa_agrees_with_direct_ltlf_evaluator(formula, trace_list):
    tree, text = formula
    dfa = translate(text)
    for trace in trace_list:
        assert dfa.accepts(trace) == holds(tree, trace, 0), (text, trace)


def moore_classes(dfa) -> int:
    """Number of language-equivalence classes, by plain partition refinement."""
    block = [int(dfa.is_accepting(q)) for q in range(dfa.num_states)]
    count = len(set(block))
    while True:
        signatures = [(block[q],) + tuple(block[t] for t in dfa.table[q])
                      for q in range(dfa.num_states)]
        numbering = {s: i for i, s in enumerate(sorted(set(signatures)))}
        new_block = [numbering[s] for s in signatures]
        new_count = len(numbering)
        block = new_block
        if new_count == count:
            return count
        count = new_count


def reachable(dfa) -> set:
    seen = {dfa.initial}
    stack = [dfa.initial]
    while stack:
        q = stack.pop()
        for t in dfa.table[q]:
            if t not in seen:
                seen.add(t)
                stack.append(t)
    return seen


@settings(max_examples=150, derandomize=True, deadline=None)
@given(st.integers(1, 6).flatmap(formulas))
def test_dfa_is_minimal_complete_and_reachable(formula):
    _, text = formula
    dfa = translate(text)
    letters_count = 1 << len(dfa.propositions)
    assert all(len(row) == letters_count for row in dfa.table)
    assert all(0 <= t < dfa.num_states for row in dfa.table for t in row)
    assert reachable(dfa) == set(range(dfa.num_states))
    assert moore_classes(dfa) == dfa.num_states
    assert len(dfa.sink_states) <= 1
    assert not dfa.is_accepting(dfa.initial)


@settings(max_examples=150, derandomize=True, deadline=None)
@given(st.integers(1, 5).flatmap(formulas))
def test_levels_are_distances_to_accepting_and_sinks_absorb(formula):
    _, text = formula
    dfa = translate(text)
    for q in range(dfa.num_states):
        level = dfa.level(q)
        successors = set(dfa.table[q])
        if dfa.is_accepting(q):
            assert level == 0
        elif level is None:
            assert dfa.is_sink(q)
            assert successors == {q}
        else:
            assert level >= 1
            assert min(dfa.level(t) if dfa.level(t) is not None else 10**9
                       for t in successors) == level - 1
    assert dfa.is_unsatisfiable == dfa.is_sink(dfa.initial)


def test_exhaustive_short_traces_for_weak_and_strong_next():
    # Every trace up to length 4 over one proposition, against the evaluator.
    cases = {
        "X a": ("X", ("ap", "a")),
        "X[!] a": ("X[!]", ("ap", "a")),
        "!X a": ("!", ("X", ("ap", "a"))),
        "G X a": ("G", ("X", ("ap", "a"))),
        "F X[!] a": ("F", ("X[!]", ("ap", "a"))),
        "F G a": ("F", ("G", ("ap", "a"))),
    }
    for text, tree in cases.items():
        dfa = translate(text)
        for length in range(1, 5):
            for bits in itertools.product((False, True), repeat=length):
                trace = tuple(frozenset({"a"}) if bit else frozenset() for bit in bits)
                assert dfa.accepts(trace) == holds(tree, trace, 0), (text, trace)
