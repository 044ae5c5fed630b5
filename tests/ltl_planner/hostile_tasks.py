"""A seeded, deterministic generator of hostile /task strings, grouped by class.

Each class comes with the substring every rejection message of that class must contain, so the
tests check message text per class. Classes whose tasks are valid LTL over the environment's
propositions (``valid``) are answered by planning, not rejected.
"""

import random
from dataclasses import dataclass

# Proposition names of config/environments/test_small.yaml.
KNOWN_PROPOSITIONS = ("obs", "red", "yellow")


@dataclass(frozen=True)
class HostileTask:
    """One generated task.

    Attributes:
        kind: its class name (a key of EXPECTED).
        text: the string sent on /task (unique across a generated set).
    """

    kind: str
    text: str


# Per class: the final states a task may get, and a substring of the detail of a `rejected` one.
# Spot syntax glues F, G, X to a following name (`Fred` is F red, `GFa` is G F a), so operator-like
# names are planned when the rest is a known proposition and rejected naming the rest otherwise;
# 10,000 bare parentheses around `red` are just `red` (infeasible: the start is not red).
EXPECTED = {
    "empty": (("rejected",), "the task is empty"),
    "whitespace": (("rejected",), "the task is empty"),
    "random_bytes": (("rejected",), ""),  # syntax error, unknown names or empty: checked in the test
    "unicode": (("rejected",), "syntax error at column"),
    "megabyte": (("rejected",), "characters long, over the limit max_task_chars"),
    "deep_parentheses": (("infeasible",), ""),
    "deep_operators": (("rejected",), "operators nest deeper than the limit of 1000"),
    "dangling_operator": (("rejected",), "syntax error at column"),
    "operator_like_proposition": (("rejected", "succeeded", "infeasible"), "reads as"),
    "unknown_proposition": (("rejected",), "unknown propositions"),
    "too_many_propositions": (("rejected",), "unknown propositions p"),
    "translation_time_limit": (("rejected",), "cannot translate the task"),  # the time or BDD-node limit
    "over_parser_length": (("rejected",), "characters long, over the limit max_task_chars"),
}

_UNICODE_PIECES = (
    "\u200f", "\u202e", "\u200b", "\x00", "\ufeff", "\U0001f916", "\U0001f525", "e\u0301\u0301\u0301",
    "\u7ea2", "\u0440\u0435\u0434", "\\udcff", "\\ud800", "\uffff", "\u2028", "\u00a0", "\u0000red",
)
_BINARY = ("&", "|", "->", "<->", "U", "R", "W", "M", "xor", "&&", "||")
_UNARY = ("!", "X", "F", "G", "X[!]")


def _random_bytes(rng: random.Random) -> str:
    size = rng.randint(1, 200)
    # Lenient decoding, as a DDS String field's bytes would be by a careless sender.
    raw = bytes(rng.randrange(256) for _ in range(size))
    # DDS strings are UTF-8: undecodable bytes become U+FFFD or a backslash escape (a lone
    # surrogate cannot be sent), as a lenient sender would write them.
    return raw.decode("utf-8", errors=rng.choice(("replace", "backslashreplace")))


def _unicode(rng: random.Random) -> str:
    parts = [rng.choice(_UNICODE_PIECES) for _ in range(rng.randint(1, 6))]
    # Always one non-ASCII piece glued to a valid-looking formula: the lexer must name its column.
    return "F red & " + "".join(parts) + rng.choice(("", " & F yellow", " U obs"))


def _dangling(rng: random.Random) -> str:
    shapes = (
        lambda: rng.choice(_BINARY),
        lambda: rng.choice(_UNARY),
        lambda: "red " + rng.choice(_BINARY),
        lambda: rng.choice(_BINARY) + " red",
        lambda: "(" * rng.randint(1, 5) + "red",
        lambda: "red" + ")" * rng.randint(1, 5),
        lambda: "F red & " + rng.choice(_UNARY),
        lambda: " ".join(rng.choice(_BINARY + _UNARY) for _ in range(rng.randint(2, 12))),
        lambda: "()",
    )
    return rng.choice(shapes)()


def _operator_like(rng: random.Random) -> str:
    word = rng.choice(("Fred", "Xray", "GFa", "Ur", "Gyellow", "Fobs", "Rred", "Wobs", "Xred", "Myellow"))
    return rng.choice((word, f"F {word}", f"{word} & F red", f"G !{word}"))


def _unknown(rng: random.Random) -> str:
    name = "".join(rng.choice("bcdfghjklmnpqstvz") for _ in range(rng.randint(3, 8)))
    return rng.choice((f"F {name}", f"F red & F {name}", f"G !{name} & F yellow"))


def _too_many_propositions(rng: random.Random) -> str:
    # Many names the world does not define: rejected on the parse, before any translation.
    names = rng.sample([f"p{i}" for i in range(40)], rng.randint(13, 30))
    return " & ".join(f"F {name}" for name in names)


def _translation_time_limit() -> str:
    # Valid LTL over known names whose automaton takes longer than the translation time limit.
    return " & ".join(f"F (red & {'X ' * i}yellow)" for i in range(1, 13))


def hostile_tasks(count: int = 1000, seed: int = 7) -> list[HostileTask]:
    """Return ``count`` unique hostile tasks, deterministic for a given ``seed``.

    Fixed shares of the count per class; the text of each task is made unique by a trailing run of
    spaces (which no formula's meaning depends on) so each answer can be matched to its task.
    """
    rng = random.Random(seed)
    makers = (
        ("empty", 0.02, lambda: ""),
        ("whitespace", 0.05, lambda: rng.choice(" \t\n\r\x0b\x0c") * rng.randint(1, 20)),
        ("random_bytes", 0.25, lambda: _random_bytes(rng)),
        ("unicode", 0.15, lambda: _unicode(rng)),
        ("megabyte", 0.005, lambda: "F red & " * (1 << 17)),
        ("deep_parentheses", 0.005, lambda: "(" * 10_000 + "red" + ")" * 10_000),
        ("deep_operators", 0.005, lambda: "X(" * 10_000 + "red" + ")" * 10_000),
        ("dangling_operator", 0.22, lambda: _dangling(rng)),
        ("operator_like_proposition", 0.12, lambda: _operator_like(rng)),
        ("unknown_proposition", 0.12, lambda: _unknown(rng)),
        ("too_many_propositions", 0.01, lambda: _too_many_propositions(rng)),
        ("translation_time_limit", 0.001, _translation_time_limit),
        ("over_parser_length", 0.005, lambda: "F red & " * 12_500 + "F red"),
    )
    tasks = []
    for kind, share, make in makers:
        tasks += [HostileTask(kind, make()) for _ in range(max(1, round(share * count)))]
    tasks = tasks[:count]
    while len(tasks) < count:
        tasks.append(HostileTask("dangling_operator", _dangling(rng)))
    rng.shuffle(tasks)
    unique = []
    seen = set()
    for task in tasks:
        text = task.text
        pad = 0
        while text in seen:
            pad += 1
            text = task.text + " " * pad
        seen.add(text)
        unique.append(HostileTask(task.kind, text))
    return unique
