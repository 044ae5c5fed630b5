"""Lockstep bookkeeping: exact stamps, counted misses, named failure when the controller is silent."""

import pytest

from ltl_locomotion.lockstep import ControllerSilentError, Lockstep, LockstepConfig, RealTimeFactor, RealTimePacer


def test_only_the_command_stamped_with_the_current_tick_answers_it():
    lockstep = Lockstep(LockstepConfig(time_step_ns=1_000_000))
    lockstep.advance()
    lockstep.advance()
    assert lockstep.stamp_ns() == 2_000_000
    assert lockstep.answers_current_tick(2_000_000)
    assert not lockstep.answers_current_tick(1_000_000)


def test_misses_are_counted_and_reset_by_a_command():
    lockstep = Lockstep(LockstepConfig(max_consecutive_missed_commands=3))
    lockstep.command_missed()
    lockstep.command_missed()
    lockstep.command_received()
    lockstep.command_missed()
    assert lockstep.missed_commands == 3
    assert lockstep.consecutive_misses == 1


def test_a_silent_controller_is_a_named_failure():
    lockstep = Lockstep(LockstepConfig(command_timeout_s=0.02, max_consecutive_missed_commands=2))
    lockstep.tick = 41
    lockstep.command_missed()
    with pytest.raises(ControllerSilentError, match="no command for 2 consecutive ticks .* tick 41") as caught:
        lockstep.command_missed()
    assert caught.value.consecutive_misses == 2


def test_real_time_factor_is_simulated_over_wall_time():
    factor = RealTimeFactor(time_step_s=0.001)
    factor.update(0, wall_s=10.0)
    assert factor.update(500, wall_s=11.0) == pytest.approx(0.5)


def test_the_real_time_pacer_waits_until_a_tick_is_due_and_never_when_late():
    pacer = RealTimePacer(time_step_s=0.001, first_tick=100, first_wall_s=50.0)
    assert pacer.wait_s(100, 50.0) == 0.0
    # Tick 150 is due 50 ms of wall time after tick 100.
    assert abs(pacer.wait_s(150, 50.02) - 0.03) < 1e-12
    assert pacer.wait_s(150, 50.08) == 0.0
