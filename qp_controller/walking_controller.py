"""WalkingController: the gait state machine around build_qp / solve_qp (paper Sec. VI, VII-B).

Lifecycle: ``reset(plan, observation)`` enters the stop state, held for ``stop_ticks`` ticks
while the safe command is sent; then the initial double support, alternating single supports,
and "done" in a final double support once the last step has touched down. ``compute`` returns
joint torques by name and a ControllerDiagnostics every tick; ``stop()`` re-enters the stop state.

One tick of ``compute``: the model terms; the measured LIP state (qp_controller.gait.lip_state);
the step clock advanced (qp_controller.gait.step_clock: lift-off, touchdown), with the foothold
guards at lift-off and the learnt corrections at touchdown (qp_controller.gait.step_adaptation);
in single support the swing target and step timing adapted and the swing sampled
(qp_controller.gait.step_swing); then the references, a pure function of that state
(qp_controller.tick_references), the QP (eq. 15) and its solve. This class holds the state between
ticks and the plan replacement; the configuration is qp_controller.controller_config.

Plan replacement: ``replace_plan(plan)`` queues a plan that takes over at a step boundary (the
next touchdown of its stance foot); ``step_boundary_ahead`` predicts where the robot will stand at
an upcoming touchdown, the start a planner needs for such a plan (qp_controller.gait.step_boundary,
qp_controller.plan_replacement, docs/preemption.md).

Safe command (sent in the stop state and whenever the QP has no usable solution): joint PD to
the posture held when the safe command began (Kp = 150 N m/rad, Kd = 8 N m s/rad), clipped to
the torque limits; zero torque when the measured state is not finite. Never NaN.
"""

import time
from dataclasses import replace

import numpy as np
import pinocchio as pin

from qp_controller import diagnostics as diag
from qp_controller.build import build_qp
from qp_controller.controller_config import ControllerConfig
from qp_controller.delay_compensation import predicted_state
from qp_controller.diagnostics import ControllerDiagnostics
from qp_controller.exceptions import PlanError, StateError
from qp_controller.foot_placement import GuardedFoothold
from qp_controller.gait.lip_state import measure_lip_state, unmeasured_lip_state
from qp_controller.gait.step_adaptation import (
    adapt_swing_target,
    corrections_at_touchdown,
    guarded_step_nominal,
    no_corrections,
)
from qp_controller.gait.step_boundary import check_switch_touchdown, step_boundary_ahead
from qp_controller.gait.step_clock import StepClock, stopped_clock
from qp_controller.gait.step_swing import StepSwing
from qp_controller.gait.touchdown import touchdown_accepted
from qp_controller.gait.walked_plan import WalkedPlan, walked_plan
from qp_controller.model_terms import ModelTerms, compute_model_terms, state_from_observation
from qp_controller.plan import FEET, WalkingPlan
from qp_controller.plan_replacement import PlanSwitch, StepBoundary
from qp_controller.robot_model import RobotModel
from qp_controller.solve import ProxQpSolver, solve_qp
from qp_controller.step_report import TouchdownRecord
from qp_controller.swing_trajectory import SwingSample
from qp_controller.tick_references import TickState, tick_references
from sim_bridge.observation import Observation

# ControllerConfig is re-exported: callers build the controller and its configuration from this module.
# state_from_observation, compute_model_terms, build_qp and solve_qp are called through this module's
# names: bench.tick_bench times the tick's stages by swapping them.
__all__ = ["ControllerConfig", "WalkingController"]


class WalkingController:
    """Tracks a WalkingPlan with the QP of eq. (15); see the module docstring."""

    def __init__(self, robot: RobotModel, config: ControllerConfig = ControllerConfig(), solver=None) -> None:
        """``solver``: what solve_qp solves with (``solve(problem)``, ``reset()``, ``settings``, like
        qp_controller.solve.ProxQpSolver); None builds a ProxQpSolver with ``config.solver``. Tests
        pass a fault-injecting wrapper here (bench.fault_injection)."""
        self.robot = robot
        self.config = config
        self._data = robot.model.createData()
        self._momentum_data = robot.model.createData()
        self._solver = ProxQpSolver(config.solver) if solver is None else solver
        self._walked: WalkedPlan | None = None
        self._clock = StepClock(phase=diag.PHASE_STOP, stance_foot=FEET[1], stop_ticks_left=config.stop_ticks)
        self._pending_plan: WalkingPlan | None = None
        self._pending_touchdown_index: int | None = None
        self._switch_time_s: float | None = None
        self._switches: list[PlanSwitch] = []
        self._safe_count = 0
        self._safe_posture: np.ndarray | None = None
        self._previous_torques = np.zeros(robot.n_actuated)
        # The QP's generalised accelerations of the last solved tick (delay compensation); None: none.
        self._previous_accelerations: np.ndarray | None = None
        self._steps_completed = 0
        self._touchdowns: list[np.ndarray] = []

    # ------------------------------------------------------------------ public API
    @property
    def phase(self) -> str:
        """Current gait phase (one of the PHASE_* names in qp_controller.diagnostics)."""
        return self._reported_phase()

    def _reported_phase(self) -> str:
        phase = self._clock.phase
        if self._walked is not None and phase not in (diag.PHASE_STOP, diag.PHASE_FALLEN):
            if self._steps_completed >= self._walked.planned_footsteps - 2:
                return diag.PHASE_DONE
        return phase

    @property
    def steps_completed(self) -> int:
        """Planned steps completed since reset (balance steps after the plan are not counted)."""
        return min(self._steps_completed, self._walked.planned_footsteps - 2)

    @property
    def balance_steps_taken(self) -> int:
        """Steps in place taken after the plan's last footstep."""
        return max(self._steps_completed - (self._walked.planned_footsteps - 2), 0)

    @property
    def touchdown_positions_in_world(self) -> list[np.ndarray]:
        """Actual foot positions at each completed touchdown [m]."""
        return list(self._touchdowns)

    def reset(self, plan: WalkingPlan, observation: Observation) -> None:
        """Load ``plan`` and enter the stop state; plan time 0 is the end of the stop state.

        After the plan's last footstep the controller keeps stepping in place (``balance_steps``
        steps, then a capture): a point-footed biped cannot stand still, so stepping is how it
        stays up once the plan is done. ``phase`` reports "done" from the last planned touchdown.
        """
        cfg = self.config
        self._walked = walked_plan(plan, cfg.balance_steps, cfg.balance_step_duration_s)
        steps = self._walked.footsteps
        self._clock = stopped_clock(steps, cfg.stop_ticks)
        self._pending_plan = None
        self._pending_touchdown_index = None
        self._switch_time_s = None
        self._switches = []
        self._safe_count = 0
        self._safe_posture = None
        self._solver.reset()
        self._previous_torques = np.zeros(self.robot.n_actuated)
        self._previous_accelerations = None
        self._steps_completed = 0
        self._touchdowns = []
        self._touchdown_records: list[TouchdownRecord] = []
        self._placement_errors: list[float] = []
        self._plan_start_s = observation.time_s + cfg.stop_ticks * cfg.time_step_s
        self._corrections = no_corrections()
        self._guarded: list[tuple[int, GuardedFoothold]] = []
        self._nominal: GuardedFoothold | None = None
        self._swing: StepSwing | None = None
        self._lip = unmeasured_lip_state()
        self._stance_position = np.array(steps[1].position_in_world, dtype=float)
        self._other_position = np.array(steps[0].position_in_world, dtype=float)
        self._swing_start = self._other_position.copy()
        self._swing_target = self._other_position.copy()
        self._com_height_start = float(observation.com_position_in_world[2] - self._stance_position[2])

    # ------------------------------------------------------------------ plan replacement
    def replace_plan(self, plan: WalkingPlan, touchdown_index: int | None = None) -> None:
        """Walk ``plan`` from a step boundary (qp_controller.plan_replacement): the next touchdown
        of ``plan.footsteps[1].foot``, or the touchdown numbered ``touchdown_index`` (as in
        StepBoundary.touchdown_index) when given. A plan queued earlier and not yet switched to is
        dropped.

        With a double support between steps (``step_double_support_s`` > 0) the switch touchdown's
        double support is held on the current plan (same feet, same stance) and the new plan takes
        over at its lift-off, its time set as without one (the touchdown is footsteps[1]'s time).

        Raises:
            PlanError: no plan loaded yet (give the first one to reset()), a switch under way (the
                double support after the switch touchdown), or ``touchdown_index`` has passed, is
                not a touchdown of ``plan.footsteps[1].foot``, or is not one after which the current
                plan is still walking.
        """
        if self._walked is None:
            raise PlanError("replace_plan() before reset(); give the first plan to reset()")
        if self._switch_time_s is not None:
            raise PlanError(
                f"replace_plan() while the switch at the touchdown of t = {self._switch_time_s:.3f} s is under way "
                f"(its double support of step_double_support_s = {self.config.step_double_support_s} s); "
                "plan from a step boundary of the new plan (step_boundary_ahead after its lift-off)"
            )
        if touchdown_index is not None:
            check_switch_touchdown(self._walked, self._clock, len(self._touchdowns), plan, touchdown_index)
        self._pending_plan = plan
        self._pending_touchdown_index = touchdown_index

    @property
    def pending_plan(self) -> WalkingPlan | None:
        """The plan waiting for its step boundary (None when none is queued)."""
        return self._pending_plan

    @property
    def switches(self) -> list[PlanSwitch]:
        """The plan switches since reset, oldest first."""
        return list(self._switches)

    def touchdown_records_since(self, count: int) -> list[TouchdownRecord]:
        """The TouchdownRecord of every touchdown after the first ``count`` since reset (per-step evidence,
        qp_controller.step_report)."""
        return self._touchdown_records[count:] if self._walked is not None else []

    @property
    def touchdown_count(self) -> int:
        """Touchdowns since reset [-] (StepBoundary.touchdown_index of the last one)."""
        return len(self._touchdowns) if self._walked is not None else 0

    @property
    def guarded_footholds(self) -> list[tuple[int, GuardedFoothold]]:
        """(plan footstep index, guard result) of every step whose planned foothold was moved or had
        no admissible point near it, since reset (indices of the plan walked at the time)."""
        return list(self._guarded)

    def step_boundary_ahead(self, time_s: float, lead_s: float = 0.0) -> StepBoundary | None:
        """The first upcoming touchdown expected at or after simulator time ``time_s + lead_s`` [s]
        after which the current plan is still walking (so a plan can take over there), or None
        (no plan, stop state after stop(), fallen, no such touchdown left, or a switch under way:
        the new plan's boundaries come from its lift-off on); see
        qp_controller.gait.step_boundary.step_boundary_ahead for the footholds it predicts."""
        if self._walked is None or self._switch_time_s is not None:
            return None
        return step_boundary_ahead(self.config, self._walked, self._clock, self._plan_start_s, len(self._touchdowns),
                                   self._stance_position, self._swing_target, self._lip, self._corrections, time_s,
                                   lead_s)

    def _queue_switch_if_due(self, landed_foot: str, t: float) -> None:
        """At a touchdown while walking: switch to the pending plan if this is its boundary, on the
        next tick (single support) or at the lift-off after this touchdown's double support."""
        pending = self._pending_plan
        if pending is None or not (self._clock.in_single_support or self._clock.between_steps):
            return
        if self._pending_touchdown_index is None:
            due = pending.footsteps[1].foot == landed_foot
        else:
            due = self._pending_touchdown_index == len(self._touchdowns)
        if due:
            self._switch_time_s = t + self._plan_start_s  # simulator time of this touchdown

    def _switch(self, touchdown_time_s: float, lift_off_time_s: float | None = None) -> None:
        """Walk the pending plan from its touchdown at simulator time ``touchdown_time_s`` [s] on, in
        single support: from that touchdown, or, after a double support between steps, from the
        lift-off at simulator time ``lift_off_time_s`` [s] (the step still begins at the touchdown)."""
        plan = self._pending_plan
        self._pending_plan = None
        self._pending_touchdown_index = None
        stance_offset_m = float(np.linalg.norm(self._stance_position - plan.footsteps[1].position_in_world))
        other_offset_m = float(np.linalg.norm(self._other_position - plan.footsteps[0].position_in_world))
        self._switches.append(PlanSwitch(touchdown_time_s, self.steps_completed, len(self._touchdowns),
                                         stance_offset_m, other_offset_m))
        self._walked = walked_plan(plan, self.config.balance_steps, self.config.balance_step_duration_s)
        t_new = plan.footsteps[1].touchdown_time_s
        self._plan_start_s = touchdown_time_s - t_new
        self._steps_completed = 0
        self._corrections = replace(self._corrections, last_prediction_in_world=None)
        if lift_off_time_s is None:
            self._clock = replace(self._clock, step_index=2).lifted_off(t_new)
        else:
            self._clock = replace(self._clock, step_index=2, step_start_s=t_new).lifted_off(
                lift_off_time_s - self._plan_start_s, keep_step_start=True)
        self._start_swing()

    # ------------------------------------------------------------------ stop, fall, safe command
    def stop(self) -> None:
        """Enter the stop state (safe command) from any state; leave it only through reset()."""
        self._clock = self._clock.stopped()

    def safe_command(self, observation: Observation) -> dict[str, float]:
        """The documented safe command (module docstring) for ``observation`` [N m by joint name]; never NaN."""
        names = self.robot.joint_names
        q = np.array([observation.joint_positions_rad.get(n, np.nan) for n in names])
        qd = np.array([observation.joint_velocities_rad_s.get(n, np.nan) for n in names])
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            return {name: 0.0 for name in names}
        if self._safe_posture is None:
            self._safe_posture = q.copy()
        tau = self.config.safe_kp * (self._safe_posture - q) - self.config.safe_kd * qd
        tau = np.clip(tau, -self.robot.effort_limit_nm, self.robot.effort_limit_nm)
        return {name: float(value) for name, value in zip(names, tau)}

    def mark_fallen(self) -> None:
        """Record that the simulator judged the robot fallen; the safe command is sent from now on."""
        self._clock = self._clock.fallen()

    # ------------------------------------------------------------------ the tick
    def compute(self, observation: Observation) -> tuple[dict[str, float], ControllerDiagnostics]:
        """One 1 ms tick: model update, gait state advanced, references, QP build (eq. 15), ProxSuite
        solve; torques [N m] by joint name and the tick's diagnostics."""
        start = time.perf_counter()
        if self._walked is None:
            raise StateError("plan", None)
        if self._switch_time_s is not None and self._clock.in_single_support:
            # The pending plan's touchdown was on the previous tick: no tick mixes the two plans' clocks.
            self._switch(self._switch_time_s)
            self._switch_time_s = None
        if self._clock.phase in (diag.PHASE_STOP, diag.PHASE_FALLEN):
            self._clock = self._clock.stop_ticked()
            if self._clock.phase in (diag.PHASE_STOP, diag.PHASE_FALLEN):
                return self._safe(observation, start, "not_run")
        try:
            state = state_from_observation(self.robot, observation)
        except StateError:
            return self._safe(observation, start, "not_finite")
        delay_ticks = self.config.actuation_delay_ticks
        # The time and state the command acts at: the measured ones with no actuation delay.
        acting_time_s = observation.time_s + delay_ticks * self.config.time_step_s
        state = predicted_state(self.robot.model, state, self._previous_accelerations, self.config.time_step_s,
                                delay_ticks)
        terms = compute_model_terms(self.robot, self._data, state)
        t = acting_time_s - self._plan_start_s
        if self._switch_time_s is not None and self._clock.lift_off_due(self._walked.footsteps, t):
            # The switch touchdown's double support ends: the new plan lifts the other foot off.
            self._switch(self._switch_time_s, acting_time_s)
            self._switch_time_s = None
            t = acting_time_s - self._plan_start_s
        momentum = pin.computeCentroidalMomentum(self.robot.model, self._momentum_data, state.q, state.v)
        self._lip = measure_lip_state(terms.com_in_world, terms.com_velocity_in_world, np.array(momentum.angular),
                                      self.robot.total_mass_kg, float(self._stance_position[2]),
                                      self.config.use_angular_momentum)
        self._advance_gait(observation, terms, t)
        steps = self._walked.footsteps
        # The CoM height blends over the step duration scheduled before this tick's timing adaptation.
        blend_duration_s = self._clock.step_duration_s(steps) if self._clock.in_single_support else None
        swing = self._swing_sample(t) if self._clock.in_single_support else None
        tick = tick_references(self.config, self.robot.joint_names, terms, TickState(
            t, self._clock, self._walked, self._lip, self._stance_position, self._other_position,
            self._com_height_start, swing, blend_duration_s, self._previous_torques,
        ))
        errors = (tick.com_position_error_in_world, tick.com_velocity_error_in_world, tick.swing_foot_error_m)
        problem = build_qp(self.robot, terms, tick.references, tick.weights)
        solution = solve_qp(problem, self._solver)
        if not solution.found:
            return self._safe(observation, start, solution.status, solution.solve_time_s, solution.iterations, errors)
        self._safe_posture = None
        self._previous_accelerations = solution.x[problem.layout.accelerations].copy()
        tau = solution.x[problem.layout.torques]
        self._previous_torques = tau.copy()
        torques = {name: float(value) for name, value in zip(self.robot.joint_names, tau)}
        return torques, self._diagnostics(
            observation, start, solution.status, solution.solve_time_s, solution.iterations, False, errors
        )

    def _advance_gait(self, observation: Observation, terms: ModelTerms, t: float) -> None:
        """The step clock's transitions at plan time ``t`` [s]: the end of a double support, then a
        touchdown of the swing foot (touchdown_accepted)."""
        steps = self._walked.footsteps
        if self._clock.lift_off_due(steps, t):
            self._clock = self._clock.lifted_off(t, keep_step_start=self._clock.step_index > 2)
            self._start_swing()
        if self._clock.in_single_support:
            cfg = self.config
            foot = self._clock.swing_foot
            if touchdown_accepted(observation.foot_contacts[foot].in_contact, self._clock.step_fraction(steps, t),
                                  float(terms.foot_positions_in_world[foot][2]), float(self._swing_target[2]),
                                  cfg.touchdown_min_phase, cfg.touchdown_level_tolerance_m):
                self._touchdown(terms, foot, t)

    def _start_swing(self) -> None:
        """At lift-off: the swing from the other foot towards the clock's footstep, and that footstep's
        guarded nominal (recorded when the guards moved it or found no admissible point)."""
        k = self._clock.step_index
        self._swing_start = self._other_position.copy()
        self._swing_target = np.array(self._walked.footsteps[k].position_in_world, dtype=float)
        self._swing = StepSwing(self.config, self._walked.plan.terrain_height_m, self._swing_start, self._swing_target)
        self._nominal = guarded_step_nominal(self.config, self._walked, k, self._stance_position[:2])
        if self._nominal.moved_m > 0.0 or not self._nominal.found:
            self._guarded.append((k, self._nominal))

    def _touchdown(self, terms: ModelTerms, foot: str, t: float) -> None:
        """``foot`` landed at plan time ``t`` [s]: record it, learn from it, and move the clock on."""
        walked = self._walked
        steps = walked.footsteps
        k = self._clock.step_index
        landed = terms.foot_positions_in_world[foot].copy()
        self._touchdowns.append(landed)
        self._touchdown_records.append(TouchdownRecord(
            len(self._touchdowns), self._plan_start_s + t, foot, k, k < walked.planned_footsteps,
            np.array(steps[k].position_in_world, dtype=float), landed.copy(), self._stance_position.copy(),
            self._swing_start.copy(), self._lip.dcm_in_world - walked.nominal_dcm_in_world[k],
        ))
        self._placement_errors.append(float(np.linalg.norm(landed - steps[k].position_in_world)))
        self._corrections = corrections_at_touchdown(self.config, walked, self._corrections, k, foot,
                                                     self._lip.dcm_in_world)
        self._steps_completed += 1
        self._com_height_start = float(terms.com_in_world[2] - landed[2])
        self._other_position = self._stance_position
        self._stance_position = landed
        self._clock = self._clock.touched_down(t, foot, len(steps), self.config.step_double_support_s)
        if self._clock.in_single_support:
            self._start_swing()
        self._queue_switch_if_due(foot, t)

    def _swing_sample(self, t: float) -> SwingSample:
        """The swing target and step timing adapted at plan time ``t`` [s], then the swing reference
        sampled: from lift-off (after the step's double support, if any) to the scheduled touchdown."""
        adapted = adapt_swing_target(self.config, self._walked, self._clock, self._stance_position[:2], self._nominal,
                                     self._lip, self._corrections, t, self._swing_target)
        self._clock, self._corrections = adapted.clock, adapted.corrections
        self._swing_target = adapted.target_in_world
        clock = self._clock
        elapsed = t - clock.step_start_s
        duration = clock.step_duration_s(self._walked.footsteps)
        lift_off_delay = clock.lift_off_s - clock.step_start_s
        return self._swing.sample(self._swing_target, elapsed - lift_off_delay, duration - lift_off_delay)

    def _safe(self, observation, start, status, solve_time=0.0, iterations=0, errors=None):
        torques = self.safe_command(observation)
        self._previous_accelerations = None
        if self._clock.phase != diag.PHASE_STOP:
            self._safe_count += 1
        self._previous_torques = np.array([torques[n] for n in self.robot.joint_names])
        return torques, self._diagnostics(observation, start, status, solve_time, iterations, True, errors)

    def _diagnostics(self, observation, start, status, solve_time, iterations, safe, errors):
        com_error, vel_error, swing_error = errors if errors is not None else (np.zeros(3), np.zeros(3), 0.0)
        return ControllerDiagnostics(
            time_s=observation.time_s,
            qp_solve_time_s=solve_time,
            tick_compute_time_s=time.perf_counter() - start,
            qp_iterations=iterations,
            solver_status=status,
            safe_command_active=safe,
            safe_command_count=self._safe_count,
            com_position_error=com_error,
            com_velocity_error=vel_error,
            swing_foot_error_m=swing_error,
            foot_placement_error_m=self._placement_errors[-1] if self._placement_errors else 0.0,
            step_index=self._clock.step_index,
            steps_completed=self.steps_completed,
            phase=self._reported_phase(),
        )
