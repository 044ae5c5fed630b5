"""Switching to a new plan mid-walk, at a step boundary (a task preempted mid-walk).

``WalkingController.replace_plan(plan)`` queues ``plan``; the controller keeps walking the current
plan until the next touchdown of ``plan.footsteps[1].foot`` (the new plan's stance foot), or the
touchdown numbered ``touchdown_index`` when one is given, and from the next tick walks ``plan``:
its time is set so that this touchdown is ``plan.footsteps[1].touchdown_time_s`` (the end of the
new plan's initial double support), so single support on the new stance foot continues without a
pause and the swing foot heads for ``plan.footsteps[2]``; with a double support between steps
(``step_double_support_s``) that touchdown's double support is held on the current plan and the
swing starts at its lift-off (no step boundary is predicted, nor another plan taken, meanwhile).
Everything the feedback has learnt (prediction bias, placement integral) is kept; the stance and
swing-start positions are the measured ones, not the plan's, so a plan that starts a few cm from
where the feet really are is absorbed by the step-to-step law.

``WalkingController.step_boundary_ahead(time_s, lead_s)`` says where the robot will stand at the
first touchdown at least ``lead_s`` from now: the start a planner needs for a plan that is to take
over there (docs/preemption.md).

This module holds the plain records of both; the logic lives in WalkingController.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PlanSwitch:
    """One plan switch.

    Attributes:
        time_s: simulator time of the touchdown it happened at [s].
        old_plan_steps_completed: planned steps of the old plan completed by then [-].
        first_new_touchdown_index: how many touchdowns had been recorded (index into
            ``touchdown_positions_in_world`` of the first touchdown that belongs to the new plan) [-].
        stance_offset_m: distance from the new plan's footsteps[1] to the measured stance foot [m].
        other_offset_m: distance from the new plan's footsteps[0] to the other foot's measured
            last touchdown [m].
    """

    time_s: float
    old_plan_steps_completed: int
    first_new_touchdown_index: int
    stance_offset_m: float = 0.0
    other_offset_m: float = 0.0


@dataclass(frozen=True)
class StepBoundary:
    """Where the robot will stand at one upcoming touchdown, as the controller predicts it now.

    Attributes:
        touchdown_index: touchdowns since reset counting this one (1: the walk's first step) [-].
        time_s: expected simulator time of the touchdown [s].
        foot: the foot that touches down (a name in qp_controller.plan.FEET); the stance foot after.
        position_in_world: its predicted sphere-centre position [m] (the current swing target for
            the next touchdown, the planned foothold for later ones).
        other_position_in_world: sphere-centre position of the other foot, on the ground then [m].
        heading_rad: planned heading on the new stance foot [rad].
        com_height_m: the plan's nominal CoM height above the stance foot [m].
        com_speed_mps: planned CoM speed along the heading in mid-stance on that foot [m/s].
    """

    touchdown_index: int
    time_s: float
    foot: str
    position_in_world: np.ndarray
    other_position_in_world: np.ndarray
    heading_rad: float
    com_height_m: float
    com_speed_mps: float

