"""One task in, one PlanOutcome out: validate the formula against the environment, then plan.

Runs inside the planning worker process (ltl_planner.planning_worker). Every way a task can fail
becomes a PlanOutcome with a state and a detail that names the problem and the fix:

- not LTL (LtlSyntaxError)                      -> rejected, with the column;
- too large to translate (TranslationLimitError) -> rejected, with the limit;
- propositions the environment does not define  -> rejected, naming them and the known ones;
- no finite trace satisfies it                  -> infeasible;
- the A* search finds no plan                   -> infeasible, with the planner's reason.
"""

import re
import time

from ltl_planner.automaton import AutomatonError, LtlSyntaxError, propositions_of, translate
from ltl_planner.environment.environment import Environment
from ltl_planner.exceptions import LtlPlannerError
from ltl_planner.plan_outcome import FAILED, INFEASIBLE, REJECTED, SUCCEEDED, PlanOutcome
from ltl_planner.planner import plan
from ltl_planner.planner_result_adapter import outcome_from_planner_result


def _glued_operator_note(task: str, unknown: list) -> str:
    # Spot syntax reads `Xray` as X ray: a user who meant a proposition `Xray` needs to know why the
    # message names `ray`.
    notes = []
    for name in unknown:
        match = re.search(r"(?<![A-Za-z0-9_])([FGX]+)" + re.escape(name) + r"(?![A-Za-z0-9_])", task)
        if match:
            glued = match.group(0)
            notes.append(f"'{glued}' reads as {' '.join(match.group(1))} {name}")
    if not notes:
        return ""
    return f" ({'; '.join(notes)}: F, G and X glue to the name that follows)"


class TaskSolver:
    """Holds the loaded environment and planner settings shared by every task of a worker.

    Args:
        environment_path: environment YAML file.
        scenario: keyframe selection scenario (paper Sec. VI, scn. 1/2).
        heuristic: A* heuristic name (paper Sec. V).
    """

    def __init__(self, environment_path: str, scenario: str, heuristic: str, timeout_s: float = 60.0,
                 footholds=None):
        self.environment = Environment.from_yaml(environment_path)
        # The robot's FootholdModel (ltl_planner.environment.footholds); None: the paper's contact point.
        self.footholds = footholds
        self.scenario = scenario
        self.heuristic = heuristic
        self.timeout_s = timeout_s

    def solve(self, job_id: int, task: str, should_stop=None) -> PlanOutcome:
        """Answer one task (never raises for a bad task: the answer says what is wrong).

        ``should_stop()``, polled by the A* search, cancels it when it returns True.
        """
        started = time.perf_counter()

        def answer(state: str, detail: str, **fields) -> PlanOutcome:
            return PlanOutcome(job_id, task, state, detail, planning_time_s=time.perf_counter() - started, **fields)

        if not task.strip():
            return answer(REJECTED, "the task is empty; fix: send an LTL formula such as \"F red & G !obstacle\"")
        # Names are checked on the parse, before the translation: a task over names this world
        # does not define is answered at once, however long its automaton would take to build.
        try:
            names = propositions_of(task)
        except LtlSyntaxError as error:
            return answer(REJECTED, f"syntax error at column {error.column}: {error}")
        except AutomatonError as error:
            return answer(REJECTED, f"cannot translate the task: {error}")
        known = tuple(self.environment.propositions)
        unknown = [name for name in names if name not in known]
        if unknown:
            return answer(
                REJECTED,
                f"unknown propositions {', '.join(unknown)}: environment '{self.environment.name}' defines "
                f"{', '.join(known)}; fix: use only these names{_glued_operator_note(task, unknown)}",
            )
        try:
            dfa = translate(task)
        except AutomatonError as error:
            return answer(REJECTED, f"cannot translate the task: {error}")
        if dfa.is_unsatisfiable:
            return answer(
                INFEASIBLE, "no trace satisfies the task (its automaton's initial state is a sink)",
                automaton_states=dfa.num_states,
            )

        try:
            result = plan(self.environment, dfa, scenario=self.scenario, heuristic=self.heuristic,
                          timeout_s=self.timeout_s, should_stop=should_stop, footholds=self.footholds)
        except LtlPlannerError as error:
            return answer(FAILED, f"planner error: {error}", automaton_states=dfa.num_states)
        outcome = outcome_from_planner_result(job_id, task, result)
        if outcome.state not in (SUCCEEDED, INFEASIBLE, FAILED):
            return answer(FAILED, f"planner returned the unknown status {outcome.state!r}")
        return outcome
