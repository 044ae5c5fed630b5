"""Translate ltl_planner.planner.PlanResult into a PlanOutcome, once.

The only place that knows the planner's result layout (docs/planner.md): ``footsteps`` are
(x, y, z, heading) of p_0..p_K, ``steps`` the K PlannedStepInfo of steps 0..K-1 (foot, t_k,
zeta_k, t_{k+1}), ``com`` (N, 7) rows (t, x, y, z, vx, vy, vz) with ``com_acceleration``,
``com_step_index`` and ``com_automaton_states`` beside it.
"""

import numpy as np

from ltl_planner.plan_outcome import FAILED, INFEASIBLE, SUCCEEDED, ComSamples, PlannedStep, PlanOutcome

# PlanResult.status -> PlannerStatus.state.
_STATES = {"succeeded": SUCCEEDED, "infeasible": INFEASIBLE, "timeout": FAILED, "cancelled": FAILED}


def outcome_from_planner_result(job_id: int, task: str, result) -> PlanOutcome:
    """PlanOutcome of one PlanResult."""
    state = _STATES.get(result.status, FAILED)
    automaton_states = int(getattr(result.dfa, "num_states", 0) or 0)
    if state != SUCCEEDED:
        reason = result.reason or "no plan"
        if result.status == "timeout":
            reason = f"search stopped without a plan ({reason}); raise timeout_s or simplify the task"
        return PlanOutcome(job_id, task, state, reason, expanded_nodes=int(result.expanded_nodes),
                           planning_time_s=float(result.planning_time_s), automaton_states=automaton_states)
    steps = []
    for k, (x, y, z, heading) in enumerate(result.footsteps):
        if k < len(result.steps):
            info = result.steps[k]
            foot, start, switch, end = info.foot, info.start_time_s, info.switch_time_s, info.end_time_s
        else:
            # p_K: the final stance foot; its "step" starts when the last primitive ends.
            previous = result.steps[k - 1] if k > 0 else None
            foot = 1 - previous.foot if previous is not None else 0
            start = switch = end = previous.end_time_s if previous is not None else 0.0
        steps.append(PlannedStep((float(x), float(y), float(z)), float(heading), int(foot), float(start),
                                 float(switch), float(end), int(result.automaton_states[k])))
    com = np.asarray(result.com, dtype=float)
    samples = ComSamples(
        sample_period_s=float(result.sample_period_s),
        time_s=com[:, 0].copy(),
        position_in_world=com[:, 1:4].copy(),
        velocity_in_world=com[:, 4:7].copy(),
        acceleration_in_world=np.asarray(result.com_acceleration, dtype=float).reshape(-1, 3),
        step_index=np.asarray(result.com_step_index, dtype=np.int64),
        automaton_state=np.asarray(result.com_automaton_states, dtype=np.int64),
    )
    return PlanOutcome(
        job_id=job_id,
        task=task,
        state=SUCCEEDED,
        detail=f"plan of {len(steps) - 1} steps, cost {result.cost:.2f}, {result.expanded_nodes} nodes expanded",
        cost=float(result.cost),
        expanded_nodes=int(result.expanded_nodes),
        planning_time_s=float(result.planning_time_s),
        steps=tuple(steps),
        com=samples,
        automaton_states=automaton_states,
    )
