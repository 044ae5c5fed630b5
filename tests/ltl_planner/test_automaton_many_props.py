"""translate() at 20+ propositions against the direct LTLf evaluator (no dense table).

The formulas reach the translator as text over 24 propositions (and 40 in the
structured cases), far above the old 12-proposition cap; the evaluator is the
one of test_automaton_semantics, written from the definitions.  Minimality is
checked pairwise with a product search over the guards' cubes, independent of
the minimisation code.
"""

import random
import sys
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ltl_planner.automaton import translate

# The evaluator and operator lists of the small-alphabet semantics tests.
sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_automaton_semantics import BINARY, UNARY, holds  # noqa: E402

PROPS = tuple(f"p{i}" for i in range(24))


@st.composite
def wide_formulas(draw, depth):
    """(tree, text) of nesting depth up to ``depth`` whose leaves range over 24 names."""
    if depth <= 1:
        name = draw(st.sampled_from(PROPS))
        return ("ap", name), name
    if draw(st.integers(0, 2)) == 0:
        op = draw(st.sampled_from(UNARY))
        sub, text = draw(wide_formulas(depth - 1))
        return (op, sub), f"{op}({text})"
    op = draw(st.sampled_from(BINARY))
    left, ltext = draw(wide_formulas(depth - 1))
    right, rtext = draw(wide_formulas(draw(st.integers(1, depth - 1))))
    return (op, left, right), f"({ltext}) {op} ({rtext})"


def leaves(tree) -> set:
    return {tree[1]} if tree[0] == "ap" else set().union(*(leaves(a) for a in tree[1:]))


@st.composite
def conjunctions(draw):
    """A conjunction (or disjunction) of 3-6 wide formulas and one more part,
    ``F``/``G`` of a disjunction of the names the others left out: all 24
    propositions in every formula."""
    parts = draw(st.lists(wide_formulas(4), min_size=3, max_size=6))
    used = set().union(*(leaves(tree) for tree, _ in parts))
    rest = [p for p in PROPS if p not in used]
    if rest:
        unary = draw(st.sampled_from(("F", "G")))
        chain = ("ap", rest[0])
        for name in rest[1:]:
            chain = ("|", chain, ("ap", name))
        parts.append(((unary, chain), f"{unary} ({' | '.join(rest)})"))
    op = draw(st.sampled_from(("&", "|")))
    tree = parts[0][0]
    for sub, _ in parts[1:]:
        tree = (op, tree, sub)
    return tree, f" {op} ".join(f"({text})" for _, text in parts)


def random_trace(rng: random.Random, names: tuple) -> tuple:
    """A trace of 1-8 letters, each proposition true with probability 1/2."""
    return tuple(frozenset(p for p in names if rng.random() < 0.5)
                 for _ in range(rng.randint(1, 8)))


def distinguishable(dfa, q: int, r: int) -> bool:
    """Whether some word leads q and r to different acceptance (product over cubes)."""
    seen = {(q, r)}
    frontier = [(q, r)]
    while frontier:
        nxt = []
        for a, b in frontier:
            if dfa.is_accepting(a) != dfa.is_accepting(b):
                return True
            for t, v1, c1 in dfa.transitions.cubes(a):
                for u, v2, c2 in dfa.transitions.cubes(b):
                    if (v1 ^ v2) & c1 & c2 == 0 and (t, u) not in seen:
                        seen.add((t, u))
                        nxt.append((t, u))
        frontier = nxt
    return False


@settings(max_examples=30, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(conjunctions(), st.integers(0, 2**32 - 1))
def test_wide_formulas_agree_with_the_direct_evaluator(formula, seed):
    tree, text = formula
    dfa = translate(text, timeout_s=60)
    assert len(dfa.propositions) == len(PROPS)
    rng = random.Random(seed)
    for _ in range(40):
        trace = random_trace(rng, dfa.propositions)
        assert dfa.accepts(trace) == holds(tree, trace, 0), (text, trace)


@settings(max_examples=10, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(conjunctions())
def test_wide_automata_are_minimal_and_their_guards_partition_the_letters(formula):
    _, text = formula
    dfa = translate(text, timeout_s=60)
    assert not dfa.is_accepting(dfa.initial)
    assert len(dfa.sink_states) <= 1
    if dfa.num_states <= 40:
        for q in range(dfa.num_states):
            for r in range(q):
                assert distinguishable(dfa, q, r), (text, q, r)
    rng = random.Random(0)
    n = len(dfa.propositions)
    for q in range(dfa.num_states):
        cubes = dfa.transitions.cubes(q)
        for _ in range(50):
            m = rng.randrange(1 << n)
            matching = [t for t, value, care in cubes if m & care == value]
            assert matching == [dfa.step_mask(q, m)]


def test_forty_propositions_of_fairness_pairs_give_two_states():
    text = " & ".join(f"(G F p{i} -> G F q{i})" for i in range(20))
    dfa = translate(text, timeout_s=30)
    assert len(dfa.propositions) == 40
    # On finite traces each pair reads "p_i at the end -> q_i at the end".
    assert dfa.num_states == 2
    assert dfa.accepts([{"p3", "q3"}]) and not dfa.accepts([{"p3"}])
    assert dfa.accepts([{"p3"}, set()])


def test_twenty_eventualities_are_exactly_counted_by_subsets():
    text = " & ".join(f"F p{i}" for i in range(5)) + " & G !(" + \
        " | ".join(f"q{i}" for i in range(20)) + ")"
    dfa = translate(text, timeout_s=30)
    assert len(dfa.propositions) == 25
    assert dfa.num_states == 2 ** 5 + 1  # seen subsets of p0..p4, and the sink
    trace = [{"p0", "p1"}, {"p2"}, {"p3", "p4"}]
    assert dfa.accepts(trace)
    assert not dfa.accepts(trace + [{"q17"}])
    assert dfa.level(dfa.initial) == 1
