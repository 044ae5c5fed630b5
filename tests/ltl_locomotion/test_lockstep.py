"""Lockstep bookkeeping: exact stamps, counted misses, named failure when the controller is silent."""

import pytest

from ltl_locomotion.lockstep import (
    ACTUATION_DELAY_TICKS,
    ActuationDelayLine,
    CommandQueue,
    ControllerSilentError,
    Lockstep,
    LockstepConfig,
    LockstepConfigError,
    RealTimeFactor,
    RealTimePacer,
)


def test_only_the_command_stamped_with_the_current_tick_answers_it():
    lockstep = Lockstep(LockstepConfig(time_step_ns=1_000_000))
    lockstep.advance()
    lockstep.advance()
    assert lockstep.stamp_ns() == 2_000_000
    assert lockstep.command_stamp_ns() == 2_000_000
    assert lockstep.command_stamp_ns() != 1_000_000


def test_with_a_one_tick_delay_tick_k_applies_the_command_of_tick_k_minus_1_and_the_first_two_that_of_tick_0():
    lockstep = Lockstep(LockstepConfig(time_step_ns=1_000_000, actuation_delay_ticks=1))
    wanted = []
    for _ in range(4):
        wanted.append(lockstep.command_tick())
        lockstep.advance()
    assert wanted == [0, 0, 1, 2]
    assert lockstep.tick == 4
    assert lockstep.command_stamp_ns() == 3_000_000
    assert lockstep.command_stamp_ns() != 4_000_000


def test_a_negative_delay_is_refused_naming_the_setting_and_the_fix():
    with pytest.raises(LockstepConfigError, match=r"actuation_delay_ticks = -1: a command cannot act before the "
                                                  r"state it answers; fix: give 0 .*the default.* or 1") as caught:
        LockstepConfig(actuation_delay_ticks=-1)
    assert caught.value.value == -1
    assert LockstepConfig().actuation_delay_ticks == ACTUATION_DELAY_TICKS


def test_the_command_queue_keeps_early_commands_and_drops_late_ones():
    queue = CommandQueue()
    for stamp_ns in (1, 2, 3):
        queue.add(stamp_ns, f"u{stamp_ns}")
    assert queue.take(2) == "u2"
    assert len(queue) == 2  # u2 stays (ticks 0..d apply tick 0's), u1 answered a held tick: dropped
    assert queue.take(2) == "u2"
    assert queue.take(4) is None
    assert len(queue) == 0


def test_the_in_process_delay_line_applies_what_sim_node_applies():
    lockstep = Lockstep(LockstepConfig(actuation_delay_ticks=1))
    line = ActuationDelayLine(1)
    applied = []
    for tick in range(5):
        applied.append(line.apply(f"u{tick}"))
        assert applied[-1] == f"u{lockstep.command_tick()}"
        lockstep.advance()
    assert applied == ["u0", "u0", "u1", "u2", "u3"]
    assert [ActuationDelayLine(0).apply(command) for command in ("a", "b")] == ["a", "b"]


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
