"""BDD package of the translation: canonicity, ITE, composition, cofactors, limits."""

import itertools

import pytest

from ltl_planner.automaton import TranslationLimitError
from ltl_planner.automaton import bdd as bdd_module
from ltl_planner.automaton.bdd import FALSE, TRUE, BddManager
from ltl_planner.automaton.deadline import Deadline


def manager(timeout_s: float = 10.0) -> BddManager:
    return BddManager(Deadline.starting_now("test formula", timeout_s))


def test_equal_functions_are_equal_nodes():
    b = manager()
    x, y, z = (b.variable(v) for v in range(3))
    assert b.conj(x, y) == b.conj(y, x)
    assert b.disj(b.conj(x, y), x) == x  # absorption
    assert b.conj(b.disj(x, y), b.disj(x, z)) == b.disj(x, b.conj(y, z))  # distributivity
    assert b.conj(x, b.variable(0, False)) == FALSE
    assert b.disj(x, b.variable(0, False)) == TRUE


def test_ite_matches_its_truth_table():
    b = manager()
    x, y, z = (b.variable(v) for v in range(3))
    f = b.ite(b.disj(x, z), b.conj(y, z), b.variable(1, False))
    for bits in itertools.product((False, True), repeat=3):
        expected = (bits[1] and bits[2]) if (bits[0] or bits[2]) else not bits[1]
        assert b.evaluate(f, lambda v, bits=bits: bits[v]) == expected, bits


def test_compose_substitutes_all_variables_at_once():
    b = manager()
    v = [b.variable(i) for i in range(4)]
    f = b.disj(v[0], b.conj(v[2], v[3]))
    # 0 := 1 & 2, 2 := 0, 3 := true (1 unchanged)
    substitution = [b.conj(v[1], v[2]), v[1], v[0], TRUE]
    assert b.compose(f, substitution, {}) == b.disj(b.conj(v[1], v[2]), v[0])


def test_cofactor_table_indexes_letters_by_bit():
    b = manager()
    x0, x1, y, z = (b.variable(v) for v in range(4))
    f = b.disj(b.conj(x0, y), b.conj(b.variable(0, False), b.conj(x1, z)))
    # letter m: bit 0 = x0, bit 1 = x1
    assert b.cofactor_table(f, 2) == [FALSE, y, z, y]


def test_paths_through_thousands_of_variables_need_no_recursion():
    b = manager()
    chain = TRUE
    for v in range(3000, -1, -1):
        chain = b.conj(b.variable(v), chain)
    shifted = b.compose(chain, [b.variable(v + 1) for v in range(3001)], {})
    assert b.evaluate(shifted, lambda v: v != 0)
    assert not b.evaluate(shifted, lambda v: v != 3001)
    assert b.ite(chain, shifted, FALSE) == b.conj(b.variable(0), shifted)


def test_node_limit_is_a_translation_limit_error(monkeypatch):
    monkeypatch.setattr(bdd_module, "MAX_BDD_NODES", 10)
    b = manager()
    with pytest.raises(TranslationLimitError) as info:
        for v in range(20):
            b.variable(v)
    assert info.value.quantity == "BDD nodes"
    assert "needs 11 BDD nodes or more, above the limit of 10; the formula's automaton " \
           "is too large" in str(info.value)


def test_deadline_is_a_translation_limit_error():
    b = manager(timeout_s=-1.0)
    with pytest.raises(TranslationLimitError, match="seconds of translation or more, above "
                       "the limit of -1.0; the time bound ran out during the BDD operations"):
        b.check_deadline()
