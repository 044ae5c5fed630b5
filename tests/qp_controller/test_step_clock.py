"""qp_controller.gait.step_clock: the phase sequence and step timing on a hand-made plan, no robot."""

import dataclasses

import numpy as np
import pytest

from qp_controller import diagnostics as diag
from qp_controller.gait.step_clock import StepClock, other_foot, single_support_phase, stopped_clock, unit_clamp
from qp_controller.plan import FEET, Footstep

LEFT, RIGHT = FEET

# Initial contacts (left, right), then left, right, left; touchdown times t_k [s], headings [rad].
FOOTSTEPS = (
    Footstep(LEFT, np.array([0.0, 0.1, 0.01]), 0.0, 0.0),
    Footstep(RIGHT, np.array([0.0, -0.1, 0.01]), 0.0, 0.5),
    Footstep(LEFT, np.array([0.3, 0.1, 0.01]), 0.2, 1.0),
    Footstep(RIGHT, np.array([0.6, -0.1, 0.01]), 0.4, 1.4),
    Footstep(LEFT, np.array([0.9, 0.1, 0.01]), 0.4, 1.8),
)


def walk(double_support_s: float) -> list[tuple[str, int, float]]:
    """(phase, step index, step start [s]) after each event of a walk that lands every foot at 90 %
    of its step, from reset to done."""
    clock = stopped_clock(FOOTSTEPS, stop_ticks=2)
    seen = [(clock.phase, clock.step_index, clock.step_start_s)]
    clock = clock.stop_ticked().stop_ticked()
    seen.append((clock.phase, clock.step_index, clock.step_start_s))
    t = FOOTSTEPS[1].touchdown_time_s
    assert clock.lift_off_due(FOOTSTEPS, t) and not clock.lift_off_due(FOOTSTEPS, t - 1e-3)
    clock = clock.lifted_off(t)
    seen.append((clock.phase, clock.step_index, clock.step_start_s))
    while clock.phase != diag.PHASE_DONE:
        t = clock.step_start_s + 0.9 * clock.step_duration_s(FOOTSTEPS)
        clock = clock.touched_down(t, clock.swing_foot, len(FOOTSTEPS), double_support_s)
        seen.append((clock.phase, clock.step_index, clock.step_start_s))
        if clock.phase == diag.PHASE_DOUBLE_SUPPORT:
            assert not clock.lift_off_due(FOOTSTEPS, t + 0.5 * double_support_s)
            assert clock.lift_off_due(FOOTSTEPS, t + double_support_s)
            clock = clock.lifted_off(t + double_support_s, keep_step_start=True)
            seen.append((clock.phase, clock.step_index, clock.step_start_s))
    return seen


def test_phase_sequence_without_double_support_between_steps():
    seen = walk(double_support_s=0.0)
    assert [phase for phase, _, _ in seen] == [
        diag.PHASE_STOP, diag.PHASE_DOUBLE_SUPPORT,
        diag.PHASE_SINGLE_SUPPORT_RIGHT,  # standing on footsteps[1] (right), the left swings
        diag.PHASE_SINGLE_SUPPORT_LEFT, diag.PHASE_SINGLE_SUPPORT_RIGHT, diag.PHASE_DONE,
    ]
    assert [index for _, index, _ in seen] == [2, 2, 2, 3, 4, 5]
    # Each step starts at the previous touchdown: 90 % of 0.5 s after 0.5 s, then 90 % of 0.4 s.
    assert [start for _, _, start in seen][3:] == pytest.approx([0.95, 0.95 + 0.36, 0.95 + 0.72])


def test_phase_sequence_with_double_support_between_steps_keeps_the_step_start():
    seen = walk(double_support_s=0.1)
    assert [phase for phase, _, _ in seen] == [
        diag.PHASE_STOP, diag.PHASE_DOUBLE_SUPPORT, diag.PHASE_SINGLE_SUPPORT_RIGHT,
        diag.PHASE_DOUBLE_SUPPORT, diag.PHASE_SINGLE_SUPPORT_LEFT,
        diag.PHASE_DOUBLE_SUPPORT, diag.PHASE_SINGLE_SUPPORT_RIGHT,
        diag.PHASE_DONE,
    ]
    # The lift-off after a double support keeps the step's start at the touchdown.
    assert seen[3][2] == seen[4][2] == pytest.approx(0.95)


def test_stop_state_counts_down_and_stop_holds_until_reset():
    clock = stopped_clock(FOOTSTEPS, stop_ticks=3)
    assert clock.stance_foot == RIGHT and clock.swing_foot == LEFT
    phases = []
    for _ in range(4):
        clock = clock.stop_ticked()
        phases.append(clock.phase)
    assert phases == [diag.PHASE_STOP, diag.PHASE_STOP, diag.PHASE_DOUBLE_SUPPORT, diag.PHASE_DOUBLE_SUPPORT]
    assert stopped_clock(FOOTSTEPS, stop_ticks=0).stop_ticked().phase == diag.PHASE_DOUBLE_SUPPORT
    held = clock.stopped()
    for _ in range(5):
        held = held.stop_ticked()
    assert held.phase == diag.PHASE_STOP and held.stop_ticks_left == -1
    assert clock.fallen().stop_ticked().phase == diag.PHASE_FALLEN


def test_transitions_return_new_clocks_and_leave_the_old_one():
    clock = stopped_clock(FOOTSTEPS, stop_ticks=1).stop_ticked().lifted_off(0.5)
    before = dataclasses.astuple(clock)
    landed = clock.touched_down(0.9, LEFT, len(FOOTSTEPS), 0.0)
    shortened = clock.shortened(0.3)
    assert dataclasses.astuple(clock) == before
    assert landed is not clock and shortened is not clock
    with pytest.raises(dataclasses.FrozenInstanceError):
        clock.phase = diag.PHASE_DONE


def test_step_duration_is_the_planned_one_capped_by_timing_adaptation():
    clock = StepClock(diag.PHASE_SINGLE_SUPPORT_RIGHT, RIGHT, step_index=2, step_start_s=0.5)
    assert clock.step_duration_s(FOOTSTEPS) == pytest.approx(0.5)
    assert clock.shortened(0.35).step_duration_s(FOOTSTEPS) == pytest.approx(0.35)
    assert clock.shortened(0.8).step_duration_s(FOOTSTEPS) == pytest.approx(0.5)
    assert clock.step_fraction(FOOTSTEPS, 0.85) == pytest.approx(0.7)
    assert clock.duration_after_s(FOOTSTEPS, 2) == pytest.approx(0.4)
    # After the last footstep there is no next one: the current step's duration.
    assert clock.shortened(0.35).duration_after_s(FOOTSTEPS, 4) == pytest.approx(0.35)
    # A touchdown resets the adaptation; a double support between steps too.
    landed = clock.shortened(0.35).touched_down(0.8, LEFT, len(FOOTSTEPS), 0.0)
    assert landed.duration_override_s is None and landed.step_duration_s(FOOTSTEPS) == pytest.approx(0.4)


def test_heading_blends_over_single_support_and_holds_otherwise():
    clock = StepClock(diag.PHASE_SINGLE_SUPPORT_LEFT, LEFT, step_index=3, step_start_s=1.0)
    assert clock.heading_rad(FOOTSTEPS, 1.0) == pytest.approx(0.2)
    assert clock.heading_rad(FOOTSTEPS, 1.2) == pytest.approx(0.3)
    assert clock.heading_rad(FOOTSTEPS, 5.0) == pytest.approx(0.4)
    double = dataclasses.replace(clock, phase=diag.PHASE_DOUBLE_SUPPORT)
    assert double.heading_rad(FOOTSTEPS, 1.2) == pytest.approx(0.2)
    assert dataclasses.replace(clock, phase=diag.PHASE_DONE, step_index=5).heading_rad(FOOTSTEPS, 9.0) == 0.4


def test_names_and_clamp():
    assert single_support_phase(LEFT) == diag.PHASE_SINGLE_SUPPORT_LEFT
    assert single_support_phase(RIGHT) == diag.PHASE_SINGLE_SUPPORT_RIGHT
    assert other_foot(LEFT) == RIGHT and other_foot(RIGHT) == LEFT
    assert [unit_clamp(v) for v in (-0.5, 0.25, 1.5)] == [0.0, 0.25, 1.0]
    between = StepClock(diag.PHASE_DOUBLE_SUPPORT, LEFT, step_index=3)
    assert between.between_steps and not dataclasses.replace(between, step_index=2).between_steps
