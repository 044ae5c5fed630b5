"""Tokenizer for Spot's LTL syntax (the subset listed in docs/automaton.md).

Atomic propositions are ``[a-z_][a-z0-9_]*`` or any double-quoted text; the
upper-case operator letters are single-letter tokens, so ``GFa`` reads as
``G F a`` and ``aUb`` as ``a U b``, as in Spot.  ``/* ... */`` is a comment
(nested comments nest, as in Spot's scanner) and reads as white space.
"""

import re
from dataclasses import dataclass

from ltl_planner.automaton.deadline import CHECK_STRIDE, Deadline
from ltl_planner.automaton.exceptions import LtlSyntaxError

# Token kinds.
T_AP = "proposition"
T_TRUE = "true"
T_FALSE = "false"
T_LPAREN = "'('"
T_RPAREN = "')'"
T_UNARY = "unary operator"
T_BINARY = "binary operator"
T_END = "end of formula"

# Unary operator names (token.value): "!", "X", "X[!]", "F", "G".
# Binary operator names: "&", "|", "xor", "->", "<->", "U", "R", "W", "M".

# Multi-character symbols, longest first so that "<->" wins over "<>".
_SYMBOLS = (
    ("X[!]", T_UNARY, "X[!]"),
    ("<->", T_BINARY, "<->"),
    ("<=>", T_BINARY, "<->"),
    ("&&", T_BINARY, "&"),
    ("/\\", T_BINARY, "&"),
    ("||", T_BINARY, "|"),
    ("\\/", T_BINARY, "|"),
    ("->", T_BINARY, "->"),
    ("=>", T_BINARY, "->"),
    ("[]", T_UNARY, "G"),
    ("<>", T_UNARY, "F"),
    ("!", T_UNARY, "!"),
    ("~", T_UNARY, "!"),
    ("\u00ac", T_UNARY, "!"),  # ¬
    ("&", T_BINARY, "&"),
    ("\u2227", T_BINARY, "&"),  # ∧
    ("|", T_BINARY, "|"),
    ("\u2228", T_BINARY, "|"),  # ∨
    ("^", T_BINARY, "xor"),
    ("\u2192", T_BINARY, "->"),  # →
    ("\u2194", T_BINARY, "<->"),  # ↔
    ("\u25c7", T_UNARY, "F"),  # ◇
    ("\u25a1", T_UNARY, "G"),  # □
    ("\u25cb", T_UNARY, "X"),  # ○
    ("(", T_LPAREN, "("),
    (")", T_RPAREN, ")"),
    ("X", T_UNARY, "X"),
    ("F", T_UNARY, "F"),
    ("G", T_UNARY, "G"),
    ("U", T_BINARY, "U"),
    ("R", T_BINARY, "R"),
    ("V", T_BINARY, "R"),
    ("W", T_BINARY, "W"),
    ("M", T_BINARY, "M"),
)
_FIRST_CHARS = {s[0] for s, _, _ in _SYMBOLS}
_SYMBOL_OF = {s: (kind, value) for s, kind, value in _SYMBOLS}
# White space, then a name or an operator symbol (alternatives in _SYMBOLS order,
# longest first where one symbol is a prefix of another).
_FAST_TOKEN = re.compile(
    r"[ \t\r\n]*(?:([a-z_][a-z0-9_]*)|(" + "|".join(re.escape(s) for s, _, _ in _SYMBOLS) + "))"
)
_KEYWORDS = {"true": (T_TRUE, "true"), "false": (T_FALSE, "false"), "xor": (T_BINARY, "xor")}
_IDENT_START = set("abcdefghijklmnopqrstuvwxyz_")
_IDENT_CHARS = _IDENT_START | set("0123456789")
_DIGITS = set("0123456789")
_SPACES = set(" \t\r\n")

# Hints for characters that start an operator of another syntax.
_PARTIAL_HINTS = {
    "<": "did you mean '<>' (eventually), '<->' or '<=>' (equivalence)?",
    "-": "did you mean '->' (implication)?",
    "=": "did you mean '=>' (implication) or '<=>' (equivalence)?",
    "/": "did you mean '/\\' (and) or a comment '/* ... */'?",
    "\\": "did you mean '\\/' (or)?",
    "[": "did you mean '[]' (always) or 'X[!]' (strong next)?",
}


@dataclass(frozen=True)
class Token:
    """One token; ``column`` is 1-based, in characters."""

    kind: str
    value: str
    column: int
    text: str  # the characters as written, for error messages


def _skip_comment(formula: str, start: int) -> int:
    """Index just past the comment opened by ``/*`` at ``start`` (comments nest)."""
    depth = 0
    i = start
    n = len(formula)
    while i < n:
        if formula.startswith("/*", i):
            depth += 1
            i += 2
        elif formula.startswith("*/", i):
            depth -= 1
            i += 2
            if depth == 0:
                return i
        else:
            # Jump to the next '/' or '*': comments can be long.
            slash = formula.find("/", i)
            star = formula.find("*", i)
            candidates = [j for j in (slash, star) if j >= 0]
            if not candidates:
                break
            nxt = min(candidates)
            i = nxt if nxt > i else i + 1
    raise LtlSyntaxError(
        "unterminated comment", formula, start + 1,
        "a comment '/*' needs a closing '*/' (comments nest: each '/*' needs its own)",
    )


def tokenize(formula: str, deadline: Deadline | None = None) -> list:
    """Split ``formula`` into tokens, ending with one ``T_END`` token (see iter_tokens)."""
    return list(iter_tokens(formula, deadline))


def iter_tokens(formula: str, deadline: Deadline | None = None):
    """Yield the tokens of ``formula``, ending with one ``T_END`` token.

    A generator, so that the parser holds its stacks and not a list of all
    the tokens of a multi-megabyte formula.  ``deadline``, if given, is
    checked every CHECK_STRIDE characters.

    Raises:
        LtlSyntaxError: on a character that starts no token, an unterminated
            or empty quoted proposition or comment, or a number other than 0 and 1.
    """
    i = 0
    n = len(formula)
    next_check = CHECK_STRIDE
    fast = _FAST_TOKEN.match
    while i < n:
        if deadline is not None and i >= next_check:
            deadline.check("parsing")
            next_check = i + CHECK_STRIDE
        # Fast path (one regex match) for the common tokens; the code below
        # handles the rest and every error.
        m = fast(formula, i)
        if m is not None:
            word, symbol = m.group(1, 2)
            column = m.start(1 if word else 2) + 1
            if word:
                kind, value = _KEYWORDS.get(word, (T_AP, word))
                yield Token(kind, value, column, word)
            else:
                kind, value = _SYMBOL_OF[symbol]
                yield Token(kind, value, column, symbol)
            i = m.end()
            continue
        ch = formula[i]
        if ch in _SPACES:
            i += 1
            continue
        column = i + 1
        if ch == "/" and formula.startswith("/*", i):
            i = _skip_comment(formula, i)
            continue
        if ch in _IDENT_START:
            j = i + 1
            while j < n and formula[j] in _IDENT_CHARS:
                j += 1
            word = formula[i:j]
            kind, value = _KEYWORDS.get(word, (T_AP, word))
            yield Token(kind, value, column, word)
            i = j
            continue
        if ch == '"':
            j = formula.find('"', i + 1)
            if j < 0:
                raise LtlSyntaxError(
                    "unterminated quoted proposition",
                    formula,
                    column,
                    'a double-quoted proposition needs a closing \'"\'',
                )
            name = formula[i + 1 : j]
            if not name:
                raise LtlSyntaxError("empty quoted proposition", formula, column)
            yield Token(T_AP, name, column, formula[i : j + 1])
            i = j + 1
            continue
        if ch in _DIGITS:
            j = i + 1
            while j < n and formula[j] in _DIGITS:
                j += 1
            number = formula[i:j]
            if number == "1":
                yield Token(T_TRUE, "true", column, number)
            elif number == "0":
                yield Token(T_FALSE, "false", column, number)
            else:
                raise LtlSyntaxError(
                    f"unexpected number '{number}'",
                    formula,
                    column,
                    "only 0 (false) and 1 (true) are constants; propositions start with a "
                    "lower-case letter or '_'",
                )
            i = j
            continue
        if ch in _FIRST_CHARS:
            for symbol, kind, value in _SYMBOLS:
                if formula.startswith(symbol, i):
                    yield Token(kind, value, column, symbol)
                    i += len(symbol)
                    break
            else:
                raise LtlSyntaxError(
                    f"unexpected character '{ch}'", formula, column, _PARTIAL_HINTS.get(ch, "")
                )
            continue
        hint = _PARTIAL_HINTS.get(ch, "")
        if not hint and ch.isalpha():
            hint = (
                "atomic propositions match [a-z_][a-z0-9_]* (write other names in double "
                'quotes, e.g. "Red"); the upper-case operators are X F G U R V W M'
            )
        raise LtlSyntaxError(f"unexpected character '{ch}'", formula, column, hint)
    yield Token(T_END, "", n + 1, "")
