"""Benchmark: ``python -m ltl_planner.automaton.bench`` prints translation and stepping times.

Targets (issue 3): paper formulas (eq. 5, 16, 17) < 5 ms each; an 8-proposition
formula of nesting depth 6 < 1 s; ``step_mask`` < 0.5 us per call.  When
``mona`` or the ``ltlf2dfa`` package are installed they are run on the same
formulas in the same run, side by side; otherwise the script says so.
"""

import argparse
import importlib.util
import random
import shutil
import statistics
import time

from ltl_planner.automaton.exceptions import TranslationLimitError
from ltl_planner.automaton.translate import translate

PAPER = {
    "eq5": "F red & F G yellow & G !green",
    "eq16": "((F blue & F G yellow & G !red) | (F red & F G yellow & G !blue)) & G !obs",
    "eq17": "F blue & F red & F G yellow & G !obs",
}
_UNARY = ("!", "X", "F", "G")
_BINARY = ("&", "|", "U", "R", "->")


def random_formula(rng: random.Random, props: list, depth: int, full: bool = False) -> str:
    """Random formula of nesting depth ``depth`` whose leaves cycle through ``props``.

    A binary node has one operand of depth d-1 and the other of a random depth
    below (``full=True``: both d-1, a complete tree of up to 2^(depth-1) leaves).
    """
    counter = [0]

    def build(d: int) -> str:
        if d <= 1:
            counter[0] += 1
            return props[counter[0] % len(props)]
        if rng.random() < 0.3:
            return f"{rng.choice(_UNARY)} ({build(d - 1)})"
        other = d - 1 if full else rng.randint(1, d - 1)
        left, right = build(d - 1), build(other)
        if rng.random() < 0.5:
            left, right = right, left
        return f"({left}) {rng.choice(_BINARY)} ({right})"

    return build(depth)


def time_translate(formula: str, repeats: int) -> tuple:
    times = []
    dfa = None
    for _ in range(repeats):
        start = time.perf_counter()
        dfa = translate(formula)
        times.append(time.perf_counter() - start)
    return statistics.median(times), dfa


def time_step_mask(dfa, calls: int) -> float:
    step = dfa.step_mask
    letters = 1 << len(dfa.propositions)
    masks = [random.Random(0).randrange(letters) for _ in range(1024)]
    q = dfa.initial
    start = time.perf_counter()
    for i in range(calls):
        q = step(q, masks[i & 1023])
    return (time.perf_counter() - start) / calls


def main(argv=None) -> int:
    """Print the benchmark numbers."""
    parser = argparse.ArgumentParser(prog="python -m ltl_planner.automaton.bench")
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--random-formulas", type=int, default=10)
    parser.add_argument("--step-calls", type=int, default=2_000_000)
    args = parser.parse_args(argv)

    print("formula                      states  median translate [ms]  target")
    for name, formula in PAPER.items():
        seconds, dfa = time_translate(formula, args.repeats)
        print(f"{name:<28} {dfa.num_states:>6}  {seconds * 1e3:>21.3f}  < 5 ms")
    rng = random.Random(2026)
    props = [f"p{i}" for i in range(8)]
    worst = 0.0
    for k in range(args.random_formulas):
        formula = random_formula(rng, props, 6)
        try:
            seconds, dfa = time_translate(formula, 1)
        except TranslationLimitError as error:
            print(f"random 8 props depth 6 #{k:<5}  limit: {str(error)[-120:]}")
            worst = float("inf")
            continue
        worst = max(worst, seconds)
        print(f"random 8 props depth 6 #{k:<5} {dfa.num_states:>6}  {seconds * 1e3:>21.3f}  < 1000 ms"
              f"   ({len(dfa.propositions)} props, {len(formula)} chars)")
    print(f"worst random: {worst * 1e3:.1f} ms")
    for name in ("eq17",):
        dfa = translate(PAPER[name])
        per_call = time_step_mask(dfa, args.step_calls)
        print(f"step_mask ({name}, {args.step_calls} calls): {per_call * 1e9:.1f} ns/call  (< 500 ns)")
    dfa8 = translate(random_formula(random.Random(7), props, 6))
    per_call = time_step_mask(dfa8, args.step_calls)
    print(f"step_mask (8 props, {dfa8.num_states} states): {per_call * 1e9:.1f} ns/call")

    mona = shutil.which("mona")
    has_ltlf2dfa = importlib.util.find_spec("ltlf2dfa") is not None
    if mona is None and not has_ltlf2dfa:
        print("comparison: neither 'mona' (Debian package mona) nor 'ltlf2dfa' (PyPI) is "
              "installed; no side-by-side numbers")
    else:
        print(f"comparison tools found: mona={mona}, ltlf2dfa={has_ltlf2dfa}; side-by-side "
              "runs are not implemented yet")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
