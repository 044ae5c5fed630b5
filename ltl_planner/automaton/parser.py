"""Iterative operator-precedence parser for Spot's LTL syntax.

Precedence, lowest first, as in Spot's ``parsetl.yy``:

====================  =============  ==============
operators             associativity  example
====================  =============  ==============
``->  <->``           right          ``a -> b -> c = a -> (b -> c)``
``|``                 left
``xor``               left
``&``                 left           ``a | b & c = a | (b & c)``
``U  R  W  M``        right          ``a U b U c = a U (b U c)``
``! X X[!] F G``      prefix         ``F a U b = (F a) U b``
====================  =============  ==============

The parser keeps explicit operand/operator stacks instead of recursing, so
10,000 nested parentheses parse fine; the limits are
:data:`MAX_FORMULA_LENGTH` characters (checked first, so a megabyte of input is
rejected in constant time, as a TranslationLimitError) and
:data:`MAX_NESTING_DEPTH` nested operators.  Chains of ``&`` (or of ``|``) are
collected and built as one n-ary node: folding them pairwise would copy the
operand list once per operator, quadratic in the chain's length (a generated
task can conjoin tens of thousands of clauses).
"""

from ltl_planner.automaton.deadline import Deadline
from ltl_planner.automaton.exceptions import LtlSyntaxError, TranslationLimitError
from ltl_planner.automaton.formula import FormulaBuilder, Node
from ltl_planner.automaton.lexer import (
    T_AP,
    T_BINARY,
    T_END,
    T_FALSE,
    T_LPAREN,
    T_RPAREN,
    T_TRUE,
    T_UNARY,
    iter_tokens,
)

MAX_FORMULA_LENGTH = 10_000_000
"""Longest accepted formula, in characters: robot tasks are a few dozen, generated
ones (Lydia's Nim games) reach a few hundred thousand; parsing costs about 1 s
per million characters, within the translation's time bound."""

MAX_NESTING_DEPTH = 1000
"""Deepest operator nesting accepted, counted on the simplified formula
(parentheses and flattened ``a & b & c`` chains do not count; ``!!a = a``,
``F F a = F a`` and ``G G a = G a`` are folded first).  Bounds the work of the
translation, whose cost grows with the temporal nesting."""

# Binary operator -> (precedence, right associative).
_BINARY = {
    "->": (1, True),
    "<->": (1, True),
    "|": (2, False),
    "xor": (3, False),
    "&": (4, False),
    "U": (5, True),
    "R": (5, True),
    "W": (5, True),
    "M": (5, True),
}

_OPEN = "("  # operator-stack marker of an open parenthesis
_CHAINED = ("&", "|")


class _Chain:
    """Operands of a chain of one associative operator, built into a node when used."""

    __slots__ = ("op", "operands", "entry")

    def __init__(self, op: str, operands: list, entry: tuple):
        self.op = op
        self.operands = operands
        self.entry = entry  # the first operator's stack entry, for the depth error


def _apply_binary(builder: FormulaBuilder, op: str, a: Node, b: Node) -> Node:
    if op == "&":
        return builder.and_(a, b)
    if op == "|":
        return builder.or_(a, b)
    if op == "xor":
        return builder.xor(a, b)
    if op == "->":
        return builder.implies(a, b)
    if op == "<->":
        return builder.equiv(a, b)
    if op == "U":
        return builder.until(a, b)
    if op == "R":
        return builder.release(a, b)
    if op == "W":
        return builder.weak_until(a, b)
    return builder.strong_release(a, b)  # "M"


def _apply_unary(builder: FormulaBuilder, op: str, a: Node) -> Node:
    if op == "!":
        return builder.not_(a)
    if op == "X":
        return builder.next_weak(a)
    if op == "X[!]":
        return builder.next_strong(a)
    if op == "F":
        return builder.eventually(a)
    return builder.always(a)  # "G"


def _describe(token) -> str:
    if token.kind == T_END:
        return "end of formula"
    if token.kind == T_AP:
        return f"proposition '{token.text}'"
    return f"'{token.text}'"


def _capital_hint(formula: str, token) -> str:
    """Hint for a capitalised name such as ``Red``, which lexes as ``R`` then ``ed``."""
    end = token.column - 1 + len(token.text)
    if len(token.text) == 1 and token.text.isupper() and end < len(formula) \
            and formula[end].isalnum():
        word = token.text
        while end < len(formula) and (formula[end].isalnum() or formula[end] == "_"):
            word += formula[end]
            end += 1
        return (
            f"'{word}' reads as the operator '{token.text}' followed by '{word[1:]}'; "
            f"write propositions in lower case ({word.lower()}) or in double quotes "
            f'("{word}")'
        )
    return ""


def parse(formula: str, builder: FormulaBuilder, deadline: Deadline | None = None) -> Node:
    """Parse ``formula`` (Spot syntax) into a node of ``builder``.

    Raises:
        LtlSyntaxError: with the 1-based column of the offending character.
        TranslationLimitError: the text is longer than MAX_FORMULA_LENGTH, or
            ``deadline`` passed while parsing.
    """
    if not isinstance(formula, str):
        raise LtlSyntaxError(
            f"formula must be a str, got {type(formula).__name__}", repr(formula), 1
        )
    if len(formula) > MAX_FORMULA_LENGTH:
        raise TranslationLimitError(
            formula,
            "characters",
            len(formula),
            MAX_FORMULA_LENGTH,
            "the text is valid or not, it is too long to read; split the task into "
            "several formulas",
        )
    tokens = iter_tokens(formula, deadline)
    values: list = []
    # Entries: (_OPEN, column) | ("u" or "b", op, column, text as written).
    ops: list = []
    expect_operand = True

    def check_depth(node: Node, entry: tuple) -> Node:
        if node.depth > MAX_NESTING_DEPTH:
            raise LtlSyntaxError(
                f"operators nest deeper than the limit of {MAX_NESTING_DEPTH}",
                formula,
                entry[2],
                "robot tasks nest a few operators; simplify the formula",
            )
        return node

    def built(value) -> Node:
        if isinstance(value, _Chain):
            apply = builder.and_ if value.op == "&" else builder.or_
            return check_depth(apply(*value.operands), value.entry)
        return value

    def reduce_unaries() -> None:
        while ops and ops[-1][0] == "u":
            entry = ops.pop()
            values.append(check_depth(_apply_unary(builder, entry[1], built(values.pop())),
                                      entry))

    def reduce_binary() -> None:
        entry = ops.pop()
        b = values.pop()
        a = values.pop()
        op = entry[1]
        if op in _CHAINED:
            # (a & b) & c, a & (b & c): one operand list, whatever the grouping.
            operands = a.operands if isinstance(a, _Chain) and a.op == op else [built(a)]
            if isinstance(b, _Chain) and b.op == op:
                operands.extend(b.operands)
            else:
                operands.append(built(b))
            values.append(a if operands is getattr(a, "operands", None)
                          else _Chain(op, operands, entry))
            return
        values.append(check_depth(_apply_binary(builder, op, built(a), built(b)), entry))

    for token in tokens:
        kind = token.kind
        if expect_operand:
            if kind == T_UNARY:
                ops.append(("u", token.value, token.column, token.text))
            elif kind == T_LPAREN:
                ops.append((_OPEN, token.column))
            elif kind in (T_AP, T_TRUE, T_FALSE):
                if kind == T_AP:
                    values.append(builder.ap(token.value))
                elif kind == T_TRUE:
                    values.append(builder.true)
                else:
                    values.append(builder.false)
                reduce_unaries()
                expect_operand = False
            elif kind == T_END and not values and not ops:
                raise LtlSyntaxError("empty formula", formula, token.column)
            else:
                after = ""
                if ops and ops[-1][0] != _OPEN:
                    after = f" after '{ops[-1][3]}' at column {ops[-1][2]}"
                elif ops:
                    after = f" after '(' at column {ops[-1][1]}"
                raise LtlSyntaxError(
                    f"expected a proposition, constant, unary operator or '('{after}, "
                    f"found {_describe(token)}",
                    formula,
                    token.column,
                    _capital_hint(formula, token),
                )
        else:
            if kind == T_BINARY:
                prec, right = _BINARY[token.value]
                while ops and ops[-1][0] == "b":
                    top_prec = _BINARY[ops[-1][1]][0]
                    if top_prec > prec or (top_prec == prec and not right):
                        reduce_binary()
                    else:
                        break
                ops.append(("b", token.value, token.column, token.text))
                expect_operand = True
            elif kind == T_RPAREN:
                while ops and ops[-1][0] == "b":
                    reduce_binary()
                if not ops:
                    raise LtlSyntaxError("unmatched ')'", formula, token.column)
                ops.pop()  # the matching "("
                reduce_unaries()
            elif kind == T_END:
                while ops and ops[-1][0] == "b":
                    reduce_binary()
                if ops:
                    raise LtlSyntaxError(
                        "expected ')'",
                        formula,
                        token.column,
                        f"the '(' at column {ops[-1][1]} is not closed",
                    )
            else:
                raise LtlSyntaxError(
                    f"expected a binary operator or ')', found {_describe(token)}",
                    formula,
                    token.column,
                    _capital_hint(formula, token)
                    or "operands must be joined by an operator such as '&', '|', 'U' or '->'",
                )
    return built(values[0])
