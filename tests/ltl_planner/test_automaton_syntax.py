"""Parser: Spot syntax, aliases, precedence/associativity, and every error message."""

import time

import pytest

from ltl_planner.automaton import (
    MAX_FORMULA_LENGTH,
    MAX_NESTING_DEPTH,
    LtlSyntaxError,
    TranslationLimitError,
    translate,
)


def same_language(f: str, g: str) -> bool:
    """Minimal DFAs numbered breadth-first are equal iff the languages are."""
    a, b = translate(f), translate(g)
    return (a.propositions == b.propositions and a.table == b.table
            and a.accepting_states == b.accepting_states)


@pytest.mark.parametrize("alias, canonical", [
    ("~a", "!a"), ("\u00aca", "!a"),
    ("a && b", "a & b"), ("a /\\ b", "a & b"), ("a \u2227 b", "a & b"),
    ("a || b", "a | b"), ("a \\/ b", "a | b"), ("a \u2228 b", "a | b"),
    ("a => b", "a -> b"), ("a \u2192 b", "a -> b"),
    ("a <=> b", "a <-> b"), ("a \u2194 b", "a <-> b"),
    ("a ^ b", "a xor b"),
    ("[] a", "G a"), ("\u25a1 a", "G a"), ("<> a", "F a"), ("\u25c7 a", "F a"),
    ("\u25cb a", "X a"), ("a V b", "a R b"),
    ("1", "true"), ("0", "false"), ("TRUE_X", None),
])
def test_aliases_mean_the_same(alias, canonical):
    if canonical is None:
        with pytest.raises(LtlSyntaxError, match="unexpected character 'T'"):
            translate(alias)
        return
    assert same_language(alias, canonical)


@pytest.mark.parametrize("text, meaning, not_meaning", [
    ("a | b & c", "a | (b & c)", "(a | b) & c"),
    ("a xor b & c", "a xor (b & c)", "(a xor b) & c"),
    ("a | b xor c", "a | (b xor c)", "(a | b) xor c"),
    ("a -> b -> c", "a -> (b -> c)", "(a -> b) -> c"),
    ("a <-> b -> c", "a <-> (b -> c)", "(a <-> b) -> c"),
    ("a U b U c", "a U (b U c)", "(a U b) U c"),
    ("a R b U c", "a R (b U c)", "(a R b) U c"),
    ("a U b & c", "(a U b) & c", "a U (b & c)"),
    ("F a U b", "(F a) U b", "F (a U b)"),
    ("!a U b", "(!a) U b", "!(a U b)"),
    ("X a U b", "(X a) U b", "X (a U b)"),
    ("G a -> F b", "(G a) -> (F b)", "G (a -> F b)"),
    ("a & b -> c | d", "(a & b) -> (c | d)", "a & (b -> c) | d"),
])
def test_spot_precedence_and_associativity(text, meaning, not_meaning):
    assert same_language(text, meaning)
    assert not same_language(text, not_meaning)


def test_operator_letters_split_like_spot():
    assert same_language("GFa", "G F a")
    assert same_language("aUb", "a U b")
    assert same_language("X[!]a", "X[!] a")


def test_quoted_propositions_are_names():
    dfa = translate('F "Red Zone" & G !"x-1"')
    assert dfa.propositions == ("Red Zone", "x-1")
    assert dfa.accepts([{"Red Zone"}])
    assert not dfa.accepts([{"Red Zone", "x-1"}])


def test_propositions_lists_every_written_name():
    assert translate("a | true").propositions == ("a",)
    assert translate("zeta & alpha_1 & _b").propositions == ("_b", "alpha_1", "zeta")


def test_deep_parentheses_and_negations_parse_without_recursion():
    assert translate("(" * 10_000 + "a" + ")" * 10_000).accepts([{"a"}])
    assert translate("!" * 10_001 + "a").accepts([set()])
    assert translate("!(" * 10_000 + "a" + ")" * 10_000).accepts([{"a"}])
    assert translate("F(" * 10_000 + "a" + ")" * 10_000).num_states == 2


def error_of(text: str) -> LtlSyntaxError:
    with pytest.raises(LtlSyntaxError) as info:
        translate(text)
    return info.value


def test_missing_close_paren_message_has_caret():
    error = error_of("F (a & b")
    assert error.column == 9
    assert error.formula == "F (a & b"
    assert str(error) == (
        "expected ')' at column 9\n"
        "    F (a & b\n"
        "            ^\n"
        "the '(' at column 3 is not closed"
    )


@pytest.mark.parametrize("text, column, message", [
    ("", 1, "empty formula at column 1"),
    ("   ", 4, "empty formula at column 4"),
    ("a & Red", 5, "expected a proposition, constant, unary operator or '(' after '&' at "
                   "column 3, found 'R' at column 5"),
    ("Fred U Mary", 8, "expected a proposition, constant, unary operator or '(' after 'U' at "
                       "column 6, found 'M' at column 8"),
    ("a Green", 3, "expected a binary operator or ')', found 'G' at column 3"),
    ("a & Bob", 5, "unexpected character 'B' at column 5"),
    ("a < b", 3, "unexpected character '<' at column 3"),
    ("a - b", 3, "unexpected character '-' at column 3"),
    ("a = b", 3, "unexpected character '=' at column 3"),
    ("a / b", 3, "unexpected character '/' at column 3"),
    ("a \\ b", 3, "unexpected character '\\' at column 3"),
    ("[ a", 1, "unexpected character '[' at column 1"),
    ("a @ b", 3, "unexpected character '@' at column 3"),
    ('F "red', 3, "unterminated quoted proposition at column 3"),
    ('F ""', 3, "empty quoted proposition at column 3"),
    ("F 2", 3, "unexpected number '2' at column 3"),
    ("a & & b", 5, "expected a proposition, constant, unary operator or '(' after '&' at "
                   "column 3, found '&' at column 5"),
    ("a &", 4, "expected a proposition, constant, unary operator or '(' after '&' at "
               "column 3, found end of formula at column 4"),
    ("( )", 3, "expected a proposition, constant, unary operator or '(' after '(' at "
               "column 1, found ')' at column 3"),
    (")", 1, "expected a proposition, constant, unary operator or '(', found ')' at column 1"),
    ("a)", 2, "unmatched ')' at column 2"),
    ("a b", 3, "expected a binary operator or ')', found proposition 'b' at column 3"),
    ("a F b", 3, "expected a binary operator or ')', found 'F' at column 3"),
    ("((a U b)", 9, "expected ')' at column 9"),
    ("a & /* b", 5, "unterminated comment at column 5"),
    ("a /* b /* c */ & d", 3, "unterminated comment at column 3"),
    ("a */ b", 3, "unexpected character '*' at column 3"),
])
def test_syntax_error_messages(text, column, message):
    error = error_of(text)
    assert error.column == column
    assert message in str(error)
    # The caret sits under the offending column.
    lines = str(error).splitlines()
    assert lines[2].index("^") - 4 == column - 1


@pytest.mark.parametrize("text, hint", [
    ("a & Bob", "atomic propositions match [a-z_][a-z0-9_]*"),
    ("a & Red", "'Red' reads as the operator 'R' followed by 'ed'; write propositions in "
                "lower case (red) or in double quotes (\"Red\")"),
    ("a Green", "'Green' reads as the operator 'G' followed by 'reen'"),
    ("a < b", "did you mean '<>' (eventually), '<->' or '<=>' (equivalence)?"),
    ("a - b", "did you mean '->' (implication)?"),
    ("a = b", "did you mean '=>' (implication) or '<=>' (equivalence)?"),
    ("a / b", "did you mean '/\\' (and) or a comment '/* ... */'?"),
    ("a /* b", "a comment '/*' needs a closing '*/'"),
    ("a \\ b", "did you mean '\\/' (or)?"),
    ("[ a", "did you mean '[]' (always) or 'X[!]' (strong next)?"),
    ('F "red', "a double-quoted proposition needs a closing '\"'"),
    ("F 2", "only 0 (false) and 1 (true) are constants"),
    ("a b", "operands must be joined by an operator such as '&', '|', 'U' or '->'"),
])
def test_syntax_error_hints(text, hint):
    assert hint in str(error_of(text))


def test_too_long_formula_is_a_limit_not_a_syntax_error():
    text = "a & " * (MAX_FORMULA_LENGTH // 4) + "a"
    start = time.perf_counter()
    with pytest.raises(TranslationLimitError) as info:
        translate(text)
    assert time.perf_counter() - start < 0.05  # checked before reading the text
    error = info.value
    assert not isinstance(error, LtlSyntaxError)
    assert (error.quantity, error.value, error.limit) == ("characters", len(text),
                                                          MAX_FORMULA_LENGTH)
    assert f"needs {len(text)} characters or more, above the limit of {MAX_FORMULA_LENGTH}; " \
           "the text is valid or not, it is too long to read; split the task" in str(error)
    # The message shows an excerpt, not ten megabytes.
    assert len(str(error)) < 500


def test_generated_length_formulas_parse():
    # Lydia's Nim tasks conjoin thousands of clauses (300,000+ characters); a long
    # chain of '&' is one n-ary node, built in linear time.
    clauses = [f"G (x{i % 50} -> !y{i % 50})" for i in range(14_000)]
    text = " && ".join(clauses)
    assert len(text) > 250_000
    dfa = translate(text, timeout_s=60)
    assert len(dfa.propositions) == 100 and dfa.propositions[:2] == ("x0", "x1")
    assert dfa.num_states == 3  # start, "no clause broken yet" (accepting), sink


def test_spot_comments_are_white_space():
    assert same_language("F a /* the goal */ & G !b", "F a & G !b")
    assert same_language("/* leading */ a U /* inner */ b /* trailing */", "a U b")
    # Comments nest, as in Spot's scanner.
    assert same_language("a /* one /* two */ still a comment */ & b", "a & b")
    assert same_language("a/**/&b", "a & b")
    assert same_language("a /* * / ** */ | b", "a | b")


def test_too_deep_nesting_is_rejected_with_the_documented_limit():
    error = error_of("X " * (MAX_NESTING_DEPTH + 5) + "a")
    assert f"operators nest deeper than the limit of {MAX_NESTING_DEPTH}" in str(error)
    assert translate("X " * (MAX_NESTING_DEPTH - 1) + "a").num_states == MAX_NESTING_DEPTH + 2


def test_non_string_formula():
    error = error_of(42)
    assert "formula must be a str, got int at column 1" in str(error)


def test_caret_in_long_formula_excerpt():
    text = "a & " * 50 + "a b" + " & a" * 50
    error = error_of(text)
    excerpt, caret = str(error).splitlines()[1:3]
    assert excerpt.startswith("    ...") and excerpt.endswith("...")
    assert excerpt[caret.index("^")] == "b"
