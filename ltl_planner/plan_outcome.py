"""What one planning request produced, as plain picklable data (crosses the worker-process pipe).

The node turns a PlanOutcome into ROS messages (ltl_planner.messages); nothing here imports ROS.
"""

from dataclasses import dataclass, field, replace

import numpy as np

from ltl_planner.exceptions import PlannerUsageError

# PlannerStatus.state values (ltl_locomotion_msgs/msg/PlannerStatus.msg).
PLANNING = "planning"
SUCCEEDED = "succeeded"
INFEASIBLE = "infeasible"
REJECTED = "rejected"
FAILED = "failed"
PREEMPTED = "preempted"

# The stance feet of a plan; ltl_locomotion_msgs/Footstep's LEFT and RIGHT carry them on /plan/footsteps.
LEFT = 0
RIGHT = 1


@dataclass(frozen=True)
class PlannedStep:
    """One stance foot p_k of the plan (paper eq. (1)).

    Attributes:
        position_in_world: stance foot contact point [m], shape (3,).
        heading_rad: heading psi_k about world +z [rad].
        foot: LEFT or RIGHT stance foot.
        start_time_s, switch_time_s, end_time_s: t_k, zeta_k, t_{k+1} from the plan's start [s].
        automaton_state: q(t_k) [-].
    """

    position_in_world: tuple
    heading_rad: float
    foot: int
    start_time_s: float
    switch_time_s: float
    end_time_s: float
    automaton_state: int


@dataclass(frozen=True)
class ComSamples:
    """The planned CoM trajectory c(t) of paper eqs. (13)-(14), sampled every ``sample_period_s``.

    Attributes:
        sample_period_s: Delta t between samples [s].
        time_s: (N,) sample times from the plan's start [s].
        position_in_world, velocity_in_world, acceleration_in_world: (N, 3) [m], [m/s], [m/s^2].
        step_index: (N,) step k of each sample [-].
        automaton_state: (N,) q(t) after reading the labels at each sample [-].
    """

    sample_period_s: float
    time_s: np.ndarray
    position_in_world: np.ndarray
    velocity_in_world: np.ndarray
    acceleration_in_world: np.ndarray
    step_index: np.ndarray
    automaton_state: np.ndarray

    @staticmethod
    def empty() -> "ComSamples":
        """No samples (a task without a plan)."""
        zeros3 = np.zeros((0, 3))
        no_ints = np.zeros(0, dtype=np.int64)
        return ComSamples(0.0, np.zeros(0), zeros3, zeros3, zeros3, no_ints, no_ints)


@dataclass(frozen=True)
class PlanOutcome:
    """The answer to one task: PlannerStatus fields, plus the plan when state is SUCCEEDED.

    Attributes:
        job_id: the request this answers.
        task: the formula exactly as received.
        state: one of the module-level state constants.
        detail: why (syntax error column, unknown propositions, infeasibility reason) or a plan summary.
        cost: plan cost of eq. (4); +inf when there is no plan.
        expanded_nodes: A* nodes expanded [-].
        planning_time_s: wall-clock time translating and searching [s].
        steps: stance feet p_0 .. p_K; empty without a plan.
        com: sampled CoM trajectory; empty without a plan.
        automaton_states: number of states of the task automaton, 0 if not translated [-].
    """

    job_id: int
    task: str
    state: str
    detail: str
    cost: float = float("inf")
    expanded_nodes: int = 0
    planning_time_s: float = 0.0
    steps: tuple = ()
    com: ComSamples = field(default_factory=ComSamples.empty)
    automaton_states: int = 0

    @property
    def num_steps(self) -> int:
        """K, the number of steps (p_0 is the initial stance, so K = len(steps) - 1)."""
        return max(0, len(self.steps) - 1)


def with_first_foot(outcome: PlanOutcome, first_foot: int) -> PlanOutcome:
    """``outcome`` with its stance feet relabelled so that p_0 stands on ``first_foot`` (LEFT or
    RIGHT), the feet still alternating. The planner's biped is point-footed with its contacts on
    the CoM line and always starts on LEFT; a plan from a step boundary of a walk must start on
    the foot that touches down there (docs/preemption.md). Positions are unchanged."""
    if first_foot not in (LEFT, RIGHT):
        raise PlannerUsageError(f"first_foot = {first_foot!r} must be LEFT ({LEFT}) or RIGHT ({RIGHT}); fix the start")
    if not outcome.steps or outcome.steps[0].foot == first_foot:
        return outcome
    steps = tuple(replace(step, foot=1 - step.foot) for step in outcome.steps)
    return replace(outcome, steps=steps)
