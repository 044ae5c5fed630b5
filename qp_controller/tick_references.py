"""Tick references: what the QP of eq. (15) tracks this tick, from the gait's state and clock.

Beside qp_controller/build.py and references.py rather than in gait/: this is the step from the
gait to the QP, the producer of the TaskReferences (and weights) that build_qp consumes. The gait
pieces (qp_controller.gait) decide the phase, the footholds and the swing sample; this module only
turns them into accelerations with feedback. tick_references is pure: the same TickState gives the
same references and nothing it is given is changed, so the controller first advances its clock,
adapts the step and samples the swing, then calls it.

CoM: the horizontal acceleration is the LIP's (g + z̈_des) / (c_z - r_z) (c - r) (eq. 8, 11) about
the contact point r: the stance foot in single support and between steps, in the initial and final
double support a point on the segment between the feet chosen by DCM feedback. The height follows
a smooth blend from the height at the last touchdown to the plan's CoM height above the stance
foot, with PD feedback. Swing foot: the StepSwing sample plus PD feedback (eq. 15e). Base: roll and
pitch held level, yaw to the clock's heading. Posture: knees bent, hip yaw along the heading.
"""

from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from qp_controller import diagnostics as diag
from qp_controller.controller_config import ControllerConfig
from qp_controller.foot_placement import GRAVITY_M_S2
from qp_controller.gait.lip_state import LipState
from qp_controller.gait.step_clock import StepClock, unit_clamp
from qp_controller.gait.walked_plan import WalkedPlan
from qp_controller.model_terms import ModelTerms
from qp_controller.plan import FEET
from qp_controller.references import QpWeights, TaskReferences
from qp_controller.swing_trajectory import SwingSample

# Outside single support the CoM height blends to the plan's height over this time [s].
SUPPORT_HEIGHT_BLEND_S = 0.4
# The LIP gain's height c_z - r_z is at least this, so a crouch cannot make the gain blow up [m].
MIN_LIP_GAIN_HEIGHT_M = 0.2


@dataclass(frozen=True)
class TickState:
    """Everything the references of one tick depend on besides the model terms.

    time_s: plan time of the tick [s].
    clock: the step clock after this tick's transitions and step-timing adaptation.
    walked: the plan being walked (balance steps included).
    lip: the measured LIP state (taken about the stance foot at the start of the tick).
    stance_position_in_world, other_position_in_world: sphere centres of the stance foot and of the
        other foot's last touchdown [m].
    com_height_start_m: CoM height above the stance foot at its touchdown (or at reset) [m].
    swing: the swing foot's reference this tick (None outside single support).
    com_height_blend_duration_s: in single support, the step duration the CoM height blends over:
        the clock's before this tick's step-timing adaptation [s] (None outside single support).
    previous_torques_nm: τ_pre of eq. (15a) [N m].
    """

    time_s: float
    clock: StepClock
    walked: WalkedPlan
    lip: LipState
    stance_position_in_world: np.ndarray
    other_position_in_world: np.ndarray
    com_height_start_m: float
    swing: SwingSample | None
    com_height_blend_duration_s: float | None
    previous_torques_nm: np.ndarray


@dataclass(frozen=True)
class TickReferences:
    """The references and weights of one tick's QP, and the tracking errors reported with it.

    com_position_error_in_world, com_velocity_error_in_world: planned minus measured CoM [m, m/s].
    swing_foot_error_m: distance from the swing reference to the swing foot (0 without one) [m].
    """

    references: TaskReferences
    weights: QpWeights
    com_position_error_in_world: np.ndarray
    com_velocity_error_in_world: np.ndarray
    swing_foot_error_m: float


def yaw_matrix(yaw_rad: float) -> np.ndarray:
    """3x3 rotation R_z(ψ) about the world z axis (eq. 1)."""
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def closest_on_segment(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The point of the segment from ``a`` to ``b`` closest to ``point`` (same units, any dimension)."""
    d = b - a
    t = unit_clamp(float(np.dot(point - a, d)) / max(float(np.dot(d, d)), 1e-12))
    return a + t * d


def tick_weights(config: ControllerConfig, clock: StepClock) -> QpWeights:
    """The QP weights of the tick: ``config.weights``, with base orientation weighted up in the double
    support between steps, where the two contacts can exert a yaw moment."""
    if clock.between_steps:
        return replace(config.weights, base_orientation=config.double_support_base_orientation_weights)
    return config.weights


def swing_foot_acceleration(config: ControllerConfig, sample: SwingSample, position_in_world: np.ndarray,
                            velocity_in_world: np.ndarray) -> np.ndarray:
    """f̈ of eq. (15e): the swing sample's acceleration [m/s^2] plus PD feedback (``swing_kp`` [1/s^2],
    ``swing_kd`` [1/s]) on the foot's measured position [m] and velocity [m/s]."""
    return sample.acceleration_in_world + config.swing_kp * (sample.position_in_world - position_in_world) + (
        config.swing_kd * (sample.velocity_in_world - velocity_in_world))


def com_height_acceleration(config: ControllerConfig, state: TickState, com_in_world: np.ndarray,
                            com_velocity_in_world: np.ndarray, swing_foot: str | None) -> float:
    """z̈_des [m/s^2]: PD (``com_height_kp``, ``com_height_kd``) to a height reference that blends
    (smoothstep) from the height at the last touchdown to the plan's CoM height above the stance foot,
    over the step in single support and over SUPPORT_HEIGHT_BLEND_S otherwise; while a foot swings it
    also takes ``com_level_anticipation`` of the next foothold's level change."""
    clock, plan = state.clock, state.walked.plan
    stance_z = state.stance_position_in_world[2]
    if clock.in_single_support:
        blend = unit_clamp((state.time_s - clock.step_start_s) / state.com_height_blend_duration_s)
    else:
        blend = unit_clamp((state.time_s - clock.step_start_s) / SUPPORT_HEIGHT_BLEND_S)
    blend = blend * blend * (3.0 - 2.0 * blend)
    height = state.com_height_start_m + (plan.com_height_m - state.com_height_start_m) * blend
    z_ref = stance_z + height
    if swing_foot is not None and clock.step_index < len(plan.footsteps):
        # Rise (or sink) towards the next foothold's level during the stance, so that a stair
        # is climbed with a nearly straight stance knee instead of from a crouch after landing.
        rise_m = float(plan.footsteps[clock.step_index].position_in_world[2] - stance_z)
        z_ref += config.com_level_anticipation * rise_m * blend
    return config.com_height_kp * (z_ref - com_in_world[2]) - config.com_height_kd * com_velocity_in_world[2]


def lip_contact_point(config: ControllerConfig, state: TickState) -> np.ndarray:
    """The LIP's contact point r in world [m]: the stance foot in single support and between steps;
    otherwise the point on the segment between the feet that moves the DCM ξ towards its target
    (the first nominal DCM in the initial double support, the segment's nearest point after the plan)
    with gain ``dcm_gain``: r = closest(ξ + k (ξ - ξ_target) / ω), at the feet's mean height."""
    clock = state.clock
    stance, other = state.stance_position_in_world, state.other_position_in_world
    if clock.in_single_support or clock.between_steps:
        return stance
    dcm = state.lip.dcm_in_world
    a, b = stance[:2], other[:2]
    if clock.phase == diag.PHASE_DOUBLE_SUPPORT and clock.step_index == 2:
        target = state.walked.nominal_dcm_in_world[1]
    else:
        target = closest_on_segment(dcm, a, b)
    desired = dcm + config.dcm_gain * (dcm - target) / state.walked.omega_1_s
    r_xy = closest_on_segment(desired, a, b)
    return np.array([r_xy[0], r_xy[1], 0.5 * (stance[2] + other[2])])


def tick_references(config: ControllerConfig, joint_names: tuple[str, ...], terms: ModelTerms,
                    state: TickState) -> TickReferences:
    """The TaskReferences and weights build_qp takes this tick, and the tracking errors (pure).

    ``joint_names``: the actuated joints in Pinocchio order (RobotModel.joint_names). Raises
    ValueError when ``state.swing`` disagrees with the clock (a sample outside single support, or none in it).
    """
    clock, plan = state.clock, state.walked.plan
    t = state.time_s
    swing_foot = clock.swing_foot if clock.in_single_support else None
    if (swing_foot is None) != (state.swing is None):
        raise ValueError(f"swing sample given = {state.swing is not None} in phase {clock.phase!r}: "
                         "give one exactly in single support")
    com = terms.com_in_world
    com_velocity = terms.com_velocity_in_world
    stance = {foot: True for foot in FEET}
    foot_accel = {foot: np.zeros(3) for foot in FEET}
    z_acc = com_height_acceleration(config, state, com, com_velocity, swing_foot)
    swing_error = 0.0
    if swing_foot is not None:
        stance[swing_foot] = False
        position = terms.foot_positions_in_world[swing_foot]
        foot_accel[swing_foot] = swing_foot_acceleration(config, state.swing, position,
                                                         terms.foot_velocities_in_world[swing_foot])
        swing_error = float(np.linalg.norm(state.swing.position_in_world - position))
    r = lip_contact_point(config, state)
    gain = (GRAVITY_M_S2 + z_acc) / max(com[2] - r[2], MIN_LIP_GAIN_HEIGHT_M)
    com_acc = np.array([gain * (com[0] - r[0]), gain * (com[1] - r[1]), z_acc])
    heading = clock.heading_rad(plan.footsteps, t)
    R_des = yaw_matrix(heading)
    R = terms.world_R_base
    error_world = R @ pin.log3(R.T @ R_des)
    omega_world = R @ terms.base_angular_velocity_in_base
    # Roll and pitch firmly; yaw with its own (softer) gains: in single support the yaw momentum
    # about the point contact is conserved, so the swing leg makes the base yaw oscillate each
    # step, and a stiff yaw loop would buy yaw moment with off-LIP horizontal forces.
    kp = np.array([config.base_kp, config.base_kp, config.base_yaw_kp])
    kd = np.array([config.base_kd, config.base_kd, config.base_yaw_kd])
    alpha_world = kp * error_world - kd * omega_world
    base_yaw = float(np.arctan2(R[1, 0], R[0, 0]))
    q_nominal = np.zeros(len(joint_names))
    for i, name in enumerate(joint_names):
        if name.endswith("knee"):
            q_nominal[i] = config.knee_posture_rad
        elif name.endswith("hip_yaw"):
            # Align the leg with the heading; a stance leg spins freely about its point
            # contact, so pulling its hip yaw only spins the leg (optionally left free).
            on_stance_leg = swing_foot is None or not name.startswith(swing_foot.split("_")[0])
            if on_stance_leg and not config.stance_hip_yaw_posture:
                q_nominal[i] = terms.joint_positions_rad[i]
            else:
                q_nominal[i] = float(np.angle(np.exp(1j * (heading - base_yaw))))
        else:
            q_nominal[i] = terms.joint_positions_rad[i]
    posture = (config.posture_kp * (q_nominal - terms.joint_positions_rad)
               - config.posture_kd * terms.joint_velocities_rad_s)
    references = TaskReferences(
        com_acceleration_in_world=com_acc,
        foot_acceleration_in_world=foot_accel,
        foot_in_stance=stance,
        base_angular_acceleration_in_base=R.T @ alpha_world,
        joint_acceleration_rad_s2=posture,
        previous_torques_nm=state.previous_torques_nm,
        friction_coefficient=config.friction_coefficient,
    )
    planned_position, planned_velocity = plan.com_reference_at(t)
    return TickReferences(references, tick_weights(config, clock), planned_position - com,
                          planned_velocity - com_velocity, swing_error)
