"""Exceptions of ltl_planner.automaton (LTL parsing and translation to a DFA).

All derive from :class:`AutomatonError`, itself an
:class:`ltl_planner.exceptions.LtlPlannerError`, so a caller can catch the whole
family at once.  Every exception carries the offending data as attributes.
"""

from ltl_planner.exceptions import LtlPlannerError

# Longest excerpt of the formula shown above the caret; longer formulas are
# cut around the offending column so that a 1 MB input still gives a readable
# one-screen message.
_EXCERPT_CHARS = 72


class AutomatonError(LtlPlannerError):
    """Base class of the errors raised while parsing or translating an LTL task."""


def _excerpt_with_caret(formula: str, column: int) -> str:
    """Return two lines: (part of) the formula and a caret under ``column`` (1-based)."""
    index = max(0, min(column - 1, len(formula)))
    start = 0
    prefix = ""
    suffix = ""
    if len(formula) > _EXCERPT_CHARS:
        start = max(0, index - _EXCERPT_CHARS // 2)
        end = min(len(formula), start + _EXCERPT_CHARS)
        start = max(0, end - _EXCERPT_CHARS)
        prefix = "..." if start > 0 else ""
        suffix = "..." if end < len(formula) else ""
        shown = formula[start:end]
    else:
        shown = formula
    # Tabs and newlines would shift the caret; show them as spaces.
    shown = "".join(" " if ch in "\t\r\n" else ch for ch in shown)
    caret_offset = len(prefix) + (index - start)
    return f"    {prefix}{shown}{suffix}\n    {' ' * caret_offset}^"


class LtlSyntaxError(AutomatonError):
    """The formula text is not valid (Spot-syntax) LTL.

    Attributes:
        formula: the full text that was parsed.
        column: 1-based column (in characters) of the offending character;
            ``len(formula) + 1`` means "at the end of the formula".
        reason: the message without the location, e.g. ``"expected ')'"``.
    """

    def __init__(self, reason: str, formula: str, column: int, hint: str = ""):
        self.reason = reason
        self.formula = formula
        self.column = column
        self.hint = hint
        message = f"{reason} at column {column}\n{_excerpt_with_caret(formula, column)}"
        if hint:
            message += f"\n{hint}"
        super().__init__(message)


class TranslationLimitError(AutomatonError):
    """The formula is syntactically valid but exceeds a documented size limit.

    Attributes:
        formula: the formula text.
        quantity: what was too large (``"propositions"``, ``"states"``, ...).
        value: the measured value.
        limit: the documented limit.
    """

    def __init__(self, formula: str, quantity: str, value: int, limit: int, fix: str):
        self.formula = formula
        self.quantity = quantity
        self.value = value
        self.limit = limit
        short = formula if len(formula) <= _EXCERPT_CHARS else formula[:_EXCERPT_CHARS] + "..."
        super().__init__(
            f"formula {short!r} needs {value} {quantity} or more, above the limit of {limit}; {fix}"
        )


class UnsatisfiableFormulaError(AutomatonError):
    """No finite non-empty trace satisfies the formula (the initial state is a sink).

    Raised by :meth:`Dfa.require_satisfiable`; :func:`translate` itself returns the
    automaton and sets ``dfa.is_unsatisfiable`` instead.

    Attributes:
        formula: the formula text.
    """

    def __init__(self, formula: str):
        self.formula = formula
        super().__init__(
            f"formula {formula!r} is unsatisfiable on finite traces: the initial automaton "
            "state is a sink, so no plan can ever satisfy it; check the task for "
            "contradictory requirements (e.g. 'F a & G !a')"
        )


class AutomatonUsageError(AutomatonError):
    """A :class:`Dfa` method was called with an argument outside its domain.

    Attributes:
        value: the offending argument.
    """

    def __init__(self, value, message: str):
        self.value = value
        super().__init__(message)


class ReferenceToolError(AutomatonError):
    """An external reference translator (MONA / ltlf2dfa, benchmark only) failed.

    Attributes:
        tool: the tool's name (``"mona"`` or ``"ltlf2dfa"``).
        detail: what went wrong, with an excerpt of the tool's output.
    """

    def __init__(self, tool: str, detail: str, fix: str):
        self.tool = tool
        self.detail = detail
        super().__init__(f"reference tool {tool} failed: {detail}; {fix}")
