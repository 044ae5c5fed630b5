"""Syntactic implication (state-space reduction): proved cases, unproved cases, soundness."""

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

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
    FormulaBuilder,
)
from ltl_planner.automaton.implication import MAX_DEPTH, ImplicationChecker
from ltl_planner.automaton.normal_form import to_nnf
from ltl_planner.automaton.parser import parse


def nnf_pair(f_text: str, g_text: str):
    builder = FormulaBuilder()
    return (to_nnf(parse(f_text, builder), builder), to_nnf(parse(g_text, builder), builder))


def proved(f_text: str, g_text: str) -> bool:
    return ImplicationChecker().implies(*nnf_pair(f_text, g_text))


def test_classic_rules_are_proved():
    assert proved("b", "a U b")
    assert proved("a & b", "a R b")
    assert proved("a U b", "(a | c) U (b | c)")
    assert proved("G a", "a")
    assert proved("X[!] a", "X a")
    assert proved("X (a & b)", "X a")
    assert proved("a & (c U d)", "a | b")
    assert proved("false", "G a") and proved("G a", "true")


def test_non_implications_are_not_proved():
    assert not proved("X a", "X[!] a")  # false on a trace of length 1
    assert not proved("a U b", "b")
    assert not proved("F a", "G a")
    assert not proved("a", "b")


def test_depth_bound_answers_not_proved_instead_of_recursing():
    deep = "X " * (MAX_DEPTH + 10)
    assert not proved(deep + "a", deep + "(a | b)")  # true, but beyond the search bound
    shallow = "X " * (MAX_DEPTH - 5)
    assert proved(shallow + "a", shallow + "(a | b)")


def holds(node, trace, i):
    """Direct LTLf evaluation of an NNF node at position i of a non-empty trace."""
    n = len(trace)
    kind = node.kind
    if kind == TRUE:
        return True
    if kind == FALSE:
        return False
    if kind == LITERAL:
        return (node.name in trace[i]) == node.positive
    if kind == AND:
        return all(holds(a, trace, i) for a in node.args)
    if kind == OR:
        return any(holds(a, trace, i) for a in node.args)
    if kind == NEXT_WEAK:
        return i + 1 >= n or holds(node.args[0], trace, i + 1)
    if kind == NEXT_STRONG:
        return i + 1 < n and holds(node.args[0], trace, i + 1)
    f, g = node.args
    if kind == UNTIL:
        return any(holds(g, trace, j) and all(holds(f, trace, k) for k in range(i, j))
                   for j in range(i, n))
    if kind == RELEASE:
        return all(holds(g, trace, j) or any(holds(f, trace, k) for k in range(i, j))
                   for j in range(i, n))
    raise ValueError(kind)


def texts(depth):
    leaves = st.sampled_from(["a", "b", "!a", "true", "false"])
    if depth <= 1:
        return leaves
    sub = texts(depth - 1)
    return st.one_of(
        leaves,
        st.tuples(st.sampled_from(["X", "X[!]", "F", "G", "!"]), sub).map(
            lambda t: f"{t[0]} ({t[1]})"),
        st.tuples(sub, st.sampled_from(["&", "|", "U", "R", "W", "M"]), sub).map(
            lambda t: f"({t[0]}) {t[1]} ({t[2]})"),
    )


ALL_TRACES = [trace for n in range(1, 5)
              for trace in itertools.product([frozenset(), {"a"}, {"b"}, {"a", "b"}], repeat=n)]


@settings(max_examples=300, derandomize=True, deadline=None)
@given(texts(4), texts(4))
def test_every_proved_implication_holds_on_all_short_traces(f_text, g_text):
    f, g = nnf_pair(f_text, g_text)
    if ImplicationChecker().implies(f, g):
        for trace in ALL_TRACES:
            assert not holds(f, trace, 0) or holds(g, trace, 0), (f_text, g_text, trace)


def test_some_random_pairs_are_proved():
    # The soundness test above must not pass vacuously: weakening by "|" is proved.
    assert proved("(a U b) R (X[!] a)", "((a U b) R (X[!] a)) | b")
