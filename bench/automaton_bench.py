"""Benchmark: ``python -m bench.automaton_bench`` prints translation and stepping times.

Targets: paper formulas (eq. 5, 16, 17) < 5 ms each; an 8-proposition
formula of nesting depth 6 < 1 s; ``step_mask`` < 0.5 us per call.  Families of
large formulas (random depth-6 formulas and complete binary trees of depth 6
over 8 propositions) are reported as distributions.  When ``mona`` and the
``ltlf2dfa`` package are installed (benchmark extras, see docs/automaton.md)
they translate the same formulas in the same run, side by side, and their
automata are checked against ours (exact language equality on non-empty words,
and random traces).

``--corpus FILE`` instead runs every formula of a corpus of
third-party formulas (bench/automaton/corpus.txt, sources written down in it)
through both translators in the same run and prints CPU times (ours: this
process; MONA: the ``mona`` process's own rusage) with per-bucket medians by
number of propositions.
"""

import argparse
import random
import statistics
import time

from ltl_planner.automaton import reference
from ltl_planner.automaton.exceptions import ReferenceToolError, TranslationLimitError
from ltl_planner.automaton.formula import AP, FormulaBuilder
from ltl_planner.automaton.parser import parse
from ltl_planner.automaton.translate import translate
from ltl_planner.tasks import load_tasks

# Eq. (5), the paper's example; eqs. (16) and (17), its tasks, from config/tasks.yaml.
PAPER = {
    "eq5": "F red & F G yellow & G !green",
    "eq16": load_tasks()["phi1"],
    "eq17": load_tasks()["phi2"],
}
_UNARY = ("!", "X", "F", "G")
_BINARY = ("&", "|", "U", "R", "->")
PROPS8 = tuple(f"p{i}" for i in range(8))


def random_formula(rng: random.Random, props, depth: int, full: bool = False) -> str:
    """Random formula of nesting depth ``depth`` whose leaves cycle through ``props``.

    A binary node has one operand of depth d-1 and the other of a random depth
    below (``full=True``: both d-1).  30 % of the inner nodes are unary.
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


def complete_tree(rng: random.Random, props, depth: int, operators) -> str:
    """Complete binary tree of nesting depth ``depth``: 2^(depth-1) leaves cycling
    through ``props``, each inner node an operator drawn from ``operators``."""
    counter = [0]

    def build(d: int) -> str:
        if d <= 1:
            counter[0] += 1
            return props[counter[0] % len(props)]
        left = build(d - 1)
        return f"({left}) {rng.choice(operators)} ({build(d - 1)})"

    return build(depth)


def time_translate(formula: str, repeats: int, timeout_s: float = 60.0) -> tuple:
    """Median wall time of ``translate`` over ``repeats`` runs, and the DFA."""
    times = []
    dfa = None
    for _ in range(repeats):
        start = time.perf_counter()
        dfa = translate(formula, timeout_s=timeout_s)
        times.append(time.perf_counter() - start)
    return statistics.median(times), dfa


def time_step_mask(dfa, calls: int) -> float:
    """Seconds per ``step_mask`` call in a tight loop over random letters."""
    step = dfa.step_mask
    letters = 1 << len(dfa.propositions)
    rng = random.Random(0)
    masks = [rng.randrange(letters) for _ in range(1024)]
    q = dfa.initial
    start = time.perf_counter()
    for i in range(calls):
        q = step(q, masks[i & 1023])
    return (time.perf_counter() - start) / calls


def _family(name: str, formulas: list, timeout_s: float) -> list:
    """Translate each formula once; print one row each and the distribution."""
    print(f"\n{name}: {len(formulas)} formulas")
    print("   #  states  translate [ms]  props  chars")
    results = []
    for k, formula in enumerate(formulas):
        try:
            seconds, dfa = time_translate(formula, 1, timeout_s)
        except TranslationLimitError as error:
            print(f"{k:>4}  limit: {error.quantity} > {error.limit}")
            results.append((formula, None, None))
            continue
        results.append((formula, seconds, dfa))
        print(f"{k:>4}  {dfa.num_states:>6}  {seconds * 1e3:>14.1f}  {len(dfa.propositions):>5}"
              f"  {len(formula):>5}")
    done = [(s, d) for _, s, d in results if s is not None]
    if done:
        times = sorted(s for s, _ in done)
        sizes = sorted(d.num_states for _, d in done)
        under = sum(s < 1.0 for s in times)
        print(f"  time [ms]: median {statistics.median(times) * 1e3:.1f}, "
              f"p90 {times[int(0.9 * (len(times) - 1))] * 1e3:.1f}, max {times[-1] * 1e3:.1f}; "
              f"{under}/{len(results)} under 1 s")
        print(f"  states: median {statistics.median(sizes):.0f}, max {sizes[-1]}; "
              f"{len(results) - len(done)} hit a limit")
    return results


def _side_by_side(cases: list, repeats: int) -> None:
    """Ours vs ltlf2dfa + MONA on the same formulas, with a language cross-check."""
    print("\nside by side with ltlf2dfa 2.0.0 + MONA (same NNF formula; MONA's count "
          "includes its extra initial state 0)")
    print(f"{'formula':<16} {'ours':>5} {'mona':>5} {'mona-1':>6} {'eps':>3} "
          f"{'ours ms':>9} {'mona ms':>9} {'l2d ms':>9} {'l2d/ours':>8} {'mona/ours':>9} "
          f"{'equal':>5} {'agree':>9}")
    for name, formula in cases:
        seconds, dfa = time_translate(formula, repeats)
        try:
            mona = reference.mona_translate(formula, dfa.propositions)
        except ReferenceToolError as error:
            print(f"{name:<16} {dfa.num_states:>5}  {error}")
            continue
        check = reference.compare(dfa, mona)
        print(f"{name:<16} {dfa.num_states:>5} {mona.num_states:>5} {mona.num_states - 1:>6} "
              f"{'yes' if check.mona_accepts_empty else 'no':>3} {seconds * 1e3:>9.2f} "
              f"{mona.mona_seconds * 1e3:>9.2f} {mona.ltlf2dfa_seconds * 1e3:>9.2f} "
              f"{mona.ltlf2dfa_seconds / seconds:>8.1f} {mona.mona_seconds / seconds:>9.2f} "
              f"{'yes' if check.equivalent else 'NO':>5} {check.agree:>4}/{check.traces}")
    print("eps: MONA's automaton accepts the empty word (ours never does: the empty "
          "trace is not a model); equal: same language on all non-empty words")


BUCKETS = ((0, 2), (3, 5), (6, 8), (9, 10), (11, 12), (13, 20), (21, 50), (51, 1 << 30))
"""Proposition-count buckets of the corpus summary (the issue's five, then larger)."""


def read_corpus(path: str) -> list:
    """``[(source, formula)]`` from a corpus file: one formula per line, ``# source: ...``
    lines name where the following formulas come from, other ``#`` lines are comments."""
    entries = []
    source = "(unknown)"
    with open(path, encoding="utf-8") as file:
        for line in file:
            text = line.strip()
            if text.startswith("# source:"):
                source = text[len("# source:"):].strip().split(" @ ")[0]
            elif text and not text.startswith("#"):
                entries.append((source, text))
    return entries


def _cpu_median(run, repeats: int) -> tuple:
    """``(median CPU seconds, result)`` of ``run()``; repeated only while fast (< 0.2 s),
    where one sample is noise."""
    times = []
    result = None
    for _ in range(repeats):
        start = time.process_time()
        result = run()
        times.append(time.process_time() - start)
        if times[-1] > 0.2:
            break
    return statistics.median(times), result


def _bucket_of(num_props: int) -> tuple:
    return next(b for b in BUCKETS if b[0] <= num_props <= b[1])


def _corpus(path: str, timeout_s: float, repeats: int) -> None:
    """Ours vs MONA on every formula of the corpus, CPU time, with per-bucket medians."""
    entries = read_corpus(path)
    print(f"corpus {path}: {len(entries)} formulas; CPU time [ms] (ours: this process, "
          f"median of up to {repeats} runs; MONA: the mona process, same); limit {timeout_s} s")
    print(f"{'#':>3} {'props':>5} {'chars':>7} {'ours':>6} {'mona-1':>6} {'ours ms':>9} "
          f"{'mona ms':>9} {'equal':>5}  source")
    rows = []
    for k, (source, formula) in enumerate(entries):
        builder = FormulaBuilder()
        parse(formula, builder)
        props = tuple(sorted({n.name for n in builder.nodes if n.kind == AP}))
        ours_ms = mona_ms = None
        ours_text = mona_text = "-"
        dfa = None
        try:
            seconds, dfa = _cpu_median(lambda: translate(formula, timeout_s=timeout_s), repeats)
            ours_ms, ours_text = seconds * 1e3, str(dfa.num_states)
        except TranslationLimitError as error:
            ours_text = f"limit:{error.quantity.split()[0]}"
        try:
            # The mona process's own CPU time (ltlf2dfa's encoding runs in this one).
            runs = [reference.mona_translate(formula, props, timeout_s)]
            while len(runs) < repeats and runs[-1].mona_cpu_seconds < 0.2:
                runs.append(reference.mona_translate(formula, props, timeout_s))
            mona = runs[-1]
            mona_ms = statistics.median(r.mona_cpu_seconds for r in runs) * 1e3
            mona_text = str(mona.num_states - 1)
        except ReferenceToolError as error:
            mona = None
            mona_text = "failed"
            detail = str(error)
        equal = "-"
        if dfa is not None and mona is not None:
            check = reference.compare(dfa, mona, traces=200)
            equal = "yes" if check.equivalent and check.agree == check.traces else "NO"
        rows.append((len(props), ours_ms, mona_ms, equal))
        print(f"{k:>3} {len(props):>5} {len(formula):>7} {ours_text:>6} {mona_text:>6} "
              f"{'-' if ours_ms is None else f'{ours_ms:.2f}':>9} "
              f"{'-' if mona_ms is None else f'{mona_ms:.2f}':>9} {equal:>5}  {source}"
              + (f"  ({detail[:80]})" if mona is None else ""))
    print("\nper bucket, formulas both finished: median CPU ms ours / MONA (ratio MONA/ours); "
          "finished ours, MONA; language mismatches")
    print("| props | n | both | ours median ms | MONA median ms | MONA/ours | only ours | "
          "only MONA | neither | mismatches |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for low, high in BUCKETS:
        inside = [r for r in rows if low <= r[0] <= high]
        if not inside:
            continue
        both = [r for r in inside if r[1] is not None and r[2] is not None]
        only_ours = sum(r[1] is not None and r[2] is None for r in inside)
        only_mona = sum(r[1] is None and r[2] is not None for r in inside)
        neither = sum(r[1] is None and r[2] is None for r in inside)
        mismatches = sum(r[3] == "NO" for r in inside)
        label = f"{low}-{high}" if high < 1 << 30 else f"{low}+"
        if both:
            ours = statistics.median(r[1] for r in both)
            mona = statistics.median(r[2] for r in both)
            print(f"| {label} | {len(inside)} | {len(both)} | {ours:.2f} | {mona:.2f} | "
                  f"{mona / ours:.2f} | {only_ours} | {only_mona} | {neither} | {mismatches} |")
        else:
            print(f"| {label} | {len(inside)} | 0 | - | - | - | {only_ours} | {only_mona} | "
                  f"{neither} | {mismatches} |")


def main(argv=None) -> int:
    """Print the benchmark numbers."""
    parser = argparse.ArgumentParser(prog="python -m bench.automaton_bench")
    parser.add_argument("--repeats", type=int, default=20, help="runs per paper formula")
    parser.add_argument("--random-formulas", type=int, default=50)
    parser.add_argument("--trees", type=int, default=10, help="complete trees per family")
    parser.add_argument("--step-calls", type=int, default=2_000_000)
    parser.add_argument("--timeout-s", type=float, default=60.0, help="per translation")
    parser.add_argument("--no-compare", action="store_true", help="skip ltlf2dfa/MONA")
    parser.add_argument("--corpus", metavar="FILE",
                        help="only compare with MONA on the formulas of FILE (e.g. "
                             "bench/automaton/corpus.txt), CPU time per proposition bucket")
    parser.add_argument("--corpus-repeats", type=int, default=3)
    parser.add_argument("--compare-big", action="store_true",
                        help="also compare the depth-6 U/R trees s0, s1 (MONA: out of memory, 13 s)")
    args = parser.parse_args(argv)
    if args.corpus:
        if not reference.available():
            print("comparison: 'mona' (Debian package mona) and 'ltlf2dfa' (PyPI) are not both "
                  "installed (see docs/automaton.md)")
            return 1
        _corpus(args.corpus, min(args.timeout_s, 30.0), args.corpus_repeats)
        return 0

    print("formula                      states  median translate [ms]  target")
    for name, formula in PAPER.items():
        seconds, dfa = time_translate(formula, args.repeats)
        print(f"{name:<28} {dfa.num_states:>6}  {seconds * 1e3:>21.3f}  < 5 ms")

    rng = random.Random(2026)
    randoms = [random_formula(rng, PROPS8, 6) for _ in range(args.random_formulas)]
    _family("random, 8 props, depth 6 (target < 1 s)", randoms, args.timeout_s)
    trees_ur = [complete_tree(random.Random(seed), PROPS8, 6, ("U", "R"))
                for seed in range(args.trees)]
    _family("complete binary trees, depth 6, 32 leaves over 8 props, U/R", trees_ur,
            args.timeout_s)
    trees_mixed = [complete_tree(random.Random(seed), PROPS8, 6, ("&", "|", "U", "R"))
                   for seed in range(args.trees)]
    _family("complete binary trees, depth 6, 32 leaves over 8 props, & | U R", trees_mixed,
            args.timeout_s)

    print()
    dfa = translate(PAPER["eq17"])
    per_call = time_step_mask(dfa, args.step_calls)
    print(f"step_mask (eq17, {args.step_calls} calls): {per_call * 1e9:.1f} ns/call  (< 500 ns)")
    # A 32-state, 8-proposition automaton (complete U/R tree, seed 2), built directly
    # so that the number does not depend on --trees.
    dfa8 = translate(complete_tree(random.Random(2), PROPS8, 6, ("U", "R")))
    per_call = time_step_mask(dfa8, args.step_calls)
    print(f"step_mask (8 props, {dfa8.num_states} states): {per_call * 1e9:.1f} ns/call")

    if args.no_compare:
        return 0
    if not reference.available():
        print("\ncomparison: 'mona' (Debian package mona) and 'ltlf2dfa' (PyPI) are not both "
              "installed; no side-by-side numbers (see docs/automaton.md)")
        return 0
    cases = list(PAPER.items())
    cases += [(f"random d6 #{k}", f) for k, f in enumerate(randoms[:10])]
    cases += [(f"tree U/R d{d} s1", complete_tree(random.Random(1), PROPS8, d, ("U", "R")))
              for d in (4, 5)]
    cases += [(f"tree U/R d6 s{s}", complete_tree(random.Random(s), PROPS8, 6, ("U", "R")))
              for s in ((0, 2, 3, 1) if args.compare_big else (2, 3))]
    cases += [(f"tree &|UR d6 s{s}",
               complete_tree(random.Random(s), PROPS8, 6, ("&", "|", "U", "R"))) for s in (0, 1)]
    _side_by_side(cases, repeats=3)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
