"""Runtime verification of an LTL task on the measured CoM trace (paper Sec. II-C, eq. (3)).

The planner checks the task on the planned trajectory; this checks it on what the robot actually
did: the task automaton reads the labels l(c(t)) of the measured CoM samples, one letter per
sample, exactly as the planner reads its planned samples. The verdict is

- ``violated`` as soon as a sink state (Q_S) is entered: no continuation can satisfy the task;
- ``satisfied`` once an accepting state (Q_F) is held at a step boundary (the planner's goal test
  of Problem 1 is ``q(t_K) in Q_F`` at the beginning of a step);
- ``pending`` otherwise.

Both final verdicts latch until ``restart`` (a new task). Pure: no ROS.
"""

from dataclasses import dataclass

PENDING = "pending"
SATISFIED = "satisfied"
VIOLATED = "violated"


@dataclass(frozen=True)
class MonitorState:
    """What TaskProgress reports.

    Attributes:
        task: the formula being monitored.
        automaton_state: q after the last sample read [-].
        level: level-set index of q (0 = accepting, Sec. V); -1 for a sink [-].
        verdict: PENDING, SATISFIED or VIOLATED.
        labels: propositions true at the last sample, sorted.
        samples_read: CoM samples read since the task started [-].
    """

    task: str
    automaton_state: int
    level: int
    verdict: str
    labels: tuple
    samples_read: int


class TaskMonitor:
    """Steps the task DFA over labels of measured CoM positions.

    Args:
        dfa: the task automaton (``ltl_planner.automaton.Dfa``: step, is_accepting, is_sink, level).
        labeller: maps a CoM position in world [m] to the set of proposition names true there (l(c)).
    """

    def __init__(self, dfa, labeller):
        self._dfa = dfa
        self._labeller = labeller
        self.restart()

    def restart(self) -> None:
        """Start reading a fresh trace from the automaton's initial state q0."""
        self._state = self._dfa.initial
        self._verdict = PENDING
        self._labels = ()
        self._samples_read = 0

    def read_sample(self, com_position_in_world) -> MonitorState:
        """Read the labels at one measured CoM sample: q <- h(q, l(c)) (eq. (3))."""
        labels = tuple(sorted(self._labeller(com_position_in_world)))
        self._labels = labels
        self._samples_read += 1
        if self._verdict == PENDING:
            self._state = self._dfa.step(self._state, labels)
            if self._dfa.is_sink(self._state):
                self._verdict = VIOLATED
        return self.state()

    def step_boundary(self) -> MonitorState:
        """A step ended: the task is satisfied if q is accepting now (goal test of Problem 1)."""
        if self._verdict == PENDING and self._samples_read > 0 and self._dfa.is_accepting(self._state):
            self._verdict = SATISFIED
        return self.state()

    def state(self) -> MonitorState:
        """The current MonitorState."""
        level = self._dfa.level(self._state)
        return MonitorState(
            task=self._dfa.formula,
            automaton_state=int(self._state),
            level=-1 if level is None else int(level),
            verdict=self._verdict,
            labels=self._labels,
            samples_read=self._samples_read,
        )
