"""CLI: ``python -m ltl_planner.automaton "FORMULA" [--dot | --hoa | --png FILE]``.

Prints the automaton (states, accepting/sink/level, symbolic edges), or its
Graphviz / HOA text, or renders a PNG with Graphviz's ``dot``.

Exit status: 0 on success; 2 on a bad formula or a size limit (one error
message on stderr, no traceback); 1 when the formula is unsatisfiable (the
automaton is still printed) or when ``--png`` cannot find ``dot``.
"""

import argparse
import shutil
import subprocess
import sys

from ltl_planner.automaton.exceptions import LtlSyntaxError, TranslationLimitError
from ltl_planner.automaton.translate import translate

EXIT_UNSATISFIABLE = 1
EXIT_MISSING_TOOL = 1
EXIT_BAD_INPUT = 2


def _build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m ltl_planner.automaton",
        description="Translate an LTL formula (Spot syntax, finite-trace semantics) "
        "into its minimal DFA with level sets.",
    )
    parser.add_argument("formula", help='LTL formula, e.g. "F red & F G yellow & G !green"')
    output = parser.add_mutually_exclusive_group()
    output.add_argument("--dot", action="store_true", help="print Graphviz text")
    output.add_argument("--hoa", action="store_true", help="print HOA v1 text")
    output.add_argument("--png", metavar="FILE", help="render a PNG with Graphviz 'dot'")
    return parser


def main(argv=None) -> int:
    """Entry point of the ``ltl_automaton`` console script; returns the exit status."""
    args = _build_parser().parse_args(argv)
    try:
        dfa = translate(args.formula)
    except (LtlSyntaxError, TranslationLimitError) as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.png:
        dot = shutil.which("dot")
        if dot is None:
            print(
                "error: --png needs Graphviz's 'dot' program, which is not on PATH; "
                "install it (apt-get install graphviz) or use --dot and render elsewhere",
                file=sys.stderr,
            )
            return EXIT_MISSING_TOOL
        completed = subprocess.run(
            [dot, "-Tpng", "-o", args.png], input=dfa.to_dot(), text=True,
            capture_output=True, check=False,
        )
        if completed.returncode != 0:
            print(f"error: dot failed (exit {completed.returncode}): {completed.stderr.strip()}",
                  file=sys.stderr)
            return EXIT_MISSING_TOOL
        print(f"wrote {args.png} ({dfa.num_states} states)")
    elif args.dot:
        sys.stdout.write(dfa.to_dot())
    elif args.hoa:
        sys.stdout.write(dfa.to_hoa())
    else:
        sys.stdout.write(dfa.to_text())
    if dfa.is_unsatisfiable:
        print(
            f"error: formula {args.formula!r} is unsatisfiable on finite traces "
            "(the initial state is a sink); no plan can satisfy it",
            file=sys.stderr,
        )
        return EXIT_UNSATISFIABLE
    return 0


if __name__ == "__main__":
    sys.exit(main())
