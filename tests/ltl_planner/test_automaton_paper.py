"""The paper's task formulas (eq. 5, 16, 17) against hand-derived automata.

Each expected automaton is written as a transition function on named states;
the test walks it from the initial state in lock-step with the DFA, checking
every letter of 2^AP, the state bijection, acceptance, sinks and levels.
"""

from ltl_planner.automaton import translate
from ltl_planner.tasks import load_tasks

EQ5 = "F red & F G yellow & G !green"
# Eq. 16 as intended: as printed, "(A) | (B) & G !obs" would only avoid
# obstacles in the second disjunct ('&' binds tighter than '|').
EQ16 = "((F blue & F G yellow & G !red) | (F red & F G yellow & G !blue)) & G !obs"
EQ17 = "F blue & F red & F G yellow & G !obs"


def eq5_next(state, labels):
    """Fig. 2: init -(r)-> red visited -(y)-> accepting; g leads to the sink."""
    if state == "sink" or "green" in labels:
        return "sink"
    if state == "init" and "red" not in labels:
        return "init"
    return "accepting" if "yellow" in labels else "red_visited"


def eq16_next(state, labels):
    """Branch B (blue, never red) or branch R (red, never blue), then yellow last."""
    b, r, y = "blue" in labels, "red" in labels, "yellow" in labels
    if state == "sink" or "obs" in labels:
        return "sink"
    if state == "init":
        if b and r:
            return "sink"
        if not b and not r:
            return "init"
        branch = "B" if b else "R"
    else:
        branch = state[0]
        forbidden = r if branch == "B" else b
        if forbidden:
            return "sink"
    return branch + ("Y" if y else "")


def eq17_next(state, labels):
    """Track which of blue/red were seen; accept when both were and yellow holds now."""
    if state == "sink" or "obs" in labels:
        return "sink"
    seen = set(state.split("+")[0].split(",")) - {""}
    seen |= {p for p in ("blue", "red") if p in labels}
    name = ",".join(sorted(seen))
    if seen == {"blue", "red"} and "yellow" in labels:
        return name + "+yellow"
    return name


def check_against(dfa, next_fn, initial, expected):
    """expected: name -> (accepting, level or None)."""
    props = dfa.propositions
    mapping = {initial: dfa.initial}
    queue = [initial]
    while queue:
        name = queue.pop(0)
        q = mapping[name]
        accepting, level = expected[name]
        assert dfa.is_accepting(q) == accepting, name
        assert dfa.level(q) == level, name
        assert dfa.is_sink(q) == (level is None), name
        for mask in range(1 << len(props)):
            labels = {p for i, p in enumerate(props) if mask >> i & 1}
            target_name = next_fn(name, labels)
            t = dfa.step_mask(q, mask)
            assert dfa.step(q, labels) == t
            if target_name in mapping:
                assert mapping[target_name] == t, (name, labels, target_name)
            else:
                assert t not in mapping.values(), (name, labels, target_name)
                mapping[target_name] = t
                queue.append(target_name)
    assert set(mapping) == set(expected)
    assert dfa.num_states == len(expected)


def test_eq5_has_the_four_states_of_fig2():
    dfa = translate(EQ5)
    assert dfa.propositions == ("green", "red", "yellow")
    check_against(dfa, eq5_next, "init", {
        "init": (False, 1),
        "red_visited": (False, 1),
        "accepting": (True, 0),
        "sink": (False, None),
    })
    assert not dfa.is_unsatisfiable


def test_eq16_with_intended_parentheses():
    dfa = translate(EQ16)
    assert dfa.propositions == ("blue", "obs", "red", "yellow")
    check_against(dfa, eq16_next, "init", {
        "init": (False, 1),
        "B": (False, 1),
        "BY": (True, 0),
        "R": (False, 1),
        "RY": (True, 0),
        "sink": (False, None),
    })


def test_eq16_as_printed_avoids_obstacles_only_in_second_disjunct():
    printed = ("(F blue & F G yellow & G !red) | (F red & F G yellow & G !blue) "
               "& G !obs")
    dfa = translate(printed)
    # Blue then yellow while standing on an obstacle satisfies the printed formula.
    assert dfa.accepts([{"blue", "obs"}, {"yellow", "obs"}])
    assert not translate(EQ16).accepts([{"blue", "obs"}, {"yellow", "obs"}])


def test_the_task_file_holds_eq16_as_intended_and_eq17():
    assert load_tasks() == {"phi1": EQ16, "phi2": EQ17}


def test_eq17():
    dfa = translate(EQ17)
    assert dfa.propositions == ("blue", "obs", "red", "yellow")
    check_against(dfa, eq17_next, "", {
        "": (False, 1),
        "blue": (False, 1),
        "red": (False, 1),
        "blue,red": (False, 1),
        "blue,red+yellow": (True, 0),
        "sink": (False, None),
    })


def test_eq5_mission_must_end_in_yellow():
    dfa = translate(EQ5)
    assert dfa.accepts([set(), {"red"}, {"yellow"}])
    assert not dfa.accepts([set(), {"red"}, {"yellow"}, set()])
    assert not dfa.accepts([{"red"}, {"yellow", "green"}, {"yellow"}])
    assert not dfa.accepts([{"yellow"}, {"yellow"}])
