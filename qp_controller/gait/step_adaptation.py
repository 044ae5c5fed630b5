"""Step adaptation: where and when the swing foot lands, moved from the plan by the measured DCM.

In qp_controller.gait beside the step clock: the clock says which footstep is next, this module
moves it. qp_controller.foot_placement holds the laws on plain arrays (prediction, reach box,
level search); this module applies them to the walked plan, step by step:

- at lift-off, the guards: the planned foothold moved to the nearest admissible, uncrossed point
  (guarded_step_nominal);
- during the swing, until the target freezes: the step-to-step law on the DCM predicted for the
  touchdown, the learnt corrections, the keyframe bounds of Sec. VII-B, the reach box and the
  terrain level (adapt_swing_target), and, when the law is out of reach, an earlier touchdown
  (shortened_duration_s);
- at touchdown, what the feedback learns (corrections_at_touchdown);
- for a planner, where the step after the current swing will land (predicted_next_landing).

Every function is pure: the learnt state is a LearntCorrections value passed in and returned.
"""

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from qp_controller.controller_config import FOOT_RADIUS_M, ControllerConfig
from qp_controller.foot_placement import (
    GuardedFoothold,
    bisect_step_length,
    clamp_to_reach,
    guarded_nominal,
    keep_on_level,
    level_admissible,
    offset_decay_gain,
    predict_dcm,
)
from qp_controller.gait.lip_state import LipState
from qp_controller.gait.step_clock import StepClock
from qp_controller.gait.walked_plan import WalkedPlan
from qp_controller.plan import FEET

# Bisection steps of step-timing adaptation (the duration is found to 2^-8 of the shortening range).
TIMING_BISECTIONS = 8


@dataclass(frozen=True)
class LearntCorrections:
    """What the step-to-step feedback has learnt; kept across plan switches.

    prediction_bias_in_heading: per landing foot, low-pass (predicted DCM - DCM at touchdown) in the
        step's heading frame [m] (the LIP prediction's bias: legs are not massless).
    dcm_error_integral_in_step: accumulated touchdown DCM error in the step frame (x forward, y to
        the landing foot's outer side) [m].
    last_prediction_in_world: DCM the last placement predicted for the touchdown, xy [m] (None once
        learnt from, or before the first swing).
    """

    prediction_bias_in_heading: dict[str, np.ndarray]
    dcm_error_integral_in_step: np.ndarray
    last_prediction_in_world: np.ndarray | None = None


def no_corrections() -> LearntCorrections:
    """Nothing learnt yet (reset)."""
    return LearntCorrections({foot: np.zeros(2) for foot in FEET}, np.zeros(2))


@dataclass(frozen=True)
class Placement:
    """One evaluation of the step-to-step law: the reachable target xy [m], how far the reach box
    moved it [m], and the DCM predicted for the touchdown before bias removal, xy [m]."""

    xy: np.ndarray
    clamped_m: float
    predicted_dcm_in_world: np.ndarray


@dataclass(frozen=True)
class SwingTarget:
    """The swing target after this tick's adaptation: sphere-centre target [m], the clock (step
    duration possibly shortened) and the corrections (last prediction updated)."""

    target_in_world: np.ndarray
    clock: StepClock
    corrections: LearntCorrections


def heading_frame(heading_rad: float) -> np.ndarray:
    """2x2 world-from-heading rotation R_z(ψ) restricted to xy (eq. 1)."""
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    return np.array([[c, -s], [s, c]])


def step_frame(heading_rad: float, foot: str) -> np.ndarray:
    """2x2 world-from-step rotation whose y axis points to ``foot``'s outer side."""
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    side = 1.0 if foot == FEET[0] else -1.0
    return np.array([[c, -s * side], [s, c * side]])


def foothold_admissible(walked: WalkedPlan, k: int) -> Callable[[np.ndarray], bool] | None:
    """Foothold test (xy [m] -> may a foot stand there) at footstep ``k``'s level: the plan's foothold
    model, else the terrain-only test (foot_placement.level_admissible), else None (no terrain)."""
    plan = walked.plan
    level_m = float(plan.footsteps[k].position_in_world[2]) - FOOT_RADIUS_M
    if plan.foothold_admissible is not None:
        model = plan.foothold_admissible
        return lambda xy: model(float(xy[0]), float(xy[1]), level_m)
    if plan.terrain_height_m is not None:
        return level_admissible(plan.terrain_height_m, level_m)
    return None


def guarded_step_nominal(config: ControllerConfig, walked: WalkedPlan, k: int,
                         stance_xy: np.ndarray) -> GuardedFoothold:
    """Footstep ``k``'s planned foothold, uncrossed with respect to the stance foot at ``stance_xy`` [m]
    and admissible (foot_placement.guarded_nominal): what the placement law starts from."""
    step = walked.footsteps[k]
    return guarded_nominal(np.asarray(step.position_in_world[:2], dtype=float), stance_xy, step.heading_rad,
                           step.foot == FEET[0], foothold_admissible(walked, k), config.placement)


def integral_correction(config: ControllerConfig, corrections: LearntCorrections, heading_rad: float,
                        foot: str) -> np.ndarray:
    """Step-to-step integral action, world xy [m]: the accumulated touchdown DCM error (sagittal, and
    lateral signed by side so that a too-wide or too-narrow gait accumulates) moves the foot the same
    way. It removes the steady bias of the LIP prediction that the proportional law alone leaves as a
    growing lag on long steps."""
    return config.placement_integral_gain * (step_frame(heading_rad, foot) @ corrections.dcm_error_integral_in_step)


def keyframe_bounded(walked: WalkedPlan, k: int, target_xy: np.ndarray, stance_xy: np.ndarray, lip: LipState,
                     remaining_s: float) -> np.ndarray:
    """Sec. VII-B: ``target_xy`` [m] with the sagittal length of step ``k`` (heading frame) moved by
    bisection so that the next apex velocity, predicted from the measured CoM state carried to the
    scheduled touchdown ``remaining_s`` [s] from now by the LIP (eq. 11, 13), stays in the plan's
    keyframe bounds (step length [m], apex velocity [m/s])."""
    plan = walked.plan
    heading = plan.footsteps[k].heading_rad
    forward = np.array([np.cos(heading), np.sin(heading)])
    w = lip.omega_1_s
    x0 = float(forward @ (lip.com_in_world[:2] - stance_xy))
    v0 = float(forward @ (lip.dcm_in_world - lip.com_in_world[:2])) * w
    tau = max(remaining_s, 0.0)
    x_t = x0 * np.cosh(w * tau) + v0 / w * np.sinh(w * tau)
    v_t = x0 * w * np.sinh(w * tau) + v0 * np.cosh(w * tau)
    length = float(forward @ (target_xy - stance_xy))
    bounded = bisect_step_length(x_t, v_t, w, length, plan.step_length_bounds_m, plan.apex_velocity_bounds_m_s)
    return target_xy + (bounded - length) * forward


def place_swing_foot(config: ControllerConfig, walked: WalkedPlan, clock: StepClock, stance_xy: np.ndarray,
                     nominal: GuardedFoothold, lip: LipState, corrections: LearntCorrections,
                     remaining_s: float) -> Placement:
    """The step-to-step law for the swing foot of ``clock``'s step landing ``remaining_s`` [s] from now:
    p = p* + a (ξ_pred - ξ*) from the guarded nominal p* (``nominal``), the DCM predicted at the
    touchdown ξ_pred (learnt bias removed), the nominal DCM ξ* and the gain a of offset_decay_gain,
    plus the integral correction, then the keyframe bounds (when the plan has them) and the reach box
    about the stance foot at ``stance_xy`` [m]."""
    steps = walked.footsteps
    k = clock.step_index
    swing_foot = clock.swing_foot
    raw_prediction = predict_dcm(stance_xy, lip.dcm_in_world, remaining_s, lip.omega_1_s)
    bias = corrections.prediction_bias_in_heading[swing_foot]
    predicted = raw_prediction - heading_frame(steps[k].heading_rad) @ bias
    gain = offset_decay_gain(walked.omega_1_s, clock.duration_after_s(steps, k), config.placement_decay_per_step)
    if config.relative_placement:
        # Nominal step u* and touchdown DCM offset b* relative to the stance foot: the law then
        # follows the plan's step pattern from where the robot is instead of the plan's absolute footholds.
        planned_stance = np.asarray(steps[k - 1].position_in_world[:2], dtype=float)
        step = np.asarray(steps[k].position_in_world[:2], dtype=float) - planned_stance
        offset = walked.nominal_dcm_in_world[k] - planned_stance
        target = stance_xy + step + gain * (predicted - (stance_xy + offset))
    else:
        target = nominal.xy + gain * (predicted - walked.nominal_dcm_in_world[k])
    target = target + integral_correction(config, corrections, steps[k].heading_rad, swing_foot)
    if walked.plan.step_length_bounds_m is not None and walked.plan.apex_velocity_bounds_m_s is not None:
        target = keyframe_bounded(walked, k, target, stance_xy, lip, remaining_s)
    xy = clamp_to_reach(target, stance_xy, steps[k].heading_rad, swing_foot == FEET[0], config.placement,
                        nominal_xy=nominal.xy)
    return Placement(xy, float(np.linalg.norm(xy - target)), raw_prediction)


def shortened_duration_s(config: ControllerConfig, walked: WalkedPlan, clock: StepClock, stance_xy: np.ndarray,
                         nominal: GuardedFoothold, lip: LipState, corrections: LearntCorrections,
                         elapsed_s: float, duration_s: float) -> float | None:
    """Step-timing adaptation: when the placement for the scheduled touchdown is out of reach, the
    latest touchdown time (bisection) whose placement is within ``timing_clamp_tolerance_m`` of the
    law, no earlier than ``min_step_duration_s`` and ``min_remaining_swing_s`` from ``elapsed_s`` [s]
    into the step; the new step duration [s], or None when there is no room to shorten a step of
    ``duration_s`` [s]."""
    earliest = max(config.min_step_duration_s, elapsed_s + config.min_remaining_swing_s)
    if earliest >= duration_s:
        return None

    def out_of_reach(touchdown_s: float) -> bool:
        remaining_s = touchdown_s - elapsed_s
        placement = place_swing_foot(config, walked, clock, stance_xy, nominal, lip, corrections, remaining_s)
        return placement.clamped_m > config.timing_clamp_tolerance_m

    low, high = earliest, duration_s
    if out_of_reach(low):
        high = low
    else:
        for _ in range(TIMING_BISECTIONS):
            middle = 0.5 * (low + high)
            if out_of_reach(middle):
                high = middle
            else:
                low = middle
    return low if high > low else high


def adapt_swing_target(config: ControllerConfig, walked: WalkedPlan, clock: StepClock, stance_xy: np.ndarray,
                       nominal: GuardedFoothold, lip: LipState, corrections: LearntCorrections, time_s: float,
                       target_in_world: np.ndarray) -> SwingTarget:
    """The swing target at plan time ``time_s`` [s] of a single support: while less than
    ``swing_target_freeze_phase`` of the step has passed, the placement law (place_swing_foot) for the
    scheduled touchdown, the touchdown made earlier when the law is out of reach (``adapt_step_timing``),
    kept on the footstep's level (foot_placement.keep_on_level) and sunk by ``touchdown_sink_m`` [m]
    below the planned height; after that ``target_in_world`` [m] unchanged (frozen)."""
    steps = walked.footsteps
    k = clock.step_index
    duration = clock.step_duration_s(steps)
    elapsed = time_s - clock.step_start_s
    if not elapsed / duration < config.swing_target_freeze_phase:
        return SwingTarget(target_in_world, clock, corrections)
    nominal_position = np.array(steps[k].position_in_world, dtype=float)
    placement = place_swing_foot(config, walked, clock, stance_xy, nominal, lip, corrections, duration - elapsed)
    if config.adapt_step_timing and placement.clamped_m > config.timing_clamp_tolerance_m:
        shortened = shortened_duration_s(config, walked, clock, stance_xy, nominal, lip, corrections, elapsed, duration)
        if shortened is not None:
            clock = clock.shortened(shortened)
        duration = clock.step_duration_s(steps)
        placement = place_swing_foot(config, walked, clock, stance_xy, nominal, lip, corrections, duration - elapsed)
    xy = placement.xy
    admissible = foothold_admissible(walked, k)
    if admissible is not None:
        xy = keep_on_level(nominal.xy, xy, nominal_position[2] - FOOT_RADIUS_M, walked.plan.terrain_height_m,
                           admissible=admissible, heading_rad=steps[k].heading_rad)
    target = np.array([xy[0], xy[1], nominal_position[2] - config.touchdown_sink_m])
    return SwingTarget(target, clock, replace(corrections, last_prediction_in_world=placement.predicted_dcm_in_world))


def corrections_at_touchdown(config: ControllerConfig, walked: WalkedPlan, corrections: LearntCorrections, k: int,
                             foot: str, dcm_in_world: np.ndarray) -> LearntCorrections:
    """What the feedback learns when ``foot`` lands on footstep ``k`` with the measured DCM
    ``dcm_in_world`` [m]: the touchdown DCM error added to the integral (clipped to
    ``placement_integral_max_m``), and the last prediction's error low-passed into the foot's
    prediction bias at ``prediction_bias_rate`` (clipped to ``prediction_bias_max_m``)."""
    heading = walked.footsteps[k].heading_rad
    error = dcm_in_world - walked.nominal_dcm_in_world[k]
    limit = config.placement_integral_max_m
    integral = np.clip(corrections.dcm_error_integral_in_step + step_frame(heading, foot).T @ error, -limit, limit)
    corrections = replace(corrections, dcm_error_integral_in_step=integral)
    if corrections.last_prediction_in_world is None or config.prediction_bias_rate <= 0.0:
        return corrections
    sample = heading_frame(heading).T @ (corrections.last_prediction_in_world - dcm_in_world)
    rate, limit = config.prediction_bias_rate, config.prediction_bias_max_m
    bias = dict(corrections.prediction_bias_in_heading)
    bias[foot] = np.clip((1.0 - rate) * bias[foot] + rate * sample, -limit, limit)
    return LearntCorrections(bias, integral, None)


def predicted_next_landing(config: ControllerConfig, walked: WalkedPlan, clock: StepClock, stance_xy: np.ndarray,
                           lip: LipState, corrections: LearntCorrections, first_landing_in_world: np.ndarray,
                           remaining_s: float) -> np.ndarray:
    """Where the step after the current swing will land [m] (sphere centre): the DCM at the current
    swing's touchdown ``remaining_s`` [s] from now as the placement law predicts it (learnt bias
    removed), carried over the next step about ``first_landing_in_world`` [m] by the LIP, then the
    same step-to-step law, reach box and level search (the absolute law; step-timing adaptation and
    keyframe bounds are not predicted)."""
    steps = walked.footsteps
    k = clock.step_index
    first_xy = first_landing_in_world[:2]
    dcm_at_first = predict_dcm(stance_xy, lip.dcm_in_world, remaining_s, lip.omega_1_s)
    dcm_at_first = dcm_at_first - heading_frame(steps[k].heading_rad) @ corrections.prediction_bias_in_heading[
        clock.swing_foot]
    step = steps[k + 1]
    duration_s = step.touchdown_time_s - steps[k].touchdown_time_s
    predicted = predict_dcm(first_xy, dcm_at_first, duration_s, walked.omega_1_s)
    predicted = predicted - heading_frame(step.heading_rad) @ corrections.prediction_bias_in_heading[step.foot]
    nominal = np.asarray(step.position_in_world, dtype=float)
    guarded = guarded_step_nominal(config, walked, k + 1, first_xy).xy
    gain = offset_decay_gain(walked.omega_1_s, clock.duration_after_s(steps, k + 1), config.placement_decay_per_step)
    target = (guarded + gain * (predicted - walked.nominal_dcm_in_world[k + 1])
              + integral_correction(config, corrections, step.heading_rad, step.foot))
    xy = clamp_to_reach(target, first_xy, step.heading_rad, step.foot == FEET[0], config.placement, nominal_xy=guarded)
    admissible = foothold_admissible(walked, k + 1)
    if admissible is not None:
        xy = keep_on_level(guarded, xy, nominal[2] - FOOT_RADIUS_M, walked.plan.terrain_height_m,
                           admissible=admissible, heading_rad=step.heading_rad)
    return np.array([xy[0], xy[1], nominal[2] - config.touchdown_sink_m])
