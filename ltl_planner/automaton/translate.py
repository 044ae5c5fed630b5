"""LTLf formula -> minimal complete DFA (the automaton A_phi of paper Sec. II-C)."""

from ltl_planner.automaton.deadline import Deadline
from ltl_planner.automaton.dfa import Dfa
from ltl_planner.automaton.exceptions import TranslationLimitError
from ltl_planner.automaton.formula import AP, FormulaBuilder
from ltl_planner.automaton.minimize import minimize
from ltl_planner.automaton.normal_form import to_nnf
from ltl_planner.automaton.parser import parse
from ltl_planner.automaton.progression import Progression

MAX_PROPOSITIONS = 12
"""Most atomic propositions in one formula (the table has 2^|AP| columns)."""

MAX_EXPLORED_STATES = 20_000
"""Most automaton states explored before minimisation."""


DEFAULT_TIMEOUT_S = 10.0
"""Default bound on the translation time, in seconds."""


def translate(formula: str, timeout_s: float = DEFAULT_TIMEOUT_S) -> Dfa:
    """Translate an LTL formula (Spot syntax, finite-trace semantics) into its minimal DFA.

    This plays the role of Spot in paper Sec. II-C (Fig. 2 shows the result for
    eq. 5).  The trace is read from its first letter l(c(0)); the empty trace is
    not a model, so the initial state is never accepting.

    Args:
        formula: LTL text in Spot syntax (docs/automaton.md).
        timeout_s: give up (TranslationLimitError) after this many seconds.

    Raises:
        LtlSyntaxError: the text is not a valid formula (carries ``column``), is
            longer than MAX_FORMULA_LENGTH or nests deeper than MAX_NESTING_DEPTH.
        TranslationLimitError: more than MAX_PROPOSITIONS propositions, the
            automaton exceeds MAX_EXPLORED_STATES states, or timeout_s elapsed.

    An unsatisfiable formula is not an error here: the result has
    ``is_unsatisfiable`` set (call ``require_satisfiable()`` to raise instead).
    """
    deadline = Deadline.starting_now(formula, timeout_s)
    builder = FormulaBuilder()
    root = parse(formula, builder, deadline)
    # Every proposition written in the formula gets a bit, even one that
    # simplification removed (as in "a | true"), so masks match the text.
    propositions = tuple(sorted({n.name for n in builder.nodes if n.kind == AP}))
    if len(propositions) > MAX_PROPOSITIONS:
        raise TranslationLimitError(
            formula,
            "atomic propositions",
            len(propositions),
            MAX_PROPOSITIONS,
            "merge propositions (e.g. one 'obs' for all obstacles) or split the task",
        )
    nnf = to_nnf(root, builder, deadline)
    prog = Progression(nnf, propositions, deadline)
    states = [prog.initial]
    index = {prog.initial: 0}
    rows = []
    accepting = []
    sid = 0
    while sid < len(states):
        state = states[sid]
        sid += 1
        deadline.check("exploration")
        accepting.append(prog.accepting(state))
        row = []
        for successor in prog.successors(state):
            t = index.get(successor)
            if t is None:
                t = len(states)
                if t >= MAX_EXPLORED_STATES:
                    raise TranslationLimitError(
                        formula,
                        "automaton states",
                        t + 1,
                        MAX_EXPLORED_STATES,
                        "simplify the task or split it into several goals",
                    )
                index[successor] = t
                states.append(successor)
            row.append(t)
        rows.append(row)
    table, final, initial = minimize(rows, accepting, 0, deadline)
    return Dfa(formula, propositions, table, final, initial)
