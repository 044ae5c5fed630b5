"""Benchmark reference (ltlf2dfa + MONA): syntax translation, MONA output parsing, and the
language comparison, all without running the optional tools."""

import random

import pytest

from bench.automaton_bench import PROPS8, complete_tree
from ltl_planner.automaton import reference, translate
from ltl_planner.automaton.exceptions import ReferenceToolError
from ltl_planner.automaton.reference import (
    MonaDfa,
    _parse_mona_output,
    compare,
    to_ltlf2dfa_text,
)

EQ5 = "F red & F G yellow & G !green"

# Output of `mona -q -u -w` (MONA 1.4-18, Debian) on ltlf2dfa 2.0.0's encoding of
# to_ltlf2dfa_text(EQ5) (p0 = green, p1 = red, p2 = yellow), recorded once.
MONA_EQ5_OUTPUT = """\
DFA for formula with free variables: P1 P2 P0
Initial state: 0
Accepting states: 4
Rejecting states: 0 1 2 3

Automaton has 5 states and 9 BDD-nodes
Transitions:
State 0: XXX -> state 1
State 1: 0X0 -> state 1
State 1: 0X1 -> state 2
State 1: 100 -> state 3
State 1: 101 -> state 2
State 1: 110 -> state 4
State 1: 111 -> state 2
State 2: XXX -> state 2
State 3: X00 -> state 3
State 3: X01 -> state 2
State 3: X10 -> state 4
State 3: X11 -> state 2
State 4: X00 -> state 3
State 4: X01 -> state 2
State 4: X10 -> state 4
State 4: X11 -> state 2
"""


def test_weak_and_strong_next_map_to_ltlf2dfa_wx_and_x():
    dfa = translate("X a & X[!] b")
    assert to_ltlf2dfa_text("X a & X[!] b", dfa.propositions) == "((WX p0) & (X p1))"
    assert to_ltlf2dfa_text(EQ5, ("green", "red", "yellow")) == \
        "((true U p1) & (true U (false R p2)) & (false R !p0))"
    assert to_ltlf2dfa_text("a W b", ("a", "b")) == "(p1 R (p0 | p1))"


def mona_eq5() -> MonaDfa:
    num_states, table, accepting, cubes = _parse_mona_output(MONA_EQ5_OUTPUT, 3)
    return MonaDfa(num_states, table, accepting, 0.0, 0.0, cubes)


def test_mona_output_is_read_into_a_dense_table_over_our_bits():
    mona = mona_eq5()
    assert mona.num_states == 5
    assert mona.accepting == (False, False, False, False, True)
    # red (bit 1) then yellow (bit 2): state 1 -> 3 -> 4, accepting.
    assert mona.accepts([0b010, 0b100])
    assert not mona.accepts([0b010, 0b101])  # green seen: sink
    assert mona.table.shape == (5, 8)


def test_compare_finds_equal_and_different_languages():
    dfa = translate(EQ5)
    same = compare(dfa, mona_eq5(), traces=300)
    assert same.equivalent and same.agree == same.traces == 300
    assert not same.mona_accepts_empty
    other = compare(translate("F red & F yellow & G !green"), mona_eq5(), traces=300)
    assert not other.equivalent
    assert other.agree < other.traces


def test_mona_output_without_an_automaton_is_an_error():
    with pytest.raises(ReferenceToolError) as info:
        _parse_mona_output("*** out of memory", 3)
    assert info.value.tool == "mona"
    assert "reference tool mona failed: no automaton in its output '*** out of memory'" \
        in str(info.value)


def test_depth5_complete_until_release_tree_has_the_minimal_size_mona_finds():
    # 16 leaves over 8 propositions; MONA gives 87 states including its extra
    # initial state (bench side-by-side table, docs/automaton.md).
    formula = complete_tree(random.Random(1), PROPS8, 5, ("U", "R"))
    dfa = translate(formula, timeout_s=30)
    assert dfa.num_states == 86
    assert len(dfa.propositions) == 8


def test_missing_tools_give_the_install_commands(monkeypatch):
    monkeypatch.setattr(reference.shutil, "which", lambda name: None)
    assert not reference.available()
    with pytest.raises(ReferenceToolError) as info:
        reference.mona_translate(EQ5, ("green", "red", "yellow"))
    assert "'apt-get install -y mona' and '.venv/bin/pip install ltlf2dfa==2.0.0'" \
        in str(info.value)
