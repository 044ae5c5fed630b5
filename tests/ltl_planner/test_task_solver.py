"""TaskSolver: every bad task becomes a rejected outcome naming the problem, before costly work."""

from pathlib import Path

import pytest

from ltl_planner.automaton import LtlSyntaxError, propositions_of
from ltl_planner.task_solver import TaskSolver

WORLD = Path(__file__).resolve().parents[2] / "config" / "environments" / "test_small.yaml"


def test_propositions_of_lists_names_in_order_without_translating():
    assert propositions_of("F red & G !obs & F red U \"Blue Zone\"") == ("red", "obs", "Blue Zone")
    with pytest.raises(LtlSyntaxError) as error:
        propositions_of("F red &")
    assert error.value.column == 8


def test_unknown_names_are_rejected_on_the_parse_even_when_translating_would_be_costly():
    # 30 conjoined F's: a 2^30-state automaton the translator would give up on only after seconds.
    task = " & ".join(f"F p{i}" for i in range(30))
    outcome = TaskSolver(str(WORLD), "scn1", "levelset").solve(1, task)
    assert outcome.state == "rejected"
    assert outcome.detail.startswith("unknown propositions p0, p1, p2"), outcome.detail
    assert "environment 'test_small' defines obs, red, yellow; fix: use only these names" in outcome.detail


def test_a_syntax_error_is_still_named_by_its_column_before_any_name_check():
    outcome = TaskSolver(str(WORLD), "scn1", "levelset").solve(2, "F bogus &")
    assert outcome.state == "rejected"
    assert outcome.detail.startswith("syntax error at column 10"), outcome.detail
