"""Switching to a new plan mid-walk, at the next step boundary (issue 7: task preempted mid-walk).

``ReplanningWalkingController.replace_plan(plan)`` queues ``plan``; the controller keeps walking
the current plan until the next touchdown of ``plan.footsteps[1].foot`` (the new plan's stance
foot), and from the next tick walks ``plan``: its time is set so that this touchdown is
``plan.footsteps[1].touchdown_time_s`` (the end of the new plan's initial double support), so
single support on the new stance foot continues without a pause and the swing foot heads for
``plan.footsteps[2]``. Everything the feedback has learnt (prediction bias, placement integral)
is kept; the stance and swing-start positions are the measured ones, not the plan's, so a plan
that starts a few cm from where the feet really are is absorbed by the step-to-step law.

WalkingController has no plan-switch hook of its own yet (its file is being changed by the gait
work), so this subclass extends its touchdown and tick; the switch reuses WalkingController's own
helpers (balance steps, nominal DCMs, begin-single-support).
"""

from dataclasses import dataclass

import numpy as np

from qp_controller import diagnostics as diag
from qp_controller.exceptions import PlanError
from qp_controller.foot_placement import nominal_step_dcms, omega
from qp_controller.plan import WalkingPlan
from qp_controller.walking_controller import WalkingController, _with_balance_steps


@dataclass(frozen=True)
class PlanSwitch:
    """One plan switch: simulator time of the touchdown it happened at [s], planned steps of the
    old plan completed by then, and how many touchdowns had been recorded (index of the first
    touchdown that belongs to the new plan)."""

    time_s: float
    old_plan_steps_completed: int
    first_new_touchdown_index: int


class ReplanningWalkingController(WalkingController):
    """A WalkingController that accepts a replacement plan while walking (module docstring)."""

    def reset(self, plan: WalkingPlan, observation) -> None:
        """WalkingController.reset; forgets any queued plan and past switches."""
        super().reset(plan, observation)
        self._pending_plan: WalkingPlan | None = None
        self._switch_time_s: float | None = None
        self.switches: list[PlanSwitch] = []

    def replace_plan(self, plan: WalkingPlan) -> None:
        """Walk ``plan`` from the next touchdown of ``plan.footsteps[1].foot`` (module docstring).
        A plan queued earlier and not yet switched to is dropped."""
        if self._plan is None:
            raise PlanError("replace_plan() before reset(); give the first plan to reset()")
        self._pending_plan = plan

    @property
    def pending_plan(self) -> WalkingPlan | None:
        """The plan waiting for its step boundary (None when none is queued)."""
        return self._pending_plan

    def compute(self, observation):
        """WalkingController.compute, switching to the queued plan first when its touchdown was
        on the previous tick (so that no tick mixes the two plans' times)."""
        if self._switch_time_s is not None:
            self._switch(self._switch_time_s)
            self._switch_time_s = None
        return super().compute(observation)

    def _touchdown(self, terms, swing_foot, t):
        super()._touchdown(terms, swing_foot, t)
        pending = self._pending_plan
        walking = self._phase in (diag.PHASE_SINGLE_SUPPORT_LEFT, diag.PHASE_SINGLE_SUPPORT_RIGHT)
        if pending is not None and walking and pending.footsteps[1].foot == swing_foot:
            self._switch_time_s = t + self._plan_start_s  # simulator time of this touchdown

    def _switch(self, touchdown_time_s: float) -> None:
        plan = self._pending_plan
        self._pending_plan = None
        self.switches.append(PlanSwitch(touchdown_time_s, self.steps_completed, len(self._touchdowns)))
        cfg = self.config
        self._planned_footsteps = len(plan.footsteps)
        walked = _with_balance_steps(plan, cfg.balance_steps, cfg.balance_step_duration_s)
        self._plan = walked
        t_new = plan.footsteps[1].touchdown_time_s
        self._plan_start_s = touchdown_time_s - t_new
        self._steps_completed = 0
        self._step_index = 2
        self._w = omega(walked.com_height_m)
        steps = walked.footsteps
        xy = np.array([s.position_in_world[:2] for s in steps])
        durations = np.array(
            [steps[k + 1].touchdown_time_s - steps[k].touchdown_time_s for k in range(len(steps) - 1)] + [1.0]
        )
        durations[0] = durations[1]
        if not walked.final_capture_step:
            xy = np.vstack([xy, 2 * xy[-1] - xy[-3]])
            durations = np.append(durations, durations[-2])
        self._nominal_dcm = nominal_step_dcms(xy, durations, walked.com_height_m)
        self._last_prediction = None
        self._begin_single_support(t_new)
