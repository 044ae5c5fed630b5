"""A small reduced ordered BDD package, the canonical state representation of the translation.

Nodes are integers: 0 is false, 1 is true, and node u >= 2 tests variable
``var[u]`` (smaller index = nearer the root) with children ``low[u]`` (the
variable is false) and ``high[u]``.  A unique table makes the representation
canonical: two Boolean functions are equal iff their node ids are equal,
which is what lets the DFA exploration recognise a revisited state with one
dict lookup (paper Sec. II-C needs a *deterministic* automaton; equal
obligations must be one state).

All operations are iterative (explicit stacks), so a BDD whose paths test a
thousand variables - as a formula nesting a thousand operators gives - does
not hit Python's recursion limit.  Results are memoised for the lifetime of
the manager, which is one translation.
"""

from ltl_planner.automaton.deadline import CHECK_STRIDE, Deadline
from ltl_planner.automaton.exceptions import TranslationLimitError

FALSE = 0
TRUE = 1
_TERMINAL_VAR = 1 << 30  # below every real variable in the order

MAX_BDD_NODES = 2_000_000
"""Most BDD nodes one translation may create (about 200 MB of Python objects)."""

# Cache and unique-table keys are ints packed from node ids (< 2^_SHIFT), not
# tuples: the cyclic garbage collector does not track ints, so its passes stay
# short (docs/automaton.md, "Why the code is as it is").
_SHIFT = max(21, MAX_BDD_NODES.bit_length())
_MASK = (1 << _SHIFT) - 1



class BddManager:
    """Unique table and operation caches for BDDs over variables 0, 1, 2, ...

    Args:
        deadline: the translation's time bound (its formula names the limit errors).
    """

    def __init__(self, deadline: Deadline):
        self.var = [_TERMINAL_VAR, _TERMINAL_VAR]
        self.low = [FALSE, TRUE]
        self.high = [FALSE, TRUE]
        self._unique: dict = {}
        self._ite_cache: dict = {}
        self._formula = deadline.formula
        self._deadline = deadline
        # Work done since the last clock read, summed over calls: many cheap
        # calls must reach a check as surely as one long one.
        self._work = 0

    def check_deadline(self) -> None:
        """Raise TranslationLimitError once the translation has run past its timeout."""
        self._work = 0
        self._deadline.check("the BDD operations")

    def charge(self, work: int) -> None:
        """Count ``work`` units (about 1 us each) and read the clock every CHECK_STRIDE."""
        self._work += work
        if self._work >= CHECK_STRIDE:
            self.check_deadline()

    def node(self, v: int, low: int, high: int) -> int:
        """The unique node testing variable ``v`` (reduced: equal children collapse)."""
        if low == high:
            return low
        key = (((v << _SHIFT) | low) << _SHIFT) | high
        u = self._unique.get(key)
        if u is None:
            u = len(self.var)
            if u >= MAX_BDD_NODES:
                raise TranslationLimitError(
                    self._formula,
                    "BDD nodes",
                    u + 1,
                    MAX_BDD_NODES,
                    "the formula's automaton is too large; simplify the task",
                )
            self.var.append(v)
            self.low.append(low)
            self.high.append(high)
            self._unique[key] = u
        return u

    def variable(self, v: int, positive: bool = True) -> int:
        """The function "variable v" (or its negation)."""
        return self.node(v, FALSE, TRUE) if positive else self.node(v, TRUE, FALSE)

    def _terminal_case(self, f: int, g: int, h: int):
        # Standard ITE shortcuts; None when a real Shannon expansion is needed.
        if f == TRUE or g == h:
            return g
        if f == FALSE:
            return h
        if g == TRUE and h == FALSE:
            return f
        return self._ite_cache.get((((f << _SHIFT) | g) << _SHIFT) | h)

    def ite(self, f: int, g: int, h: int) -> int:
        """If-then-else ``(f & g) | (!f & h)`` (Bryant's apply), without recursion.

        The hot loop of the translation: the terminal cases and node creation
        are inlined (a method call per step would double its cost).
        """
        quick = self._terminal_case(f, g, h)
        if quick is not None:
            return quick
        self._work += 1
        var, low, high = self.var, self.low, self.high
        cache = self._ite_cache
        unique = self._unique
        root = (((f << _SHIFT) | g) << _SHIFT) | h
        stack = [root]
        steps = 0
        while stack:
            # Every iteration counts, cache hits too: they are most of the work.
            steps += 1
            if steps >= CHECK_STRIDE:
                steps = 0
                self.check_deadline()
            key = stack[-1]
            if key in cache:
                stack.pop()
                continue
            f, g, h = key >> (2 * _SHIFT), (key >> _SHIFT) & _MASK, key & _MASK
            vf, vg, vh = var[f], var[g], var[h]
            v = vf if vf < vg else vg
            if vh < v:
                v = vh
            if vf == v:
                f0, f1 = low[f], high[f]
            else:
                f0 = f1 = f
            if vg == v:
                g0, g1 = low[g], high[g]
            else:
                g0 = g1 = g
            if vh == v:
                h0, h1 = low[h], high[h]
            else:
                h0 = h1 = h
            # Terminal cases of both cofactors, as in _terminal_case.
            if f0 == TRUE or g0 == h0:
                r0 = g0
            elif f0 == FALSE:
                r0 = h0
            elif g0 == TRUE and h0 == FALSE:
                r0 = f0
            else:
                k0 = (((f0 << _SHIFT) | g0) << _SHIFT) | h0
                r0 = cache.get(k0)
            if f1 == TRUE or g1 == h1:
                r1 = g1
            elif f1 == FALSE:
                r1 = h1
            elif g1 == TRUE and h1 == FALSE:
                r1 = f1
            else:
                k1 = (((f1 << _SHIFT) | g1) << _SHIFT) | h1
                r1 = cache.get(k1)
            if r0 is None or r1 is None:
                if r0 is None:
                    stack.append(k0)
                if r1 is None:
                    stack.append(k1)
                continue
            stack.pop()
            if r0 == r1:
                cache[key] = r0
                continue
            u = unique.get((((v << _SHIFT) | r0) << _SHIFT) | r1)
            if u is None:
                u = self.node(v, r0, r1)
            cache[key] = u
        self.charge(steps)
        return cache[root]

    def conj(self, f: int, g: int) -> int:
        """``f & g``."""
        return self.ite(f, g, FALSE)

    def disj(self, f: int, g: int) -> int:
        """``f | g``."""
        return self.ite(f, TRUE, g)

    def compose(self, u: int, substitution: list, cache: dict) -> int:
        """Replace every variable v of ``u`` by the BDD ``substitution[v]`` at once.

        ``cache`` maps already composed nodes to their results; the caller keeps
        one per substitution, so subfunctions shared between the states of the
        automaton are composed only once per translation.
        """
        if u <= TRUE:
            return u
        result = cache.get(u)
        if result is not None:
            return result
        var, low, high = self.var, self.low, self.high
        stack = [u]
        while stack:
            w = stack[-1]
            if w in cache:
                stack.pop()
                continue
            self.charge(1)
            lo, hi = low[w], high[w]
            r0 = lo if lo <= TRUE else cache.get(lo)
            r1 = hi if hi <= TRUE else cache.get(hi)
            if r0 is None or r1 is None:
                if r0 is None:
                    stack.append(lo)
                if r1 is None:
                    stack.append(hi)
                continue
            stack.pop()
            cache[w] = self.ite(substitution[var[w]], r1, r0)
        return cache[u]

    def evaluate(self, u: int, value_of_var) -> bool:
        """Truth value of ``u`` under the assignment ``value_of_var(v) -> bool``."""
        var, low, high = self.var, self.low, self.high
        while u > TRUE:
            u = high[u] if value_of_var(var[u]) else low[u]
        return u == TRUE

    def cofactor_table(self, u: int, num_top_vars: int) -> list:
        """``[cofactor of u for letter m]`` for all m < 2**num_top_vars.

        Variables ``0 .. num_top_vars - 1`` must come first in the order; bit i
        of m is the value of variable i.  The result's entries are BDDs over the
        remaining variables (the automaton's successor states).
        """
        var, low, high = self.var, self.low, self.high
        row = [u]
        for v in range(num_top_vars):
            los = [low[w] if var[w] == v else w for w in row]
            his = [high[w] if var[w] == v else w for w in row]
            row = los + his  # index j + 2**v * b, so bit v of the index is b
        return row
