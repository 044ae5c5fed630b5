"""Dfa interface: stepping, masks, state classes, errors, renderings, guards, limits."""

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltl_planner.automaton import (
    MAX_TABLE_ENTRIES,
    MAX_TABLE_PROPOSITIONS,
    AutomatonError,
    AutomatonUsageError,
    TranslationLimitError,
    UnsatisfiableFormulaError,
    translate,
)
from ltl_planner.automaton.guards import cover, guard_text
from ltl_planner.exceptions import LtlPlannerError
from ltl_planner.tasks import load_tasks

EQ5 = "F red & F G yellow & G !green"


def test_step_and_step_mask_agree_and_ignore_foreign_labels():
    dfa = translate(EQ5)
    bit = {p: 1 << i for i, p in enumerate(dfa.propositions)}
    q = dfa.step(dfa.initial, ["red", "blue_region_not_in_formula"])
    assert q == dfa.step_mask(dfa.initial, bit["red"]) == dfa.table[dfa.initial][bit["red"]]
    assert dfa.mask_of({"red", "yellow", "other"}) == bit["red"] | bit["yellow"]
    assert dfa.is_accepting(dfa.step(q, {"yellow"}))


def test_string_labels_are_rejected_with_a_fix():
    dfa = translate(EQ5)
    with pytest.raises(AutomatonUsageError) as info:
        dfa.step(0, "red")
    assert info.value.value == "red"
    assert "labels must be an iterable of proposition names, got the string 'red'; " \
           "write ['red'] for a single proposition" in str(info.value)


def test_unknown_state_is_rejected():
    dfa = translate(EQ5)
    with pytest.raises(AutomatonUsageError, match=r"state 7 is not a state of this automaton; "
                                                  r"states are 0\.\.3"):
        dfa.step(7, [])


def test_unsatisfiable_formula_is_flagged_and_can_raise():
    dfa = translate("F a & G !a")
    assert dfa.is_unsatisfiable
    assert dfa.num_states == 1 and dfa.level(0) is None and dfa.num_levels == 0
    with pytest.raises(UnsatisfiableFormulaError) as info:
        dfa.require_satisfiable()
    assert info.value.formula == "F a & G !a"
    assert "is unsatisfiable on finite traces: the initial automaton state is a sink" \
        in str(info.value)
    assert translate(EQ5).require_satisfiable().num_states == 4


def test_exceptions_derive_from_the_package_base():
    assert issubclass(AutomatonError, LtlPlannerError)
    for cls in (AutomatonUsageError, TranslationLimitError, UnsatisfiableFormulaError):
        assert issubclass(cls, AutomatonError)


def test_many_propositions_need_no_dense_table():
    n = 40
    dfa = translate(" | ".join(f"p{i}" for i in range(n)))
    assert len(dfa.propositions) == n and dfa.num_states == 3
    bit = {p: 1 << i for i, p in enumerate(dfa.propositions)}
    assert dfa.is_accepting(dfa.step_mask(dfa.initial, bit["p37"]))
    assert dfa.is_sink(dfa.step_mask(dfa.initial, 0))
    # The state's diagram tests each proposition at most once.
    assert len(dfa.transitions.node_var) == n
    guards = {t: cubes for q, t, cubes in dfa.guards() if q == dfa.initial}
    assert len(guards[dfa.step_mask(dfa.initial, 0)]) == 1  # the one all-false cube
    assert len(guards[dfa.step_mask(dfa.initial, 1)]) == n  # one cube per first true bit


def test_dense_table_above_its_limit_names_the_limit():
    n = MAX_TABLE_PROPOSITIONS + 1
    dfa = translate(" & ".join(f"F p{i}" for i in range(3)) + " & G !(" +
                    " | ".join(f"q{i}" for i in range(n - 3)) + ")")
    with pytest.raises(AutomatonUsageError) as info:
        dfa.table
    assert info.value.value == n
    assert f"the dense table of this automaton would have 2^{n} columns x {dfa.num_states} " \
           f"states = {dfa.num_states << n} entries, above the limit of " \
           f"2^{MAX_TABLE_PROPOSITIONS} columns (MAX_TABLE_PROPOSITIONS) and " \
           f"{MAX_TABLE_ENTRIES} entries (MAX_TABLE_ENTRIES); step with dfa.step_mask(q, mask)" \
           in str(info.value)
    with pytest.raises(AutomatonUsageError, match=r"read the transitions with dfa\.guards\(\)"):
        dfa.edges()
    # Stepping, levels and the renderings do not need it.
    trace = [{"p0"}, {"p1"}, {"p2"}]
    assert dfa.accepts(trace) and not dfa.accepts(trace + [{"q5"}])
    assert "state 0: initial" in dfa.to_text() and "--END--" in dfa.to_hoa()


def test_timeout_is_a_limit_error():
    with pytest.raises(TranslationLimitError, match="seconds of translation"):
        translate(" U ".join(["a", "b"] * 400), timeout_s=0.01)


def test_constants():
    true, false = translate("true"), translate("false")
    assert true.accepts([set()]) and not true.is_unsatisfiable
    assert false.is_unsatisfiable
    assert true.propositions == () and true.table[0] == (1,)


def test_hoa_is_well_formed():
    dfa = translate(load_tasks()["phi1"])
    hoa = dfa.to_hoa()
    body = hoa.split("--BODY--\n")[1].split("--END--")[0]
    states = re.findall(r"^State: (\d+)", body, flags=re.M)
    assert states == [str(q) for q in range(dfa.num_states)]
    assert f"States: {dfa.num_states}\n" in hoa and "Start: 0\n" in hoa
    edges = re.findall(r"^\[([^\]]+)\] (\d+)$", body, flags=re.M)
    assert len(edges) == len(dfa.edges())
    assert all(re.fullmatch(r"t|!?\d(&!?\d)*( \| !?\d(&!?\d)*)*", g) for g, _ in edges)


def test_dot_escapes_quoted_names():
    dot = translate('F "a\\b"').to_dot()
    assert '[label="\\"a\\\\b\\""]' in dot


@settings(max_examples=200, derandomize=True, deadline=None)
@given(st.integers(1, 5).flatmap(
    lambda n: st.tuples(st.just(n), st.frozensets(st.integers(0, (1 << n) - 1)))))
def test_guard_cover_is_exact(case):
    n, masks = case
    cubes = cover(masks, n)
    covered = {m for m in range(1 << n) if any(m & care == value for value, care in cubes)}
    assert covered == set(masks)


def test_guard_text():
    props = ("green", "red", "yellow")
    assert guard_text(range(8), props) == "true"
    assert guard_text([], props) == "false"
    assert guard_text([1, 3, 5, 7], props) == "green"
    assert guard_text([2], props) == "!green & red & !yellow"


def test_transition_diagram_limit_names_the_resource(monkeypatch):
    # G p1 & F p2 & ... & F p8: 128 states, 3^7-odd diagram nodes.
    monkeypatch.setattr("ltl_planner.automaton.product.MAX_DIAGRAM_NODES", 100)
    with pytest.raises(TranslationLimitError) as info:
        translate("G p1 & " + " & ".join(f"F p{i}" for i in range(2, 9)))
    assert info.value.quantity == "transition diagram nodes"
    assert "needs 101 transition diagram nodes or more, above the limit of 100; the " \
           "automaton's transitions are too large" in str(info.value)
