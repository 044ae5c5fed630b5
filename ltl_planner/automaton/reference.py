"""MONA / ltlf2dfa as a reference translator for the benchmark (not a dependency).

ltlf2dfa (PyPI) encodes an LTLf formula in MONA's monadic second-order logic
over finite strings, and MONA (Debian package ``mona``) builds the minimal DFA.
This module feeds them *our* negation normal form, written in ltlf2dfa's
syntax, so that both tools translate exactly the same formula:

* our weak ``X f`` is ltlf2dfa's ``WX f``; our strong ``X[!] f`` is its ``X f``
  (ltlf2dfa reads plain ``X`` as strong next, Spot's LTLf reading as weak);
* propositions are renamed ``p0, p1, ...`` after their bit in ``dfa.propositions``
  (ltlf2dfa only accepts ``[a-z][a-z0-9_]*`` names; MONA upper-cases them).

MONA's DFA has an extra initial state 0 whose every transition enters state 1:
a word w is accepted iff reading w from state 1 ends in an accepting state.
State 1 also decides the empty word, which ltlf2dfa's encoding may accept
(``G a`` holds vacuously on it) while our automaton never does; so MONA's count
minus one equals ours, or ours minus one where separating the empty word
costs us a state.  :func:`compare` checks language equality on all non-empty
words exactly (product exploration) and on random traces.
"""

import importlib.util
import os
import random
import re
import resource
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass

import numpy as np

from ltl_planner.automaton.exceptions import ReferenceToolError
from ltl_planner.automaton.formula import (
    AND,
    FALSE,
    LITERAL,
    NEXT_STRONG,
    NEXT_WEAK,
    OR,
    RELEASE,
    TRUE,
    UNTIL,
    FormulaBuilder,
)
from ltl_planner.automaton.normal_form import reachable_nodes, to_nnf
from ltl_planner.automaton.parser import parse

_INSTALL = ("install them as benchmark extras: 'apt-get install -y mona' and "
            "'.venv/bin/pip install ltlf2dfa==2.0.0'")


def available() -> bool:
    """Whether both ``mona`` (on PATH) and the ``ltlf2dfa`` package are installed."""
    return shutil.which("mona") is not None and importlib.util.find_spec("ltlf2dfa") is not None


def to_ltlf2dfa_text(formula: str, propositions: tuple) -> str:
    """Our formula's negation normal form in ltlf2dfa's syntax (names ``p<bit>``)."""
    builder = FormulaBuilder()
    nnf = to_nnf(parse(formula, builder), builder)
    bit = {name: i for i, name in enumerate(propositions)}
    text = {}
    # Topological order, so each node's children are already written.
    for node in reachable_nodes(nnf):
        kind = node.kind
        args = [text[a.id] for a in node.args]
        if kind == TRUE:
            value = "true"
        elif kind == FALSE:
            value = "false"
        elif kind == LITERAL:
            value = ("" if node.positive else "!") + f"p{bit[node.name]}"
        elif kind == AND:
            value = "(" + " & ".join(args) + ")"
        elif kind == OR:
            value = "(" + " | ".join(args) + ")"
        elif kind == NEXT_WEAK:
            value = f"(WX {args[0]})"
        elif kind == NEXT_STRONG:
            value = f"(X {args[0]})"
        elif kind == UNTIL:
            value = f"({args[0]} U {args[1]})"
        elif kind == RELEASE:
            value = f"({args[0]} R {args[1]})"
        else:
            raise ValueError(f"to_ltlf2dfa_text: node kind {kind!r} is not in NNF")
        text[node.id] = value
    return text[nnf.id]


DENSE_BITS = 12
"""Up to this many propositions MonaDfa also holds a dense table (as our Dfa does)."""


@dataclass(frozen=True)
class MonaDfa:
    """MONA's DFA over our letters (bitmasks over our propositions).

    Attributes:
        num_states: MONA's state count, its extra initial state 0 included.
        table: ``table[q][mask]`` successor (int64 array, num_states x 2^|AP|), or
            None above DENSE_BITS propositions.
        accepting: ``accepting[q]``.
        mona_seconds: wall time of the ``mona`` run alone [s].
        ltlf2dfa_seconds: ltlf2dfa's parse + MONA encoding + ``mona`` run [s].
        cubes: ``cubes[q]``: MONA's transitions of q as ``(value, care, target)``
            (letter m takes it iff ``m & care == value``).
        mona_cpu_seconds: CPU time (user + system) of the ``mona`` process [s].
    """

    num_states: int
    table: np.ndarray
    accepting: tuple
    mona_seconds: float
    ltlf2dfa_seconds: float
    cubes: tuple = ()
    mona_cpu_seconds: float = 0.0

    def step(self, q: int, mask: int) -> int:
        """MONA's successor of q for the letter ``mask``."""
        if self.table is not None:
            return int(self.table[q, mask])
        for value, care, target in self.cubes[q]:
            if mask & care == value:
                return target
        raise ReferenceToolError("mona", f"state {q} has no transition for letter {mask}",
                                 "check the free-variable line of its output")

    def accepts(self, masks) -> bool:
        """Whether the word (a sequence of letter masks) is accepted, read from state 1."""
        q = 1
        for m in masks:
            q = self.step(q, m)
        return self.accepting[q]


def _parse_mona_output(output: str, num_props: int) -> tuple:
    states = re.search(r"Automaton has (\d+) states", output)
    accepting_line = re.search(r"Accepting states:([^\n]*)", output)
    if states is None or accepting_line is None:
        raise ReferenceToolError("mona", f"no automaton in its output {output[-300:]!r}",
                                 "run mona by hand on the program to see why")
    num_states = int(states.group(1))
    free = re.search(r"DFA for formula with free variables:([^\n]*)", output)
    names = free.group(1).split() if free else []
    bits = [int(name[1:]) for name in names]  # "P3" -> bit 3
    cubes = [[] for _ in range(num_states)]
    for src, guard, dst in re.findall(r"State (\d+): ([01X]*) -> state (\d+)", output):
        value = care = 0
        for bit, ch in zip(bits, guard):
            if ch != "X":
                care |= 1 << bit
                value |= (ch == "1") << bit
        cubes[int(src)].append((value, care, int(dst)))
    table = None
    if num_props <= DENSE_BITS:
        masks = np.arange(1 << num_props)
        table = np.full((num_states, 1 << num_props), -1, dtype=np.int64)
        for q, state_cubes in enumerate(cubes):
            for value, care, target in state_cubes:
                table[q, (masks & care) == value] = target
        if (table < 0).any():
            raise ReferenceToolError("mona", "its transitions do not cover every letter",
                                     "check the free-variable line of its output")
    accepting = [False] * num_states
    for q in accepting_line.group(1).split():
        accepting[int(q)] = True
    return num_states, table, tuple(accepting), tuple(tuple(c) for c in cubes)


MONA_MEMORY_LIMIT_BYTES = 4 << 30
"""Address-space cap for the ``mona`` process: on a complete depth-6 U/R tree it grew
to 23 GB and was killed by the kernel's OOM killer, taking memory from everything
else on the machine; capped, it fails alone and cleanly."""


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MONA_MEMORY_LIMIT_BYTES, MONA_MEMORY_LIMIT_BYTES))


def mona_translate(formula: str, propositions: tuple, timeout_s: float = 300.0) -> MonaDfa:
    """Translate with ltlf2dfa + MONA; raise ReferenceToolError if they fail or are absent.

    ``mona`` runs with at most ``timeout_s`` seconds and MONA_MEMORY_LIMIT_BYTES.
    """
    if not available():
        raise ReferenceToolError("mona/ltlf2dfa", "not installed", _INSTALL)
    from ltlf2dfa.base import MonaProgram  # noqa: PLC0415 (optional: a benchmark extra, not a dependency)
    from ltlf2dfa.parser.ltlf import LTLfParser  # noqa: PLC0415 (optional: a benchmark extra)

    text = to_ltlf2dfa_text(formula, propositions)
    start = time.perf_counter()
    program = MonaProgram(LTLfParser()(text)).mona_program()
    encode_s = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "formula.mona")
        with open(path, "w", encoding="utf-8") as file:
            file.write(program)
        start = time.perf_counter()
        children_before = resource.getrusage(resource.RUSAGE_CHILDREN)
        try:
            # Same flags as ltlf2dfa's own invocation.  The cap through prlimit(1)
            # where it exists: a preexec_fn forces a full fork of this large
            # process, whose teardown would be charged to MONA's CPU time.
            command = ["mona", "-q", "-u", "-w", path]
            prlimit = shutil.which("prlimit")
            if prlimit is not None:
                run = subprocess.run([prlimit, f"--as={MONA_MEMORY_LIMIT_BYTES}", *command],
                                     capture_output=True, text=True, timeout=timeout_s,
                                     check=False)
            else:
                run = subprocess.run(command, capture_output=True, text=True,
                                     timeout=timeout_s, check=False, preexec_fn=_limit_memory)
        except subprocess.TimeoutExpired as error:
            raise ReferenceToolError("mona", f"no answer within {timeout_s} s",
                                     "give a larger timeout_s") from error
        mona_s = time.perf_counter() - start
        children_after = resource.getrusage(resource.RUSAGE_CHILDREN)
    mona_cpu_s = (children_after.ru_utime - children_before.ru_utime
                  + children_after.ru_stime - children_before.ru_stime)
    if run.returncode != 0:
        raise ReferenceToolError(
            "mona",
            f"exit status {run.returncode} after {mona_s:.1f} s "
            f"(output {(run.stderr + run.stdout).strip()[-200:]!r})",
            f"it is capped at {MONA_MEMORY_LIMIT_BYTES >> 30} GiB of address space; "
            "a failed allocation there means the formula needs more",
        )
    num_states, table, accepting, cubes = _parse_mona_output(run.stdout, len(propositions))
    return MonaDfa(num_states, table, accepting, mona_s, encode_s + mona_s, cubes, mona_cpu_s)


@dataclass(frozen=True)
class Comparison:
    """Our DFA against MONA's on one formula.

    Attributes:
        equivalent: same language on every non-empty word (exact product check).
        mona_accepts_empty: whether MONA's state 1 accepts the empty word.
        traces: number of random traces compared; agree: how many gave the same verdict.
    """

    equivalent: bool
    mona_accepts_empty: bool
    traces: int
    agree: int


def compare(dfa, mona: MonaDfa, traces: int = 1000, seed: int = 0) -> Comparison:
    """Exact language comparison on non-empty words, plus agreement on random traces.

    The product of the two automata is explored symbolically: for each of MONA's
    guard cubes, the leaves of our state's diagram that the cube's letters reach,
    so it needs no 2^|AP| letter scan.
    """
    tr = dfa.transitions

    def our_targets(q: int, value: int, care: int) -> set:
        # Leaves of q's diagram reachable by letters of the cube (value, care): a
        # walk of the diagram, both branches where the cube leaves the bit free.
        found = set()
        seen = set()
        stack = [tr.roots[q]]
        while stack:
            ref = stack.pop()
            if ref < 0:
                found.add(~ref)
                continue
            if ref in seen:
                continue
            seen.add(ref)
            bit = 1 << tr.node_var[ref]
            if care & bit:
                stack.append(tr.node_high[ref] if value & bit else tr.node_low[ref])
            else:
                stack.append(tr.node_low[ref])
                stack.append(tr.node_high[ref])
        return found

    def successor_pairs(q: int, r: int) -> set:
        return {(t, u) for v2, c2, u in mona.cubes[r] for t in our_targets(q, v2, c2)}

    # Pairs reached by at least one letter: both must agree on acceptance.
    frontier = sorted(successor_pairs(dfa.initial, 1))
    seen = set(frontier)
    equivalent = True
    while frontier and equivalent:
        nxt = []
        for q, r in frontier:
            if dfa.is_accepting(q) != mona.accepting[r]:
                equivalent = False
                break
            for pair in successor_pairs(q, r):
                if pair not in seen:
                    seen.add(pair)
                    nxt.append(pair)
        frontier = nxt
    rng = random.Random(seed)
    letters = 1 << len(dfa.propositions)
    agree = 0
    for _ in range(traces):
        word = [rng.randrange(letters) for _ in range(rng.randint(1, 10))]
        q = dfa.initial
        for m in word:
            q = dfa.step_mask(q, m)
        agree += dfa.is_accepting(q) == mona.accepts(word)
    return Comparison(equivalent, mona.accepting[1], traces, agree)
