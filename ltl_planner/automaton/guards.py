"""Symbolic edge guards: a small sum-of-products cover of a set of letters.

For display (CLI, Graphviz, HOA) the letters of each edge are written back as
a Boolean formula over the propositions.  For small proposition sets (where
the letters can be listed) prime implicants by Quine-McCluskey merging, then a
greedy cover: exact-minimum covers are not needed for display, only correct
ones.  Above, the paths of the state's decision diagram are the cubes.
"""


def cover(masks, num_bits: int) -> list:
    """Cubes ``(value, care)`` whose union is exactly the letters ``masks``.

    A cube matches letter m iff ``m & care == value``.  ``[(0, 0)]`` is "true";
    an empty list is "false".
    """
    minterms = set(masks)
    full = (1 << num_bits) - 1
    if len(minterms) == 1 << num_bits:
        return [(0, 0)]
    if not minterms:
        return []
    level = {(m, full) for m in minterms}
    primes = set()
    while level:
        merged = set()
        used = set()
        for value, care in level:
            bits = care
            while bits:
                bit = bits & -bits
                bits ^= bit
                partner = (value ^ bit, care)
                if partner in level:
                    used.add((value, care))
                    merged.add((value & ~bit, care & ~bit))
        primes |= level - used
        level = merged
    # Greedy cover, preferring larger cubes (fewer literals), deterministic order.
    candidates = sorted(primes, key=lambda c: (bin(c[1]).count("1"), c[1], c[0]))
    covered_by = {c: {m for m in minterms if m & c[1] == c[0]} for c in candidates}
    remaining = set(minterms)
    chosen = []
    while remaining:
        best = max(candidates, key=lambda c: (len(covered_by[c] & remaining), -bin(c[1]).count("1")))
        chosen.append(best)
        remaining -= covered_by[best]
    chosen.sort(key=lambda c: (c[1], c[0]))
    return chosen


def quote_name(name: str) -> str:
    """A proposition as Spot would print it: bare if it is a plain identifier."""
    plain = name and (name[0].islower() or name[0] == "_") and all(
        ch.isdigit() or ch.islower() or ch == "_" for ch in name
    ) and name.isascii() and name not in ("true", "false", "xor")
    return name if plain else '"' + name + '"'


def guard_text(masks, propositions: tuple) -> str:
    """Guard as LTL text, e.g. ``"!green & red"`` or ``"true"``."""
    return cubes_text(cover(masks, len(propositions)), propositions)


def cubes_text(cubes, propositions: tuple) -> str:
    """The union of the cubes ``(value, care)`` as LTL text (``"false"`` if none)."""
    if not cubes:
        return "false"
    terms = []
    for value, care in cubes:
        if care == 0:
            return "true"
        literals = []
        for i, name in enumerate(propositions):
            if care >> i & 1:
                literals.append(("" if value >> i & 1 else "!") + quote_name(name))
        terms.append(" & ".join(literals))
    if len(terms) == 1:
        return terms[0]
    return " | ".join(f"({t})" if " & " in t else t for t in terms)


def guard_hoa(masks, num_bits: int) -> str:
    """Guard in HOA label syntax over proposition indices, e.g. ``"!0&1 | 2"``."""
    return cubes_hoa(cover(masks, num_bits), num_bits)


def cubes_hoa(cubes, num_bits: int) -> str:
    """The union of the cubes ``(value, care)`` in HOA label syntax (``"f"`` if none)."""
    if not cubes:
        return "f"
    terms = []
    for value, care in cubes:
        if care == 0:
            return "t"
        terms.append("&".join(("" if value >> i & 1 else "!") + str(i)
                              for i in range(num_bits) if care >> i & 1))
    return " | ".join(terms)
