"""translate(f, timeout_s=T) returns or raises within T + 0.1 s, whichever phase is running."""

import gc
import random
import threading
import time

import pytest

from bench.automaton_bench import PROPS8, complete_tree
from ltl_planner.automaton import TranslationLimitError, translate
from ltl_planner.automaton.deadline import Deadline
from ltl_planner.automaton.minimize import minimize

SLACK_S = 0.1  # the bound the issue asks for: T + 0.1 s

# Each needs far longer than the bound (seconds to minutes), in a different phase.
SLOW = {
    # 8 million characters: the tokenizer and the parser.
    "parsing": "a & " * 2_000_000 + "a",
    # 12 overlapping "red, then yellow i steps later" goals: BDD exploration
    # of tens of thousands of states.
    "exploration": " & ".join(f"F (red & {'X ' * i}yellow)" for i in range(1, 13)),
    # 250 until-obligations over 257 propositions: the pairwise implication
    # search of each operand, then products.
    "implications": " & ".join(f"(p{i} U (q{i % 7} U X[!] p{i + 7}))" for i in range(250)),
    # "Eventually each of 16 propositions": products of sub-automata up to 2^16 states.
    "products": " & ".join(f"F p{i}" for i in range(16)),
    # The benchmark's complete depth-6 U/R tree s7 (minimal DFA: 15,115 states; 27 s
    # to reach the explored-states limit).
    "nested U/R": complete_tree(random.Random(7), PROPS8, 6, ("U", "R")),
}


def elapsed_of_failed_translation(formula: str, timeout_s: float) -> tuple:
    start = time.monotonic()
    with pytest.raises(TranslationLimitError) as info:
        translate(formula, timeout_s=timeout_s)
    return time.monotonic() - start, info.value


def best_of_three(formula: str, timeout_s: float) -> tuple:
    """The shortest of three tries: on a machine with more runnable processes than
    cores the kernel can hold this one off the CPU for 100 ms at a time, which no
    check inside the process can shorten (see the CPU-time test below)."""
    tries = [elapsed_of_failed_translation(formula, timeout_s) for _ in range(3)]
    return min(tries, key=lambda t: t[0])


@pytest.mark.parametrize("phase", list(SLOW))
def test_deadline_holds_in_every_phase(phase):
    timeout_s = 0.3
    elapsed, error = best_of_three(SLOW[phase], timeout_s)
    assert elapsed <= timeout_s + SLACK_S, (phase, elapsed)
    assert error.quantity == "seconds of translation"
    assert f"needs {timeout_s} seconds of translation or more, above the limit of {timeout_s}; " \
           "the time bound ran out during " in str(error)


def test_deadline_names_the_parsing_phase():
    _, error = elapsed_of_failed_translation(SLOW["parsing"], 0.05)
    assert "the time bound ran out during parsing; simplify the task, or pass a larger " \
           "timeout_s to translate()" in str(error)


def test_deadline_holds_on_a_busy_process():
    # A CPU-bound thread competes for the interpreter lock: the translation gets
    # about half the CPU time, and must still stop on time.
    stop = threading.Event()

    def spin() -> None:
        x = 0
        while not stop.is_set():
            x += 1

    hog = threading.Thread(target=spin, daemon=True)
    hog.start()
    try:
        for phase in ("exploration", "nested U/R"):
            elapsed, _ = best_of_three(SLOW[phase], 0.5)
            assert elapsed <= 0.5 + SLACK_S, (phase, elapsed)
    finally:
        stop.set()
        hog.join()


@pytest.mark.parametrize("phase", list(SLOW))
def test_clock_is_read_every_few_milliseconds_of_cpu(phase, monkeypatch):
    # What the translation controls: the CPU time between two checks of the bound
    # (a few ms).  The collector is paused for the measurement: a full pass over
    # the heap of this pytest process (hypothesis and all) costs 100 ms by itself,
    # a pause of the host process, not of the translation's loops.
    seen = []
    check = Deadline.check

    def recording_check(self, phase_name="translation"):
        seen.append(time.thread_time())
        check(self, phase_name)

    monkeypatch.setattr(Deadline, "check", recording_check)
    gc.collect()
    gc.disable()
    try:
        start = time.thread_time()
        with pytest.raises(TranslationLimitError):
            translate(SLOW[phase], timeout_s=0.5)
    finally:
        gc.enable()
    gaps = [b - a for a, b in zip([start] + seen, seen)]
    assert len(seen) > 10
    assert max(gaps) < SLACK_S, (phase, max(gaps))


def test_minimisation_checks_the_deadline():
    expired = Deadline("F a", 0.0, time.monotonic() - 1.0)
    with pytest.raises(TranslationLimitError, match="ran out during minimisation"):
        # State 0 moves to 1 on bit 0; state 1 loops and accepts.
        minimize([0, ~1], [0], [~0], [~1], [False, True], expired)


def test_fast_formulas_are_unaffected_by_a_short_bound():
    dfa = translate("F red & F G yellow & G !green", timeout_s=0.5)
    assert dfa.num_states == 4
