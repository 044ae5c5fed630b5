"""Translate the A* planner's result (ltl_planner.planner.plan) into a PlanOutcome, once.

The only place that knows the planner's result layout; the node and the messages see PlanOutcome.
"""

import numpy as np

from ltl_planner.plan_outcome import FAILED, INFEASIBLE, SUCCEEDED, ComSamples, PlannedStep, PlanOutcome

# Planner statuses -> PlannerStatus states.
_STATES = {"succeeded": SUCCEEDED, "success": SUCCEEDED, "found": SUCCEEDED, "infeasible": INFEASIBLE,
           "no_plan": INFEASIBLE, "failed": FAILED, "timeout": FAILED}


def outcome_from_planner_result(job_id: int, task: str, result) -> PlanOutcome:
    """PlanOutcome of one planner result (``.status``, ``.cost``, ``.expanded_nodes``,
    ``.planning_time_s``, ``.footsteps``, ``.com``, ``.automaton_states``)."""
    status = str(getattr(result, "status", "failed")).lower()
    state = _STATES.get(status, status)
    detail = str(getattr(result, "detail", "") or getattr(result, "reason", "") or "")
    steps = tuple(_planned_step(step) for step in (getattr(result, "footsteps", None) or ()))
    com = _com_samples(getattr(result, "com", None)) if state == SUCCEEDED else ComSamples.empty()
    cost = float(getattr(result, "cost", float("inf")))
    if state == SUCCEEDED and not detail:
        detail = f"plan of {max(0, len(steps) - 1)} steps, cost {cost:.2f}"
    automaton_states = getattr(result, "automaton_states", 0)
    return PlanOutcome(
        job_id=job_id,
        task=task,
        state=state,
        detail=detail,
        cost=cost,
        expanded_nodes=int(getattr(result, "expanded_nodes", 0)),
        planning_time_s=float(getattr(result, "planning_time_s", 0.0)),
        steps=steps if state == SUCCEEDED else (),
        com=com,
        automaton_states=int(automaton_states if isinstance(automaton_states, (int, np.integer)) else len(automaton_states)),
    )


def _planned_step(step) -> PlannedStep:
    position = np.asarray(getattr(step, "position_in_world"), dtype=float).reshape(-1)
    if position.size == 2:
        position = np.array([position[0], position[1], 0.0])
    foot = getattr(step, "foot", 0)
    if isinstance(foot, str):
        foot = 0 if foot.lower().startswith("l") else 1
    return PlannedStep(
        position_in_world=tuple(float(v) for v in position[:3]),
        heading_rad=float(getattr(step, "heading_rad", 0.0)),
        foot=int(foot),
        start_time_s=float(getattr(step, "start_time_s", 0.0)),
        switch_time_s=float(getattr(step, "switch_time_s", 0.0)),
        end_time_s=float(getattr(step, "end_time_s", 0.0)),
        automaton_state=int(getattr(step, "automaton_state", 0)),
    )


def _com_samples(com) -> ComSamples:
    if com is None:
        return ComSamples.empty()
    rows = np.asarray(com, dtype=float)
    # N x 7 (t, x, y, z, vx, vy, vz), or wider with (ax, ay, az, step_index, automaton_state).
    if rows.ndim != 2 or rows.shape[0] == 0 or rows.shape[1] < 7:
        return ComSamples.empty()
    count = rows.shape[0]
    acceleration = rows[:, 7:10] if rows.shape[1] >= 10 else np.gradient(rows[:, 4:7], rows[:, 0], axis=0) if count > 1 else np.zeros((count, 3))
    step_index = rows[:, 10].astype(np.int64) if rows.shape[1] >= 11 else np.zeros(count, dtype=np.int64)
    automaton_state = rows[:, 11].astype(np.int64) if rows.shape[1] >= 12 else np.zeros(count, dtype=np.int64)
    period = float(np.median(np.diff(rows[:, 0]))) if count > 1 else 0.0
    return ComSamples(period, rows[:, 0].copy(), rows[:, 1:4].copy(), rows[:, 4:7].copy(), acceleration,
                      step_index, automaton_state)
