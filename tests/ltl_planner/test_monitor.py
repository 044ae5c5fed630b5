"""TaskMonitor: runtime verification of eq. (5) on CoM traces, with the real translator."""

import numpy as np

from ltl_planner.automaton import translate
from ltl_planner.monitor import PENDING, SATISFIED, VIOLATED, TaskMonitor

# Three unit squares on the x axis: red at x in [1, 2), yellow at [3, 4), green at [5, 6).
_REGIONS = {"red": (1.0, 2.0), "yellow": (3.0, 4.0), "green": (5.0, 6.0)}


def _labeller(com_position_in_world):
    x = float(com_position_in_world[0])
    return {name for name, (lo, hi) in _REGIONS.items() if lo <= x < hi}


def _walk(monitor, xs, boundary_every=10):
    state = monitor.state()
    for i, x in enumerate(xs):
        state = monitor.read_sample(np.array([x, 0.0, 0.8]))
        if (i + 1) % boundary_every == 0:
            state = monitor.step_boundary()
    return state


def test_trace_through_red_to_yellow_is_satisfied_at_a_step_boundary():
    monitor = TaskMonitor(translate("F red & F G yellow & G !green"), _labeller)
    state = _walk(monitor, np.linspace(0.0, 3.5, 351))
    assert state.verdict == SATISFIED
    assert state.level == 0
    assert state.labels == ("yellow",)


def test_trace_that_skips_red_stays_pending():
    monitor = TaskMonitor(translate("F red & F G yellow & G !green"), _labeller)
    # From yellow straight on: never red, never green.
    state = _walk(monitor, np.linspace(3.2, 3.9, 71))
    assert state.verdict == PENDING
    assert state.level > 0


def test_entering_green_is_violated_and_latches():
    monitor = TaskMonitor(translate("F red & F G yellow & G !green"), _labeller)
    # Yellow without red first is not enough, so the trace is still pending when it enters green.
    state = _walk(monitor, np.linspace(2.5, 5.5, 301))
    assert state.verdict == VIOLATED
    assert state.level == -1
    # Leaving green again does not clear the verdict.
    state = _walk(monitor, np.linspace(3.2, 3.5, 31))
    assert state.verdict == VIOLATED


def test_accepting_between_boundaries_is_not_yet_satisfied():
    monitor = TaskMonitor(translate("F yellow"), _labeller)
    state = monitor.read_sample(np.array([3.5, 0.0, 0.8]))
    assert monitor.state().automaton_state in translate("F yellow").accepting_states
    assert state.verdict == PENDING
    assert monitor.step_boundary().verdict == SATISFIED


def test_restart_reads_a_fresh_trace():
    monitor = TaskMonitor(translate("G !green"), _labeller)
    assert monitor.read_sample(np.array([5.5, 0.0, 0.8])).verdict == VIOLATED
    monitor.restart()
    state = monitor.state()
    assert state.verdict == PENDING
    assert state.samples_read == 0
