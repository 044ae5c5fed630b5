"""WalkingController: the gait state machine around build_qp / solve_qp (paper Sec. VI, VII-B).

Lifecycle: ``reset(plan, observation)`` enters the stop state, held for ``stop_ticks`` ticks
while the safe command is sent; then the initial double support, alternating single supports,
and "done" in a final double support once the last step has touched down. ``compute`` returns
joint torques by name and a ControllerDiagnostics every tick; ``stop()`` re-enters the stop state.

CoM reference: replanned every tick from the measured state. The horizontal CoM acceleration
asked of the QP is the LIP acceleration (g + z̈_des) / (c_z - r_z) (c - r) about the contact
point r (the stance foot, or in double support a point on the segment between the feet chosen
by DCM feedback); the height follows the plan's CoM height above the stance foot with PD
feedback. Balance comes from the foot placement law in qp_controller.foot_placement.

Plan replacement: ``replace_plan(plan)`` queues a plan that takes over at a step boundary (the
next touchdown of its stance foot); ``step_boundary_ahead`` predicts where the robot will stand at
an upcoming touchdown, the start a planner needs for such a plan (qp_controller.plan_replacement,
docs/preemption.md).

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
from qp_controller.controller_config import FOOT_RADIUS_M, ControllerConfig
from qp_controller.diagnostics import ControllerDiagnostics
from qp_controller.exceptions import PlanError, StateError
from qp_controller.foot_placement import (
    GRAVITY_M_S2,
    GuardedFoothold,
    angular_momentum_velocity,
    bisect_step_length,
    clamp_to_reach,
    guarded_nominal,
    keep_on_level,
    level_admissible,
    nominal_step_dcms,
    offset_decay_gain,
    omega,
    predict_dcm,
)
from qp_controller.gait.step_swing import StepSwing
from qp_controller.gait.touchdown import touchdown_accepted
from qp_controller.model_terms import ModelTerms, compute_model_terms, state_from_observation
from qp_controller.plan import FEET, Footstep, WalkingPlan
from qp_controller.plan_replacement import PlanSwitch, StepBoundary
from qp_controller.references import TaskReferences
from qp_controller.robot_model import RobotModel
from qp_controller.solve import ProxQpSolver, solve_qp
from qp_controller.step_report import TouchdownRecord
from sim_bridge.observation import Observation

_WALKING_PHASES = (diag.PHASE_SINGLE_SUPPORT_LEFT, diag.PHASE_SINGLE_SUPPORT_RIGHT)


def _with_balance_steps(plan: WalkingPlan, count: int, duration_s: float) -> WalkingPlan:
    """``plan`` followed by ``count`` steps in place beside the midpoint of its last two feet."""
    if count <= 0:
        return plan
    steps = list(plan.footsteps)
    last, before = steps[-1], steps[-2]
    heading = last.heading_rad
    middle = 0.5 * (np.asarray(last.position_in_world) + np.asarray(before.position_in_world))
    half_width = 0.5 * float(np.linalg.norm((np.asarray(last.position_in_world) - np.asarray(before.position_in_world))[:2]
                                             @ np.array([[-np.sin(heading)], [np.cos(heading)]])))
    half_width = float(np.clip(half_width, 0.08, 0.15))
    left = np.array([-np.sin(heading), np.cos(heading), 0.0])
    time_s = last.touchdown_time_s
    foot = last.foot
    for _ in range(count):
        foot = FEET[1] if foot == FEET[0] else FEET[0]
        side = 1.0 if foot == FEET[0] else -1.0
        position = middle + side * half_width * left
        position[2] = last.position_in_world[2] if foot == last.foot else before.position_in_world[2]
        time_s += duration_s
        steps.append(Footstep(foot, position, heading, time_s))
    return replace(plan, footsteps=tuple(steps))


def _yaw_matrix(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _unit_clamp(value: float) -> float:
    """``value`` limited to [0, 1] (plain Python: np.clip on a scalar is slow in the 1 kHz loop)."""
    return 0.0 if value < 0.0 else 1.0 if value > 1.0 else value


def _closest_on_segment(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    t = _unit_clamp(float(np.dot(point - a, d)) / max(float(np.dot(d, d)), 1e-12))
    return a + t * d


class WalkingController:
    """Tracks a WalkingPlan with the QP of eq. (15); see the module docstring."""

    def __init__(self, robot: RobotModel, config: ControllerConfig = ControllerConfig(), solver=None) -> None:
        """``solver``: what solve_qp solves with (``solve(problem)``, ``reset()``, ``settings``, like
        qp_controller.solve.ProxQpSolver); None builds a ProxQpSolver with ``config.solver``. Tests
        pass a fault-injecting wrapper here (qp_controller.fault_injection)."""
        self.robot = robot
        self.config = config
        self._data = robot.model.createData()
        self._momentum_data = robot.model.createData()
        self._solver = ProxQpSolver(config.solver) if solver is None else solver
        self._pending_plan: WalkingPlan | None = None
        self._pending_touchdown_index: int | None = None
        self._switch_time_s: float | None = None
        self._switches: list[PlanSwitch] = []
        self._plan: WalkingPlan | None = None
        self._phase = diag.PHASE_STOP
        self._stop_remaining = config.stop_ticks
        self._safe_count = 0
        self._safe_posture: np.ndarray | None = None
        self._previous_torques = np.zeros(robot.n_actuated)

    # ------------------------------------------------------------------ public API
    @property
    def phase(self) -> str:
        """Current gait phase (one of the PHASE_* names in qp_controller.diagnostics)."""
        return self._reported_phase()

    def _reported_phase(self) -> str:
        if self._plan is not None and self._phase not in (diag.PHASE_STOP, diag.PHASE_FALLEN):
            if self._steps_completed >= self._planned_footsteps - 2:
                return diag.PHASE_DONE
        return self._phase

    @property
    def steps_completed(self) -> int:
        """Planned steps completed since reset (balance steps after the plan are not counted)."""
        return min(self._steps_completed, self._planned_footsteps - 2)

    @property
    def balance_steps_taken(self) -> int:
        """Steps in place taken after the plan's last footstep."""
        return max(self._steps_completed - (self._planned_footsteps - 2), 0)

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
        self._load_plan(plan)
        plan = self._plan
        self._pending_plan = None
        self._pending_touchdown_index = None
        self._switch_time_s = None
        self._switches = []
        self._phase = diag.PHASE_STOP
        self._stop_remaining = self.config.stop_ticks
        self._safe_count = 0
        self._safe_posture = None
        self._solver.reset()
        self._previous_torques = np.zeros(self.robot.n_actuated)
        self._steps_completed = 0
        self._touchdowns: list[np.ndarray] = []
        self._touchdown_records: list[TouchdownRecord] = []
        self._placement_errors: list[float] = []
        self._step_index = 2
        self._plan_start_s = observation.time_s + self.config.stop_ticks * self.config.time_step_s
        self._step_start_s = 0.0
        self._duration_override = None
        self._swing_start_s = 0.0
        self._double_support_until_s = 0.0
        self._dcm_error_integral = np.zeros(2)
        self._prediction_bias = {foot: np.zeros(2) for foot in FEET}
        self._guarded: list[tuple[int, GuardedFoothold]] = []
        self._last_prediction = None
        self._dcm_now = np.zeros(2)
        self._com_now = np.zeros(3)
        steps = plan.footsteps
        self._stance_foot = steps[1].foot
        self._stance_position = np.array(steps[1].position_in_world, dtype=float)
        self._other_position = np.array(steps[0].position_in_world, dtype=float)
        self._swing_start = self._other_position.copy()
        self._swing_target = self._other_position.copy()
        self._com_height_start = float(observation.com_position_in_world[2] - self._stance_position[2])

    def _load_plan(self, plan: WalkingPlan) -> None:
        """Walk ``plan`` (with its balance steps) from now on: plan, LIP constant, nominal DCMs."""
        self._planned_footsteps = len(plan.footsteps)
        plan = _with_balance_steps(plan, self.config.balance_steps, self.config.balance_step_duration_s)
        self._plan = plan
        steps = plan.footsteps
        self._w = omega(plan.com_height_m)
        xy = np.array([s.position_in_world[:2] for s in steps])
        durations = np.array(
            [steps[k + 1].touchdown_time_s - steps[k].touchdown_time_s for k in range(len(steps) - 1)] + [1.0]
        )
        durations[0] = durations[1]
        if not plan.final_capture_step:
            # No capture at the end: extrapolate one more nominal step so the last DCM is not a stop.
            xy = np.vstack([xy, 2 * xy[-1] - xy[-3]])
            durations = np.append(durations, durations[-2])
        self._nominal_dcm = nominal_step_dcms(xy, durations, plan.com_height_m)

    # ------------------------------------------------------------------ plan replacement
    def replace_plan(self, plan: WalkingPlan, touchdown_index: int | None = None) -> None:
        """Walk ``plan`` from a step boundary (qp_controller.plan_replacement): the next touchdown
        of ``plan.footsteps[1].foot``, or the touchdown numbered ``touchdown_index`` (as in
        StepBoundary.touchdown_index) when given. A plan queued earlier and not yet switched to is
        dropped.

        Raises:
            PlanError: no plan loaded yet (give the first one to reset()), a controller with a
                double support between steps (``step_double_support_s`` > 0: not supported), or ``touchdown_index``
                has passed, is not a touchdown of ``plan.footsteps[1].foot``, or is not one after
                which the current plan is still walking.
        """
        if self._plan is None:
            raise PlanError("replace_plan() before reset(); give the first plan to reset()")
        if self.config.step_double_support_s > 0.0:
            raise PlanError(
                f"replace_plan() with step_double_support_s = {self.config.step_double_support_s} s: a plan switch "
                "happens at a touchdown into single support; use step_double_support_s = 0"
            )
        if touchdown_index is not None:
            done = len(self._touchdowns)
            if touchdown_index <= done:
                raise PlanError(
                    f"touchdown_index = {touchdown_index} has passed ({done} touchdowns so far); "
                    "plan from a later step boundary"
                )
            k = self._step_index + touchdown_index - done - 1
            steps = self._plan.footsteps
            if k >= len(steps) - 1:
                raise PlanError(
                    f"touchdown_index = {touchdown_index} is past the last step after which the current plan "
                    f"still walks (touchdown {done + len(steps) - 1 - self._step_index}); plan from an earlier boundary"
                )
            if steps[k].foot != plan.footsteps[1].foot:
                raise PlanError(
                    f"touchdown {touchdown_index} is of {steps[k].foot} but the new plan stands on "
                    f"footsteps[1].foot = {plan.footsteps[1].foot!r}; the stance foot must be the one that touches down"
                )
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
        return self._touchdown_records[count:] if self._plan is not None else []

    @property
    def touchdown_count(self) -> int:
        """Touchdowns since reset [-] (StepBoundary.touchdown_index of the last one)."""
        return len(self._touchdowns) if self._plan is not None else 0

    def step_boundary_ahead(self, time_s: float, lead_s: float = 0.0) -> StepBoundary | None:
        """The first upcoming touchdown expected at or after simulator time ``time_s + lead_s``
        after which the current plan is still walking (so a plan can take over there), or None
        (no plan, stop state after stop(), fallen, or no such touchdown left).

        Footholds: the current swing target for the next touchdown, the step-to-step law one step
        further for the one after (``_predicted_next_landing``), the plan's footholds beyond."""
        if self._plan is None or self._phase in (diag.PHASE_FALLEN, diag.PHASE_DONE):
            return None
        if self._phase == diag.PHASE_STOP and self._stop_remaining < 0:
            return None
        steps = self._plan.footsteps
        k = self._step_index
        if self._phase in _WALKING_PHASES or (self._phase == diag.PHASE_DOUBLE_SUPPORT and k > 2):
            next_time_s = self._step_start_s + self._step_duration()
            landing = self._swing_target.copy() if self._phase in _WALKING_PHASES else None
        else:
            next_time_s = steps[k].touchdown_time_s
            landing = None
        other = self._stance_position.copy()
        for j in range(len(steps) - 1 - k):
            index = k + j
            time_of_touchdown_s = self._plan_start_s + next_time_s + steps[index].touchdown_time_s - steps[k].touchdown_time_s
            if j == 0 and landing is not None:
                position = landing
            elif j == 1 and landing is not None:
                position = self._predicted_next_landing(landing, time_s)
            else:
                position = np.array(steps[index].position_in_world, dtype=float)
            if time_of_touchdown_s >= time_s + lead_s:
                return self._boundary(index, len(self._touchdowns) + j + 1, time_of_touchdown_s, position, other)
            other = position
        return None

    def _predicted_next_landing(self, first_landing: np.ndarray, time_s: float) -> np.ndarray:
        """Where the step after the current swing will land [m]: the DCM at the current swing's
        touchdown as the placement law predicts it (learnt bias removed), carried over the next
        step about ``first_landing`` by the LIP, then the same step-to-step law and reach box
        (the absolute law; step-timing adaptation and keyframe bounds are not predicted)."""
        cfg = self.config
        steps = self._plan.footsteps
        k = self._step_index
        remaining_s = self._step_start_s + self._step_duration() - (time_s - self._plan_start_s)
        swing = self._swing_foot()
        dcm_at_first = predict_dcm(self._stance_position[:2], self._dcm_now, remaining_s, self._w_now)
        dcm_at_first = dcm_at_first - self._heading_frame(k) @ self._prediction_bias[swing]
        step = steps[k + 1]
        duration_s = step.touchdown_time_s - steps[k].touchdown_time_s
        predicted = predict_dcm(first_landing[:2], dcm_at_first, duration_s, self._w)
        predicted = predicted - self._heading_frame(k + 1) @ self._prediction_bias[step.foot]
        nominal = np.asarray(step.position_in_world, dtype=float)
        guarded = self._guarded_nominal(k + 1, first_landing[:2]).xy
        gain = offset_decay_gain(self._w, self._duration_after(k + 1), cfg.placement_decay_per_step)
        target = guarded + gain * (predicted - self._nominal_dcm[k + 1]) + self._integral_correction(k + 1, step.foot)
        xy = clamp_to_reach(target, first_landing[:2], step.heading_rad, step.foot == FEET[0], cfg.placement,
                            nominal_xy=guarded)
        admissible = self._admissible(k + 1)
        if admissible is not None:
            xy = keep_on_level(guarded, xy, nominal[2] - FOOT_RADIUS_M, self._plan.terrain_height_m,
                               admissible=admissible, heading_rad=step.heading_rad)
        return np.array([xy[0], xy[1], nominal[2] - cfg.touchdown_sink_m])

    def _boundary(self, index: int, touchdown_index: int, time_s: float, position, other) -> StepBoundary:
        plan = self._plan
        steps = plan.footsteps
        step = steps[index]
        # Mid-stance on the new stance foot (the LIP apex over it), in the plan's clock.
        mid_s = 0.5 * (step.touchdown_time_s + steps[index + 1].touchdown_time_s)
        _, velocity = plan.com_reference_at(mid_s)
        forward = np.array([np.cos(step.heading_rad), np.sin(step.heading_rad)])
        return StepBoundary(
            touchdown_index=touchdown_index, time_s=float(time_s), foot=step.foot,
            position_in_world=np.asarray(position, dtype=float), other_position_in_world=np.asarray(other, dtype=float),
            heading_rad=float(step.heading_rad), com_height_m=float(plan.com_height_m),
            com_speed_mps=float(forward @ velocity[:2]),
        )

    def _queue_switch_if_due(self, landed_foot: str, t: float) -> None:
        """At a touchdown while walking: switch to the pending plan on the next tick if this is its boundary."""
        pending = self._pending_plan
        if pending is None or self._phase not in _WALKING_PHASES:
            return
        if self._pending_touchdown_index is None:
            due = pending.footsteps[1].foot == landed_foot
        else:
            due = self._pending_touchdown_index == len(self._touchdowns)
        if due:
            self._switch_time_s = t + self._plan_start_s  # simulator time of this touchdown

    def _switch(self, touchdown_time_s: float) -> None:
        plan = self._pending_plan
        self._pending_plan = None
        self._pending_touchdown_index = None
        stance_offset_m = float(np.linalg.norm(self._stance_position - plan.footsteps[1].position_in_world))
        other_offset_m = float(np.linalg.norm(self._other_position - plan.footsteps[0].position_in_world))
        self._switches.append(PlanSwitch(touchdown_time_s, self.steps_completed, len(self._touchdowns),
                                         stance_offset_m, other_offset_m))
        self._load_plan(plan)
        t_new = plan.footsteps[1].touchdown_time_s
        self._plan_start_s = touchdown_time_s - t_new
        self._steps_completed = 0
        self._step_index = 2
        self._last_prediction = None
        self._begin_single_support(t_new)

    def stop(self) -> None:
        """Enter the stop state (safe command) from any state; leave it only through reset()."""
        self._phase = diag.PHASE_STOP
        self._stop_remaining = -1

    def safe_command(self, observation: Observation) -> dict[str, float]:
        """The documented safe command (module docstring) for ``observation``; never NaN."""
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
        self._phase = diag.PHASE_FALLEN

    def compute(self, observation: Observation) -> tuple[dict[str, float], ControllerDiagnostics]:
        """One 1 ms tick: model update, QP build (eq. 15), ProxSuite solve, torques by joint name."""
        start = time.perf_counter()
        if self._plan is None:
            raise StateError("plan", None)
        if self._switch_time_s is not None:
            # The pending plan's touchdown was on the previous tick: no tick mixes the two plans' clocks.
            self._switch(self._switch_time_s)
            self._switch_time_s = None
        if self._phase in (diag.PHASE_STOP, diag.PHASE_FALLEN):
            if self._phase == diag.PHASE_STOP and self._stop_remaining > 0:
                self._stop_remaining -= 1
            if self._phase == diag.PHASE_STOP and self._stop_remaining == 0:
                self._phase = diag.PHASE_DOUBLE_SUPPORT
            else:
                return self._safe(observation, start, "not_run")
        try:
            state = state_from_observation(self.robot, observation)
        except StateError:
            return self._safe(observation, start, "not_finite")
        terms = compute_model_terms(self.robot, self._data, state)
        self._q, self._v = state.q, state.v
        references, errors = self._references(observation, terms)
        weights = self.config.weights
        if self._phase == diag.PHASE_DOUBLE_SUPPORT and self._step_index > 2:
            weights = replace(weights, base_orientation=self.config.double_support_base_orientation_weights)
        problem = build_qp(self.robot, terms, references, weights)
        solution = solve_qp(problem, self._solver)
        if not solution.found:
            return self._safe(observation, start, solution.status, solution.solve_time_s, solution.iterations, errors)
        self._safe_posture = None
        tau = solution.x[problem.layout.torques]
        self._previous_torques = tau.copy()
        torques = {name: float(value) for name, value in zip(self.robot.joint_names, tau)}
        return torques, self._diagnostics(
            observation, start, solution.status, solution.solve_time_s, solution.iterations, False, errors
        )

    # ------------------------------------------------------------------ internals
    def _safe(self, observation, start, status, solve_time=0.0, iterations=0, errors=None):
        torques = self.safe_command(observation)
        if self._phase not in (diag.PHASE_STOP,):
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
            step_index=self._step_index,
            steps_completed=self.steps_completed,
            phase=self._reported_phase(),
        )

    def _plan_time(self, observation: Observation) -> float:
        return observation.time_s - self._plan_start_s

    def _references(self, observation: Observation, terms: ModelTerms):
        plan = self._plan
        cfg = self.config
        t = self._plan_time(observation)
        steps = plan.footsteps
        com = terms.com_in_world
        com_velocity = terms.com_velocity_in_world
        momentum = pin.computeCentroidalMomentum(self.robot.model, self._momentum_data, self._q, self._v)
        height = max(float(com[2] - self._stance_position[2]), 0.3)
        self._w_now = float(np.sqrt(GRAVITY_M_S2 / height))
        velocity_eq = com_velocity[:2]
        if cfg.use_angular_momentum:
            velocity_eq = angular_momentum_velocity(com_velocity, np.array(momentum.angular), self.robot.total_mass_kg, height)
        dcm = com[:2] + velocity_eq / self._w_now
        self._dcm_now = dcm
        self._com_now = com
        swing_foot = None
        swing_accel = np.zeros(3)
        swing_error = 0.0
        # ---- phase transitions
        if self._phase == diag.PHASE_DOUBLE_SUPPORT and self._step_index == 2 and t >= steps[1].touchdown_time_s:
            self._begin_single_support(t)
        elif self._phase == diag.PHASE_DOUBLE_SUPPORT and self._step_index > 2 and t >= self._double_support_until_s:
            self._begin_single_support(t, keep_step_start=True)
        if self._phase in (diag.PHASE_SINGLE_SUPPORT_LEFT, diag.PHASE_SINGLE_SUPPORT_RIGHT):
            swing_foot = self._swing_foot()
            duration = self._step_duration()
            elapsed = t - self._step_start_s
            phase = elapsed / duration
            if touchdown_accepted(observation.foot_contacts[swing_foot].in_contact, phase,
                                  float(terms.foot_positions_in_world[swing_foot][2]), float(self._swing_target[2]),
                                  cfg.touchdown_min_phase, cfg.touchdown_level_tolerance_m):
                self._touchdown(terms, swing_foot, t)
                swing_foot = None if self._phase not in (
                    diag.PHASE_SINGLE_SUPPORT_LEFT, diag.PHASE_SINGLE_SUPPORT_RIGHT) else self._swing_foot()
        stance = {foot: True for foot in FEET}
        foot_accel = {foot: np.zeros(3) for foot in FEET}
        # ---- CoM height reference
        stance_z = self._stance_position[2]
        if self._phase in (diag.PHASE_SINGLE_SUPPORT_LEFT, diag.PHASE_SINGLE_SUPPORT_RIGHT):
            blend = _unit_clamp((t - self._step_start_s) / self._step_duration())
        else:
            blend = _unit_clamp((t - self._step_start_s) / 0.4)
        blend = blend * blend * (3.0 - 2.0 * blend)
        height = self._com_height_start + (plan.com_height_m - self._com_height_start) * blend
        z_ref = stance_z + height
        if swing_foot is not None and self._step_index < len(plan.footsteps):
            # Rise (or sink) towards the next foothold's level during the stance, so that a stair
            # is climbed with a nearly straight stance knee instead of from a crouch after landing.
            rise_m = float(plan.footsteps[self._step_index].position_in_world[2] - stance_z)
            z_ref += cfg.com_level_anticipation * rise_m * blend
        z_acc = cfg.com_height_kp * (z_ref - com[2]) - cfg.com_height_kd * com_velocity[2]
        # ---- contact point r of the LIP
        if swing_foot is not None:
            stance[swing_foot] = False
            r = self._stance_position
            swing_accel, swing_error = self._swing_reference(terms, swing_foot, t, dcm)
            foot_accel[swing_foot] = swing_accel
        else:
            a, b = self._stance_position[:2], self._other_position[:2]
            if self._phase == diag.PHASE_DOUBLE_SUPPORT and self._step_index > 2:
                # Between steps: the LIP about the new stance foot, as the placement law assumed.
                r = self._stance_position
            else:
                if self._phase == diag.PHASE_DOUBLE_SUPPORT:
                    target = self._nominal_dcm[1] if self._step_index == 2 else _closest_on_segment(dcm, a, b)
                else:
                    target = _closest_on_segment(dcm, a, b)
                desired = dcm + cfg.dcm_gain * (dcm - target) / self._w
                r_xy = _closest_on_segment(desired, a, b)
                r = np.array([r_xy[0], r_xy[1], 0.5 * (self._stance_position[2] + self._other_position[2])])
        gain = (GRAVITY_M_S2 + z_acc) / max(com[2] - r[2], 0.2)
        com_acc = np.array([gain * (com[0] - r[0]), gain * (com[1] - r[1]), z_acc])
        # ---- base attitude and posture
        heading = self._heading(t)
        R_des = _yaw_matrix(heading)
        R = terms.world_R_base
        error_world = R @ pin.log3(R.T @ R_des)
        omega_world = R @ terms.base_angular_velocity_in_base
        # Roll and pitch firmly; yaw with its own (softer) gains: in single support the yaw momentum
        # about the point contact is conserved, so the swing leg makes the base yaw oscillate each
        # step, and a stiff yaw loop would buy yaw moment with off-LIP horizontal forces.
        kp = np.array([cfg.base_kp, cfg.base_kp, cfg.base_yaw_kp])
        kd = np.array([cfg.base_kd, cfg.base_kd, cfg.base_yaw_kd])
        alpha_world = kp * error_world - kd * omega_world
        base_yaw = float(np.arctan2(R[1, 0], R[0, 0]))
        q_nominal = np.zeros(self.robot.n_actuated)
        for i, name in enumerate(self.robot.joint_names):
            if name.endswith("knee"):
                q_nominal[i] = cfg.knee_posture_rad
            elif name.endswith("hip_yaw"):
                # Align the leg with the heading; a stance leg spins freely about its point
                # contact, so pulling its hip yaw only spins the leg (optionally left free).
                on_stance_leg = swing_foot is None or not name.startswith(swing_foot.split("_")[0])
                if on_stance_leg and not cfg.stance_hip_yaw_posture:
                    q_nominal[i] = terms.joint_positions_rad[i]
                else:
                    q_nominal[i] = float(np.angle(np.exp(1j * (heading - base_yaw))))
            else:
                q_nominal[i] = terms.joint_positions_rad[i]
        posture = cfg.posture_kp * (q_nominal - terms.joint_positions_rad) - cfg.posture_kd * terms.joint_velocities_rad_s
        references = TaskReferences(
            com_acceleration_in_world=com_acc,
            foot_acceleration_in_world=foot_accel,
            foot_in_stance=stance,
            base_angular_acceleration_in_base=R.T @ alpha_world,
            joint_acceleration_rad_s2=posture,
            previous_torques_nm=self._previous_torques,
            friction_coefficient=cfg.friction_coefficient,
        )
        planned_position, planned_velocity = plan.com_reference_at(t)
        return references, (planned_position - com, planned_velocity - com_velocity, swing_error)

    def _swing_foot(self) -> str:
        return FEET[1] if self._stance_foot == FEET[0] else FEET[0]

    def _step_duration(self) -> float:
        steps = self._plan.footsteps
        k = self._step_index
        planned = steps[k].touchdown_time_s - steps[k - 1].touchdown_time_s
        return planned if self._duration_override is None else min(planned, self._duration_override)

    def _duration_after(self, k: int) -> float:
        steps = self._plan.footsteps
        if k + 1 < len(steps):
            return steps[k + 1].touchdown_time_s - steps[k].touchdown_time_s
        return self._step_duration()

    def _heading(self, t: float) -> float:
        steps = self._plan.footsteps
        k = min(self._step_index, len(steps) - 1)
        if self._phase in (diag.PHASE_SINGLE_SUPPORT_LEFT, diag.PHASE_SINGLE_SUPPORT_RIGHT):
            blend = _unit_clamp((t - self._step_start_s) / self._step_duration())
            return steps[k - 1].heading_rad + blend * (steps[k].heading_rad - steps[k - 1].heading_rad)
        return steps[min(k, len(steps) - 1) - 1].heading_rad if self._phase == diag.PHASE_DOUBLE_SUPPORT else steps[-1].heading_rad

    def _begin_single_support(self, t: float, keep_step_start: bool = False) -> None:
        self._phase = diag.PHASE_SINGLE_SUPPORT_LEFT if self._stance_foot == FEET[0] else diag.PHASE_SINGLE_SUPPORT_RIGHT
        if not keep_step_start:
            self._step_start_s = t
            self._duration_override = None
        self._swing_start_s = t
        self._swing_start = self._other_position.copy()
        self._swing_target = np.array(self._plan.footsteps[self._step_index].position_in_world, dtype=float)
        self._swing = StepSwing(self.config, self._plan.terrain_height_m, self._swing_start, self._swing_target)
        self._nominal = self._guarded_nominal(self._step_index, self._stance_position[:2])
        if self._nominal.moved_m > 0.0 or not self._nominal.found:
            self._guarded.append((self._step_index, self._nominal))

    def _swing_reference(self, terms: ModelTerms, swing_foot: str, t: float, dcm: np.ndarray):
        cfg = self.config
        steps = self._plan.footsteps
        k = self._step_index
        duration = self._step_duration()
        elapsed = t - self._step_start_s
        if elapsed / duration < cfg.swing_target_freeze_phase:
            nominal = np.array(steps[k].position_in_world, dtype=float)
            xy, clamped_m = self._placement(swing_foot, dcm, duration - elapsed)
            if cfg.adapt_step_timing and clamped_m > cfg.timing_clamp_tolerance_m:
                duration = self._shorten_step(swing_foot, dcm, elapsed, duration)
                xy, _ = self._placement(swing_foot, dcm, duration - elapsed)
            admissible = self._admissible(k)
            if admissible is not None:
                xy = keep_on_level(self._nominal.xy, xy, nominal[2] - FOOT_RADIUS_M, self._plan.terrain_height_m,
                                   admissible=admissible, heading_rad=steps[k].heading_rad)
            self._swing_target = np.array([xy[0], xy[1], nominal[2] - cfg.touchdown_sink_m])
        # The swing starts after the step's double support (if any) and ends at the scheduled touchdown.
        lift_off_delay = self._swing_start_s - self._step_start_s
        sample = self._swing.sample(self._swing_target, elapsed - lift_off_delay, duration - lift_off_delay)
        velocity_ref = sample.velocity_in_world
        position = terms.foot_positions_in_world[swing_foot]
        velocity = terms.foot_velocities_in_world[swing_foot]
        accel = sample.acceleration_in_world + cfg.swing_kp * (sample.position_in_world - position) + cfg.swing_kd * (
            velocity_ref - velocity
        )
        return accel, float(np.linalg.norm(sample.position_in_world - position))

    def _admissible(self, k: int):
        """Foothold test of step k's level: the plan's foothold model, else the terrain-only test, else None."""
        plan = self._plan
        level_m = float(plan.footsteps[k].position_in_world[2]) - FOOT_RADIUS_M
        if plan.foothold_admissible is not None:
            model = plan.foothold_admissible
            return lambda xy: model(float(xy[0]), float(xy[1]), level_m)
        if plan.terrain_height_m is not None:
            return level_admissible(plan.terrain_height_m, level_m)
        return None

    def _guarded_nominal(self, k: int, stance_xy: np.ndarray) -> GuardedFoothold:
        """Step k's planned foothold, uncrossed and admissible (foot_placement.guarded_nominal)."""
        step = self._plan.footsteps[k]
        return guarded_nominal(np.asarray(step.position_in_world[:2], dtype=float), stance_xy, step.heading_rad,
                               step.foot == FEET[0], self._admissible(k), self.config.placement)

    @property
    def guarded_footholds(self) -> list[tuple[int, GuardedFoothold]]:
        """(plan footstep index, guard result) of every step whose planned foothold was moved or had
        no admissible point near it, since reset (indices of the plan walked at the time)."""
        return list(self._guarded)

    def _placement(self, swing_foot: str, dcm: np.ndarray, remaining_s: float) -> tuple[np.ndarray, float]:
        """Step-to-step law (foot_placement module) for a touchdown ``remaining_s`` from now:
        the reachable target xy [m] and how far the reach box moved it [m]."""
        cfg = self.config
        steps = self._plan.footsteps
        k = self._step_index
        stance = self._stance_position[:2]
        raw_prediction = predict_dcm(stance, dcm, remaining_s, self._w_now)
        self._last_prediction = raw_prediction
        # Remove the LIP prediction's measured bias (legs are not massless), learnt step to step.
        predicted = raw_prediction - self._heading_frame(k) @ self._prediction_bias[swing_foot]
        gain = offset_decay_gain(self._w, self._duration_after(k), cfg.placement_decay_per_step)
        if cfg.relative_placement:
            # Nominal step u* and touchdown DCM offset b* relative to the stance foot: the law then
            # follows the plan's step pattern from where the robot is instead of the plan's absolute
            # footholds (measured worse on turns30, kept as an option).
            planned_stance = np.asarray(steps[k - 1].position_in_world[:2], dtype=float)
            step = np.asarray(steps[k].position_in_world[:2], dtype=float) - planned_stance
            offset = self._nominal_dcm[k] - planned_stance
            target = stance + step + gain * (predicted - (stance + offset))
        else:
            target = self._nominal.xy + gain * (predicted - self._nominal_dcm[k])
        target = target + self._integral_correction(k, swing_foot)
        if self._plan.step_length_bounds_m is not None and self._plan.apex_velocity_bounds_m_s is not None:
            target = self._keyframe_bounded(target, dcm, remaining_s)
        xy = clamp_to_reach(target, stance, steps[k].heading_rad, swing_foot == FEET[0], cfg.placement,
                            nominal_xy=self._nominal.xy)
        return xy, float(np.linalg.norm(xy - target))

    def _keyframe_bounded(self, target: np.ndarray, dcm: np.ndarray, remaining_s: float) -> np.ndarray:
        """Sec. VII-B: the sagittal length of the step (heading frame) moved by bisection so the
        next apex velocity, predicted from the measured CoM state, stays in the keyframe bounds."""
        plan = self._plan
        k = self._step_index
        heading = plan.footsteps[k].heading_rad
        forward = np.array([np.cos(heading), np.sin(heading)])
        stance = self._stance_position[:2]
        w = self._w_now
        # Measured state -> LIP state at the scheduled touchdown (x, v along the heading).
        x0 = float(forward @ (self._com_now[:2] - stance))
        v0 = float(forward @ (dcm - self._com_now[:2])) * w
        tau = max(remaining_s, 0.0)
        x_t = x0 * np.cosh(w * tau) + v0 / w * np.sinh(w * tau)
        v_t = x0 * w * np.sinh(w * tau) + v0 * np.cosh(w * tau)
        length = float(forward @ (target - stance))
        bounded = bisect_step_length(x_t, v_t, w, length, plan.step_length_bounds_m, plan.apex_velocity_bounds_m_s)
        return target + (bounded - length) * forward

    def _heading_frame(self, k: int) -> np.ndarray:
        """2x2 world-from-heading rotation of step k."""
        heading = self._plan.footsteps[k].heading_rad
        c, s = np.cos(heading), np.sin(heading)
        return np.array([[c, -s], [s, c]])

    def _step_frame(self, k: int, foot: str) -> np.ndarray:
        """2x2 world-from-step rotation whose y axis points to ``foot``'s outer side."""
        heading = self._plan.footsteps[k].heading_rad
        c, s = np.cos(heading), np.sin(heading)
        side = 1.0 if foot == FEET[0] else -1.0
        return np.array([[c, -s * side], [s, c * side]])

    def _integral_correction(self, k: int, foot: str) -> np.ndarray:
        """Step-to-step integral action: the accumulated touchdown DCM error (sagittal, and lateral
        signed by side so that a too-wide or too-narrow gait accumulates) moves the foot the
        same way. It removes the steady bias of the LIP prediction (legs are not massless) that
        the proportional law alone leaves as a growing lag on long steps [m]."""
        return self.config.placement_integral_gain * (self._step_frame(k, foot) @ self._dcm_error_integral)

    def _learn_prediction_bias(self, k: int, foot: str) -> None:
        """Low-pass estimate of (last prediction before the target froze) - (DCM at touchdown), in
        the step's heading frame, one per landing foot (so that both a side-alternating and a
        constant sideways bias are learnt), clipped to ``prediction_bias_max_m``."""
        if self._last_prediction is None or self.config.prediction_bias_rate <= 0.0:
            return
        sample = self._heading_frame(k).T @ (self._last_prediction - self._dcm_now)
        rate, limit = self.config.prediction_bias_rate, self.config.prediction_bias_max_m
        self._prediction_bias[foot] = np.clip((1.0 - rate) * self._prediction_bias[foot] + rate * sample, -limit, limit)
        self._last_prediction = None

    def _accumulate_dcm_error(self, k: int, foot: str) -> None:
        error = self._dcm_now - self._nominal_dcm[k]
        limit = self.config.placement_integral_max_m
        self._dcm_error_integral = np.clip(self._dcm_error_integral + self._step_frame(k, foot).T @ error, -limit, limit)

    def _shorten_step(self, swing_foot: str, dcm: np.ndarray, elapsed_s: float, duration_s: float) -> float:
        """Step-timing adaptation: when the placement for the scheduled touchdown is out of reach,
        touch down earlier, at the latest time (bisection) whose placement is within reach, no
        earlier than ``min_step_duration_s`` and ``min_remaining_swing_s`` from now. Returns the
        new step duration [s] (it only ever shrinks within a step)."""
        cfg = self.config
        earliest = max(cfg.min_step_duration_s, elapsed_s + cfg.min_remaining_swing_s)
        if earliest >= duration_s:
            return duration_s
        low, high = earliest, duration_s
        if self._placement(swing_foot, dcm, low - elapsed_s)[1] > cfg.timing_clamp_tolerance_m:
            high = low
        else:
            for _ in range(8):
                middle = 0.5 * (low + high)
                if self._placement(swing_foot, dcm, middle - elapsed_s)[1] > cfg.timing_clamp_tolerance_m:
                    high = middle
                else:
                    low = middle
        self._duration_override = low if high > low else high
        return self._step_duration()

    def _touchdown(self, terms: ModelTerms, swing_foot: str, t: float) -> None:
        steps = self._plan.footsteps
        k = self._step_index
        landed = terms.foot_positions_in_world[swing_foot].copy()
        self._touchdowns.append(landed)
        self._touchdown_records.append(TouchdownRecord(
            len(self._touchdowns), self._plan_start_s + t, swing_foot, k, k < self._planned_footsteps,
            np.array(steps[k].position_in_world, dtype=float), landed.copy(), self._stance_position.copy(),
            self._swing_start.copy(), self._dcm_now - self._nominal_dcm[k],
        ))
        self._placement_errors.append(float(np.linalg.norm(landed - steps[k].position_in_world)))
        self._accumulate_dcm_error(k, swing_foot)
        self._learn_prediction_bias(k, swing_foot)
        self._steps_completed += 1
        self._com_height_start = float(terms.com_in_world[2] - landed[2])
        self._other_position = self._stance_position
        self._stance_position = landed
        self._stance_foot = swing_foot
        self._step_start_s = t
        if k + 1 >= len(steps):
            self._phase = diag.PHASE_DONE
            self._step_index = k + 1
            return
        self._step_index = k + 1
        if self.config.step_double_support_s > 0.0:
            # Both feet on the ground for a moment: friction at two points is the only way a point-footed
            # biped can change its yaw momentum (single support conserves it), and it absorbs the impact.
            self._phase = diag.PHASE_DOUBLE_SUPPORT
            self._double_support_until_s = t + self.config.step_double_support_s
            self._duration_override = None
            return
        self._begin_single_support(t)
        self._queue_switch_if_due(swing_foot, t)
