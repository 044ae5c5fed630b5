"""Step-to-step foot placement from the divergent component of motion (DCM), sagittal and lateral.

With the linear inverted pendulum of height z0, ω = sqrt(g / z0), the DCM ξ = c + ċ/ω obeys
ξ̇ = ω (ξ - p) on stance foot p. The nominal plan has, at the start of each step k, a DCM ξ*_k
found by the backward recursion ξ*_k = p_k + (ξ*_{k+1} - p_k) e^{-ω T_k} from a final capture
(ξ* = last foot). The placement law is the H-LIP / DCM step-to-step law u = u* + K (x - x*) with
K = 1 on the DCM error (deadbeat in the LIP):

    p_{k+1} = p*_{k+1} + (ξ_pred(t_{k+1}) - ξ*_{k+1}),  ξ_pred = p_k + (ξ - p_k) e^{ω (t_{k+1} - t)}.

The result is then clamped to the kinematically reachable box in the stance heading frame.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

GRAVITY_M_S2 = 9.81


@dataclass(frozen=True)
class PlacementLimits:
    """Reach box of the swing foot relative to the stance foot, stance heading frame [m].
    min_lateral_m keeps the feet apart (no crossing), max_* keep the leg within its length."""

    min_forward_m: float = -0.45
    max_forward_m: float = 0.6
    min_lateral_m: float = 0.12
    max_lateral_m: float = 0.45


def omega(com_height_m: float) -> float:
    """LIP natural frequency sqrt(g / z0) [1/s]."""
    return float(np.sqrt(GRAVITY_M_S2 / com_height_m))


def nominal_step_dcms(footsteps_xy: np.ndarray, durations_s: np.ndarray, com_height_m: float) -> np.ndarray:
    """ξ*_k at the start of each stance k (rows align with footsteps_xy); the last is a capture."""
    w = omega(com_height_m)
    dcm = np.zeros_like(footsteps_xy)
    dcm[-1] = footsteps_xy[-1]
    for k in range(len(footsteps_xy) - 2, -1, -1):
        dcm[k] = footsteps_xy[k] + (dcm[k + 1] - footsteps_xy[k]) * np.exp(-w * durations_s[k])
    return dcm


def place_next_foot(
    stance_xy: np.ndarray,
    stance_heading_rad: float,
    swing_is_left: bool,
    dcm_xy: np.ndarray,
    remaining_s: float,
    nominal_next_xy: np.ndarray,
    nominal_next_dcm_xy: np.ndarray,
    com_height_m: float,
    limits: PlacementLimits = PlacementLimits(),
) -> np.ndarray:
    """Target xy of the swing foot in world [m] by the DCM step-to-step law (module docstring)."""
    predicted = stance_xy + (dcm_xy - stance_xy) * np.exp(omega(com_height_m) * max(remaining_s, 0.0))
    target = nominal_next_xy + (predicted - nominal_next_dcm_xy)
    c, s = np.cos(stance_heading_rad), np.sin(stance_heading_rad)
    local = np.array([[c, s], [-s, c]]) @ (target - stance_xy)
    local[0] = np.clip(local[0], limits.min_forward_m, limits.max_forward_m)
    side = 1.0 if swing_is_left else -1.0
    local[1] = side * np.clip(side * local[1], limits.min_lateral_m, limits.max_lateral_m)
    return stance_xy + np.array([[c, -s], [s, c]]) @ local


def angular_momentum_velocity(
    com_velocity_in_world: np.ndarray, angular_momentum_about_com_in_world: np.ndarray, mass_kg: float, height_m: float
) -> np.ndarray:
    """Horizontal "ALIP velocity" L_p / (m z) [m/s] from the centroidal momentum (xy, world).

    About the stance point p, L̇_p = m g (c - p) holds whatever the legs do internally, whereas
    ċ is disturbed by the swing leg's reaction (each leg is 25 % of the mass). Using
    L_p = L_c + (c - p) × m ċ in place of m z ċ makes the LIP prediction of the placement law
    insensitive to that internal motion: v_eq = ċ_xy + (L_c,y, -L_c,x) / (m z).
    """
    correction = np.array([angular_momentum_about_com_in_world[1], -angular_momentum_about_com_in_world[0]])
    return com_velocity_in_world[:2] + correction / (mass_kg * max(height_m, 0.2))


def predict_dcm(stance_xy: np.ndarray, dcm_xy: np.ndarray, remaining_s: float, omega_1_s: float) -> np.ndarray:
    """Closed-form LIP DCM at the scheduled touchdown: ξ(t+τ) = p + (ξ - p) e^{ω τ} [m]."""
    return stance_xy + (dcm_xy - stance_xy) * np.exp(omega_1_s * max(remaining_s, 0.0))


def offset_decay_gain(omega_1_s: float, next_step_duration_s: float, decay_per_step: float) -> float:
    """Gain a on the DCM error in p = p* + a (ξ_pred - ξ*) so that the gait's offset from the plan
    shrinks by ``decay_per_step`` each step.

    With a = 1 (deadbeat on the DCM) a DCM error becomes a permanent offset of all later steps;
    the error after the next step is e' = (a + (1 - a) E) e with E = e^{ω T}, so
    a = (E - r) / (E - 1) gives e' = r e.
    """
    growth = float(np.exp(omega_1_s * next_step_duration_s))
    return (growth - decay_per_step) / (growth - 1.0)


def clamp_to_reach(
    target_xy: np.ndarray, stance_xy: np.ndarray, heading_rad: float, swing_is_left: bool, limits: PlacementLimits
) -> np.ndarray:
    """Clamp a world target to the reach box of ``limits`` in the step's heading frame [m]."""
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    local = np.array([[c, s], [-s, c]]) @ (target_xy - stance_xy)
    local[0] = np.clip(local[0], limits.min_forward_m, limits.max_forward_m)
    side = 1.0 if swing_is_left else -1.0
    local[1] = side * np.clip(side * local[1], limits.min_lateral_m, limits.max_lateral_m)
    return stance_xy + np.array([[c, -s], [s, c]]) @ local


def keep_on_level(
    nominal_xy: np.ndarray,
    target_xy: np.ndarray,
    level_m: float,
    terrain_height_m: Callable[[float, float], float],
    edge_margin_m: float = 0.06,
    tolerance_m: float = 0.01,
    iterations: int = 8,
) -> np.ndarray:
    """The point furthest along nominal -> target whose neighbourhood lies on the planned level.

    Sec. VII-B moves the next foot by bisection so that the keyframe stays in its bounded set; here
    the bounded set is the planned foothold level: a point is admissible when the terrain within
    ``edge_margin_m`` (centre and four neighbours) is at ``level_m`` within ``tolerance_m``. The
    nominal foothold is assumed admissible; the boundary is found by bisection on the segment.
    """

    def admissible(xy: np.ndarray) -> bool:
        for dx, dy in ((0.0, 0.0), (edge_margin_m, 0.0), (-edge_margin_m, 0.0), (0.0, edge_margin_m), (0.0, -edge_margin_m)):
            if abs(terrain_height_m(float(xy[0] + dx), float(xy[1] + dy)) - level_m) > tolerance_m:
                return False
        return True

    if admissible(target_xy):
        return target_xy
    low, high = 0.0, 1.0
    for _ in range(iterations):
        middle = 0.5 * (low + high)
        if admissible(nominal_xy + middle * (target_xy - nominal_xy)):
            low = middle
        else:
            high = middle
    return nominal_xy + low * (target_xy - nominal_xy)
