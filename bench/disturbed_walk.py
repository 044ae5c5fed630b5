"""One closed-loop walk with an injected fault: an external push and/or a failing QP.

Same loop as ltl_locomotion.walk.run_scenario (real PyBullet DIRECT, joint torques only), plus:
a Push applied before the steps it covers, an optional solver wrapper installed in the controller,
and checks on every command sent: each torque must be finite and within the URDF limit (counted,
never silently clipped away). The run stops at the first fall (sim_bridge.fall_detection), and the
result says so with the reason.
"""

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from bench.fault_injection import inject_solver
from ltl_locomotion.scenario import Scenario
from ltl_locomotion.walk import flat_scenario
from qp_controller.robot_model import load_robot_model, standing_posture
from qp_controller.walking_controller import ControllerConfig, WalkingController
from sim_bridge.disturbance import Push
from sim_bridge.fall_detection import detect_fall
from sim_bridge.pybullet_backend import PyBulletBackend

#: A torque counts as over its limit beyond this [N m]: ProxQP meets the QP's torque bounds only to
#: its eps_abs = 1e-6 (the backend clips the rest), so a stricter check would flag solver
#: tolerance, not a fault.
TORQUE_LIMIT_TOLERANCE_NM = 1e-6


@dataclass(frozen=True)
class DisturbedResult:
    """fell / fall_detail: first fall and its reason (with time); steps_completed: planned steps
    walked; status_counts: solver_status -> ticks; safe_ticks_walking: ticks of safe command after
    the stop state; non_finite_torque_ticks / over_limit_torque_ticks: commands that broke the
    rule (must be 0); max_abs_torque_ratio: max |tau| / limit over the run [-]; sim_time_s."""

    fell: bool
    fall_detail: str
    steps_completed: int
    status_counts: dict = field(default_factory=dict)
    safe_ticks_walking: int = 0
    non_finite_torque_ticks: int = 0
    over_limit_torque_ticks: int = 0
    max_abs_torque_ratio: float = 0.0
    first_safe_time_s: float = float("nan")
    last_safe_time_s: float = float("nan")
    sim_time_s: float = 0.0


def run_disturbed(scenario: Scenario | None = None, push: Push | None = None, solver_wrapper=None,
                  end_time_s: float | None = None, controller: WalkingController | None = None,
                  on_tick=None) -> DisturbedResult:
    """Walk ``scenario`` (default flat10) until ``end_time_s`` of simulator time (default: plan
    end + 0.6 s) or the first fall. ``solver_wrapper(inner) -> solver`` wraps the controller's
    ProxSuite adapter (bench.fault_injection); ``on_tick(controller, observation,
    diagnostics)`` is called after each step."""
    scenario = scenario if scenario is not None else flat_scenario()
    robot = load_robot_model()
    if controller is None:
        controller = WalkingController(robot, ControllerConfig())
    if solver_wrapper is not None:
        inject_solver(controller, solver_wrapper(controller._solver))
    plan = scenario.plan
    limits = None
    statuses: Counter = Counter()
    safe_ticks = non_finite = over_limit = 0
    max_ratio = 0.0
    first_safe = last_safe = float("nan")
    fell, detail = False, ""
    with PyBulletBackend(scenario.terrain) as backend:
        limit_by_name = backend.effort_limits_nm
        limits = np.array([limit_by_name[n] for n in robot.joint_names])
        observation = backend.reset(standing_posture(robot, plan))
        controller.reset(plan, observation)
        if end_time_s is None:
            end_time_s = plan.end_time_s + 0.6 + controller.config.stop_ticks * backend.time_step_s
        while observation.time_s < end_time_s:
            torques, diagnostics = controller.compute(observation)
            tau = np.array([torques[n] for n in robot.joint_names])
            if not np.isfinite(tau).all():
                non_finite += 1
            else:
                max_ratio = max(max_ratio, float(np.max(np.abs(tau) / limits)))
                over_limit += int(np.any(np.abs(tau) > limits + TORQUE_LIMIT_TOLERANCE_NM))
            statuses[diagnostics.solver_status] += 1
            if diagnostics.safe_command_active and diagnostics.phase != "stop":
                safe_ticks += 1
                first_safe = observation.time_s if np.isnan(first_safe) else first_safe
                last_safe = observation.time_s
            if push is not None:
                push.apply(backend, observation.tick)
            observation = backend.step(torques)
            if on_tick is not None:
                on_tick(controller, observation, diagnostics)
            verdict = detect_fall(observation)
            if verdict.fell:
                fell, detail = True, f"t={observation.time_s:.3f} s: {verdict.detail}"
                controller.mark_fallen()
                break
    return DisturbedResult(
        fell=fell, fall_detail=detail, steps_completed=controller.steps_completed, status_counts=dict(statuses),
        safe_ticks_walking=safe_ticks, non_finite_torque_ticks=non_finite, over_limit_torque_ticks=over_limit,
        max_abs_torque_ratio=max_ratio, first_safe_time_s=first_safe, last_safe_time_s=last_safe,
        sim_time_s=observation.time_s,
    )
