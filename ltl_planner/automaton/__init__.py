"""LTL task -> minimal deterministic finite automaton with level sets (paper Sec. II-C, V).

    from ltl_planner.automaton import translate
    dfa = translate("F red & F G yellow & G !green")   # eq. 5
    q = dfa.step_mask(dfa.initial, mask)               # mask: bit i = dfa.propositions[i]

See docs/automaton.md for the syntax, the finite-trace semantics and the limits.
"""

from ltl_planner.automaton.bdd import MAX_BDD_NODES
from ltl_planner.automaton.dfa import MAX_TABLE_ENTRIES, MAX_TABLE_PROPOSITIONS, Dfa
from ltl_planner.automaton.exceptions import (
    AutomatonError,
    AutomatonUsageError,
    LtlSyntaxError,
    TranslationLimitError,
    UnsatisfiableFormulaError,
)
from ltl_planner.automaton.parser import MAX_FORMULA_LENGTH, MAX_NESTING_DEPTH
from ltl_planner.automaton.transitions import MAX_DIAGRAM_NODES
from ltl_planner.automaton.translate import (
    DEFAULT_TIMEOUT_S,
    MAX_EXPLORED_STATES,
    proposition_polarities,
    propositions_of,
    translate,
)

__all__ = [
    "AutomatonError",
    "AutomatonUsageError",
    "DEFAULT_TIMEOUT_S",
    "Dfa",
    "LtlSyntaxError",
    "MAX_BDD_NODES",
    "MAX_DIAGRAM_NODES",
    "MAX_EXPLORED_STATES",
    "MAX_FORMULA_LENGTH",
    "MAX_NESTING_DEPTH",
    "MAX_TABLE_ENTRIES",
    "MAX_TABLE_PROPOSITIONS",
    "TranslationLimitError",
    "UnsatisfiableFormulaError",
    "proposition_polarities",
    "propositions_of",
    "translate",
]
