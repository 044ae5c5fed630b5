"""Decide how an ``ltl_launch --until-done`` run ends, from what the graph reported. Pure, no ROS.

The run ends:
- 0 when the task monitor reports ``satisfied`` on the simulated robot's CoM trace;
- 1 when it reports ``violated``, the simulator reports a fall, the planner answers anything other
  than ``succeeded``/``planning``, or simulation time passes the timeout.
"""

from dataclasses import dataclass, field

EXIT_SUCCESS = 0
EXIT_FAILURE = 1


@dataclass(frozen=True)
class RunOutcome:
    """Why a run ended: exit code and one summary line."""

    exit_code: int
    summary: str


@dataclass
class RunObservation:
    """What the launcher has heard so far; updated from the topics by the watcher node.

    Attributes:
        sim_time_s: latest simulation time seen on /clock or /sim/diagnostics [s].
        real_time_factor: simulated over wall time of the walk so far, from the first stepped tick's
            /sim/diagnostics to the latest (SimDiagnostics itself reports its last period's) [-].
        missed_commands: lockstep misses reported by the simulator [-].
        fell, fall_detail: fall flag and reason from /sim/diagnostics.
        planner_state, planner_detail: latest /planner/status.
        verdict, automaton_state, level: latest /task/progress.
        num_steps: steps of the plan being walked [-].
    """

    task: str = ""
    sim_time_s: float = 0.0
    real_time_factor: float = float("nan")
    missed_commands: int = 0
    fell: bool = False
    fall_detail: str = ""
    planner_state: str = ""
    planner_detail: str = ""
    verdict: str = ""
    automaton_state: int = -1
    level: int = -1
    num_steps: int = 0
    notes: list = field(default_factory=list)


def decide(
    observation: RunObservation, timeout_sim_s: float, plan_wait_s: float = 0.0, plan_timeout_s: float = 0.0
) -> RunOutcome | None:
    """Return how the run ends now, or None while it goes on.

    ``plan_wait_s``: wall time since the launch [s]; past ``plan_timeout_s`` (when > 0) without a
    plan the run fails, since simulation time does not advance before the first plan.
    """
    if observation.verdict == "satisfied":
        return RunOutcome(EXIT_SUCCESS, _summary("SATISFIED", observation))
    if observation.verdict == "violated":
        return RunOutcome(EXIT_FAILURE, _summary("VIOLATED", observation))
    if observation.fell:
        return RunOutcome(EXIT_FAILURE, _summary(f"FELL ({observation.fall_detail})", observation))
    if observation.planner_state in ("rejected", "infeasible", "failed"):
        return RunOutcome(
            EXIT_FAILURE,
            _summary(f"PLANNER {observation.planner_state.upper()} ({observation.planner_detail})", observation),
        )
    if plan_timeout_s > 0.0 and plan_wait_s > plan_timeout_s and observation.planner_state != "succeeded":
        return RunOutcome(
            EXIT_FAILURE, _summary(f"NO PLAN after {plan_timeout_s:g} s of wall time", observation)
        )
    if timeout_sim_s > 0.0 and observation.sim_time_s >= timeout_sim_s:
        return RunOutcome(EXIT_FAILURE, _summary(f"TIMEOUT after {timeout_sim_s:g} s of simulation", observation))
    return None


def _summary(headline: str, observation: RunObservation) -> str:
    return (
        f"ltl_launch: {headline}: task {observation.task!r}, sim time {observation.sim_time_s:.3f} s, "
        f"real-time factor {observation.real_time_factor:.3f}, planner {observation.planner_state or 'silent'}, "
        f"monitor {observation.verdict or 'silent'} (automaton state {observation.automaton_state}, "
        f"level {observation.level}), planned steps {observation.num_steps}, "
        f"missed commands {observation.missed_commands}"
    )
