"""Text, Graphviz and HOA v1 renderings of a :class:`~ltl_planner.automaton.dfa.Dfa`."""

from ltl_planner.automaton.guards import cubes_hoa, cubes_text, guard_hoa, guard_text
from ltl_planner.automaton.transitions import DENSE_STEP_PROPOSITIONS


def _edges_of(dfa, hoa: bool) -> dict:
    """``{q: [(t, guard text)]}``: small covers of the letters where they can be listed
    (up to DENSE_STEP_PROPOSITIONS), else the decision diagram's paths."""
    n = len(dfa.propositions)
    edges_of: dict = {q: [] for q in range(dfa.num_states)}
    if n <= DENSE_STEP_PROPOSITIONS:
        for q, t, masks in dfa.edges():
            text = guard_hoa(masks, n) if hoa else guard_text(masks, dfa.propositions)
            edges_of[q].append((t, text))
    else:
        for q, t, cubes in dfa.guards():
            text = cubes_hoa(cubes, n) if hoa else cubes_text(cubes, dfa.propositions)
            edges_of[q].append((t, text))
    return edges_of


def _state_role(dfa, q: int) -> str:
    if dfa.is_accepting(q):
        return "accepting"
    if dfa.is_sink(q):
        return "sink"
    return "-"


def to_text(dfa) -> str:
    """States with accepting/sink/level and the symbolic edges, one per line."""
    lines = [
        f"formula: {dfa.formula}",
        f"propositions: {', '.join(dfa.propositions) if dfa.propositions else '(none)'}",
        f"states: {dfa.num_states}  initial: {dfa.initial}  "
        f"accepting: {list(dfa.accepting_states)}  sinks: {list(dfa.sink_states)}  "
        f"levels: {dfa.num_levels}",
    ]
    if dfa.is_unsatisfiable:
        lines.append("UNSATISFIABLE: the initial state is a sink; no finite trace satisfies the formula")
    edges_of = _edges_of(dfa, hoa=False)
    for q in range(dfa.num_states):
        level = dfa.level(q)
        marks = ["initial"] if q == dfa.initial else []
        marks.append(_state_role(dfa, q))
        lines.append(
            f"state {q}: {' '.join(m for m in marks if m != '-') or 'transient'}  "
            f"level={'-' if level is None else level}"
        )
        for t, guard in edges_of[q]:
            lines.append(f"  -> {t}  [{guard}]")
    return "\n".join(lines) + "\n"


def _dot_escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"')


def to_dot(dfa) -> str:
    """Graphviz digraph like paper Fig. 2: accepting states green double circles,
    sinks red, edges labelled with their guards."""
    lines = [
        "digraph dfa {",
        "  rankdir=LR;",
        f'  label="{_dot_escape(dfa.formula)}";',
        '  node [shape=circle, fontname="Helvetica"];',
        '  edge [fontname="Helvetica"];',
        "  init [shape=point, label=\"\"];",
        f"  init -> {dfa.initial};",
    ]
    for q in range(dfa.num_states):
        level = dfa.level(q)
        label = f"{q}\\nL{level}" if level is not None else f"{q}\\nsink"
        attrs = [f'label="{label}"']
        if dfa.is_accepting(q):
            attrs += ["shape=doublecircle", "style=filled", "fillcolor=palegreen"]
        elif dfa.is_sink(q):
            attrs += ["style=filled", "fillcolor=lightcoral"]
        lines.append(f"  {q} [{', '.join(attrs)}];")
    for q, edges in _edges_of(dfa, hoa=False).items():
        for t, guard in edges:
            lines.append(f'  {q} -> {t} [label="{_dot_escape(guard)}"];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def _hoa_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_hoa(dfa) -> str:
    """HOA v1 text.  Acceptance is state-based Buchi on the accepting states, the
    usual encoding of a DFA in HOA: Spot's ``autfilt`` reads it; note that Spot
    then interprets it over infinite words, whereas the DFA reads finite traces."""
    n = len(dfa.propositions)
    lines = [
        "HOA: v1",
        f"name: {_hoa_string(dfa.formula)}",
        f"States: {dfa.num_states}",
        f"Start: {dfa.initial}",
        f"AP: {n}" + "".join(" " + _hoa_string(p) for p in dfa.propositions),
        "acc-name: Buchi",
        "Acceptance: 1 Inf(0)",
        "properties: trans-labels explicit-labels state-acc deterministic complete",
        "--BODY--",
    ]
    edges_of = _edges_of(dfa, hoa=True)
    for q in range(dfa.num_states):
        level = dfa.level(q)
        name = "sink" if level is None else f"level {level}"
        acc = " {0}" if dfa.is_accepting(q) else ""
        lines.append(f"State: {q} {_hoa_string(name)}{acc}")
        for t, guard in edges_of[q]:
            lines.append(f"[{guard}] {t}")
    lines.append("--END--")
    return "\n".join(lines) + "\n"
