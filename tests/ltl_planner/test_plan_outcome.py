"""plan_outcome.with_first_foot: a plan from a step boundary stands first on that boundary's foot."""

import pytest

from ltl_planner.exceptions import PlannerUsageError
from ltl_planner.plan_outcome import LEFT, RIGHT, SUCCEEDED, PlannedStep, PlanOutcome, with_first_foot


def _outcome() -> PlanOutcome:
    steps = tuple(PlannedStep((0.5 * k, 0.0, 0.0), 0.0, k % 2, k * 0.6, k * 0.6 + 0.3, (k + 1) * 0.6, 0)
                  for k in range(4))
    return PlanOutcome(1, "F red", SUCCEEDED, "plan of 3 steps", steps=steps)


def test_feet_are_swapped_when_the_plan_must_start_on_the_right():
    relabelled = with_first_foot(_outcome(), RIGHT)
    assert [step.foot for step in relabelled.steps] == [RIGHT, LEFT, RIGHT, LEFT]
    assert ([step.position_in_world for step in relabelled.steps]
            == [step.position_in_world for step in _outcome().steps])


def test_a_plan_already_on_its_first_foot_is_returned_as_is():
    outcome = _outcome()
    assert with_first_foot(outcome, LEFT) is outcome


def test_an_unknown_first_foot_is_named():
    with pytest.raises(PlannerUsageError, match=r"first_foot = 2 must be LEFT \(0\) or RIGHT \(1\); fix the start"):
        with_first_foot(_outcome(), 2)
