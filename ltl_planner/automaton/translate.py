"""LTLf formula -> minimal complete DFA (the automaton A_phi of paper Sec. II-C)."""

from dataclasses import dataclass

from ltl_planner.automaton.bdd import BddManager
from ltl_planner.automaton.deadline import Deadline
from ltl_planner.automaton.dfa import Dfa, compute_levels
from ltl_planner.automaton.exceptions import TranslationLimitError
from ltl_planner.automaton.formula import AND, AP, LITERAL, OR, RELEASE, UNTIL, FormulaBuilder, Node
from ltl_planner.automaton.minimize import minimize
from ltl_planner.automaton.normal_form import reachable_nodes, to_nnf
from ltl_planner.automaton.parser import parse
from ltl_planner.automaton.product import AND as product_and
from ltl_planner.automaton.product import OR as product_or
from ltl_planner.automaton.product import Automaton, product
from ltl_planner.automaton.progression import Progression
from ltl_planner.automaton.transitions import DENSE_STEP_PROPOSITIONS, MAX_DIAGRAM_NODES

MAX_EXPLORED_STATES = 20_000
"""Most automaton states explored before minimisation."""

DEFAULT_TIMEOUT_S = 10.0
"""Default bound on the translation time, in seconds."""

MAX_LETTER_ORDERED_ENTRIES = 1 << 16
"""Up to this many states x letters, states are numbered in the order a scan of the
dense table meets them (as before the symbolic alphabet); above, in diagram order."""

MAX_COMPOSITION_DEPTH = 32
"""Most nested levels of ``&``/``|`` translated as products of sub-automata; deeper
ones are progressed whole (keeps the recursion far below Python's limit)."""


def propositions_of(formula: str) -> tuple:
    """The proposition names of ``formula`` in order of first occurrence, without translating it.

    Parsing is linear in the formula's length, so a caller can reject names it does not know
    before paying for a translation that may take seconds.

    Raises:
        LtlSyntaxError: the formula does not parse (with the column).
    """
    builder = FormulaBuilder()
    parse(formula, builder)
    return tuple(dict.fromkeys(n.name for n in builder.nodes if n.kind == AP))


def proposition_polarities(formula: str) -> dict:
    """For each proposition of ``formula``, the signs it occurs with in negation normal form.

    ``{"obs": frozenset({False})}`` means ``obs`` only ever occurs negated (e.g. ``G !obs``): the
    task is never helped by ``obs`` holding. The planner uses this to keep a margin from regions a
    task only avoids and to aim inside regions it only seeks.

    Raises:
        LtlSyntaxError: the formula does not parse (with the column).
    """
    builder = FormulaBuilder()
    nnf = to_nnf(parse(formula, builder), builder)
    signs: dict = {}
    for node in reachable_nodes(nnf):
        if node.kind == LITERAL:
            signs.setdefault(node.name, set()).add(bool(node.positive))
    return {name: frozenset(found) for name, found in signs.items()}


def translate(formula: str, timeout_s: float = DEFAULT_TIMEOUT_S) -> Dfa:
    """Translate an LTL formula (Spot syntax, finite-trace semantics) into its minimal DFA.

    This plays the role of Spot in paper Sec. II-C (Fig. 2 shows the result for
    eq. 5).  The trace is read from its first letter l(c(0)); the empty trace is
    not a model, so the initial state is never accepting.  Any number of
    propositions: transitions are decision diagrams over the letter bits, so
    the cost follows the automaton, not 2^|AP|.

    Args:
        formula: LTL text in Spot syntax (docs/automaton.md).
        timeout_s: return or raise (TranslationLimitError) within this many
            seconds (+ 0.1 s), whichever phase is running.

    Raises:
        LtlSyntaxError: the text is not a valid formula (carries ``column``) or
            nests deeper than MAX_NESTING_DEPTH.
        TranslationLimitError: longer than MAX_FORMULA_LENGTH, more than
            MAX_EXPLORED_STATES states, more than MAX_BDD_NODES BDD nodes, or
            timeout_s elapsed; ``quantity`` names the resource.

    An unsatisfiable formula is not an error here: the result has
    ``is_unsatisfiable`` set (call ``require_satisfiable()`` to raise instead).
    """
    deadline = Deadline.starting_now(formula, timeout_s)
    builder = FormulaBuilder()
    root = parse(formula, builder, deadline)
    # Every proposition written in the formula gets a bit, even one that
    # simplification removed (as in "a | true"), so masks match the text.
    # Nodes are created in reading order: the BDD orders the letters by first
    # occurrence, which keeps related propositions (G F p_i -> G F q_i) close.
    in_order = [n.name for n in builder.nodes if n.kind == AP]
    propositions = tuple(sorted(in_order))
    bit = {name: i for i, name in enumerate(propositions)}
    letter_var = {name: v for v, name in enumerate(in_order)}
    bit_of_var = tuple(bit[name] for name in in_order)
    nnf = to_nnf(root, builder, deadline)
    context = _Context(formula, builder, letter_var, bit_of_var, BddManager(deadline), deadline)
    automaton = _translate_node(nnf, context, 0)
    deadline.check("numbering the states")
    # The dense-table order for the planner's small automata (their tables and
    # state numbers stay as they were); the diagram order for larger ones, which
    # costs the diagram and not up to 2^|AP| per state.
    by_letters = len(propositions) <= DENSE_STEP_PROPOSITIONS and \
        automaton.num_states << len(propositions) <= MAX_LETTER_ORDERED_ENTRIES
    transitions, old_of_new = automaton.transitions.relabelled(bit_of_var).canonical(
        by_letters, deadline)
    accepting = tuple(automaton.accepting[q] for q in old_of_new)
    levels = compute_levels(transitions, accepting, deadline)
    return Dfa(formula, propositions, transitions, accepting, levels=levels)


@dataclass(frozen=True)
class _Context:
    """What every step of one translation shares."""

    formula: str
    builder: FormulaBuilder
    letter_var: dict
    bit_of_var: tuple
    bdd: BddManager
    deadline: Deadline


def _operands(node: Node, builder: FormulaBuilder) -> tuple:
    """``(op, operands)`` if the NNF node is a Boolean combination worth composing,
    else ``(None, ())``.  ``G (a & b) = G a & G b`` and ``F (a | b) = F a | F b``
    (true on finite traces too) expose more conjunctions and disjunctions."""
    if node.kind == AND:
        return product_and, node.args
    if node.kind == OR:
        return product_or, node.args
    if node.kind == RELEASE and node.args[0] is builder.false and node.args[1].kind == AND:
        return product_and, tuple(builder.release(builder.false, a) for a in node.args[1].args)
    if node.kind == UNTIL and node.args[0] is builder.true and node.args[1].kind == OR:
        return product_or, tuple(builder.until(builder.true, a) for a in node.args[1].args)
    return None, ()


def _translate_node(node: Node, context: _Context, depth: int) -> Automaton:
    """Minimal DFA of an NNF node: the product of its operands' DFAs for ``&``/``|``
    (compositional, as MONA and Lydia), else by progression and exploration."""
    op, operands = _operands(node, context.builder) if depth < MAX_COMPOSITION_DEPTH \
        else (None, ())
    if op is None:
        prog = Progression(node, context.letter_var, context.bdd)
        explored = _explore(prog, context.formula, context.deadline)
        return Automaton(*minimize(*explored, context.deadline))
    parts = sorted((_translate_node(a, context, depth + 1) for a in operands),
                   key=lambda a: a.num_states)
    result = parts[0]
    for part in parts[1:]:
        if op == product_and and result.dead_states()[0]:
            break  # already unsatisfiable: a conjunction cannot recover
        explored = product(result, part, op, context.formula, MAX_EXPLORED_STATES,
                           context.deadline)
        result = Automaton(*minimize(*explored, context.deadline))
    return result


def _explore(prog: Progression, formula: str, deadline: Deadline) -> tuple:
    """Breadth-first exploration of the states reachable from q0.

    Returns ``(roots, node_var, node_low, node_high, accepting)``: the
    (not yet minimal) automaton as decision diagrams over the letter bits
    (transitions.py's encoding: a reference ``r < 0`` is state ``~r``).  The
    diagrams are the letter part of each state's successor BDD, so an inner
    node is shared by every state whose successor BDD shares it.
    """
    bdd = prog.bdd
    var, low, high = bdd.var, bdd.low, bdd.high
    num_letters = prog.num_letter_vars
    states = [prog.initial]
    index = {prog.initial: 0}
    leaf_of: dict = {}  # successor BDD (no letter variable on top) -> ~state
    node_of: dict = {}  # BDD node testing a letter variable -> diagram node
    node_var: list = []
    node_low: list = []
    node_high: list = []

    def leaf(u: int) -> int:
        r = leaf_of.get(u)
        if r is None:
            s = prog.canonical(u)
            t = index.get(s)
            if t is None:
                t = len(states)
                if t >= MAX_EXPLORED_STATES:
                    raise TranslationLimitError(
                        formula, "automaton states", t + 1, MAX_EXPLORED_STATES,
                        "simplify the task or split it into several goals",
                    )
                index[s] = t
                states.append(s)
            r = ~t
            leaf_of[u] = r
        return r

    def diagram(u: int) -> int:
        if var[u] >= num_letters:
            return leaf(u)
        r = node_of.get(u)
        if r is not None:
            return r
        stack = [u]
        while stack:
            w = stack[-1]
            if w in node_of:
                stack.pop()
                continue
            lo, hi = low[w], high[w]
            r0 = leaf(lo) if var[lo] >= num_letters else node_of.get(lo)
            r1 = leaf(hi) if var[hi] >= num_letters else node_of.get(hi)
            if r0 is None or r1 is None:
                if r0 is None:
                    stack.append(lo)
                if r1 is None:
                    stack.append(hi)
                continue
            stack.pop()
            bdd.charge(1)
            if len(node_var) >= MAX_DIAGRAM_NODES:
                raise TranslationLimitError(
                    formula, "transition diagram nodes", len(node_var) + 1, MAX_DIAGRAM_NODES,
                    "the automaton's transitions are too large; simplify the task",
                )
            node_of[w] = len(node_var)
            node_var.append(var[w])
            node_low.append(r0)
            node_high.append(r1)
        return node_of[u]

    roots = []
    accepting = []
    sid = 0
    while sid < len(states):
        state = states[sid]
        sid += 1
        deadline.check("exploration")
        accepting.append(prog.accepting(state))
        roots.append(diagram(prog.after(state)))
    return roots, node_var, node_low, node_high, accepting
