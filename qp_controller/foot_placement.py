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
    max_forward_m: float = 0.8
    min_lateral_m: float = 0.12
    max_lateral_m: float = 0.5
    # A planned foothold less than this to its own side of the stance foot is crossed; it is moved
    # (guarded_nominal) before the placement law and the reach box see it (the foothold model's
    # lateral_separation_min_m).
    min_nominal_lateral_m: float = 0.08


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
    target_xy: np.ndarray,
    stance_xy: np.ndarray,
    heading_rad: float,
    swing_is_left: bool,
    limits: PlacementLimits,
    nominal_xy: np.ndarray | None = None,
    nominal_margin_m: float = 0.05,
) -> np.ndarray:
    """Clamp a world target to the reach box of ``limits`` in the step's heading frame [m].

    When the plan's own foothold ``nominal_xy`` lies outside the box (a planner that turns by
    0.3 rad per 0.5 m step puts consecutive feet only ~5 cm apart across the new heading), the box
    is widened to contain it with ``nominal_margin_m`` to spare, so that the nominal step is
    never treated as out of reach.
    """
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    to_local = np.array([[c, s], [-s, c]])
    local = to_local @ (target_xy - stance_xy)
    side = 1.0 if swing_is_left else -1.0
    min_forward, max_forward = limits.min_forward_m, limits.max_forward_m
    min_lateral, max_lateral = limits.min_lateral_m, limits.max_lateral_m
    if nominal_xy is not None:
        nominal = to_local @ (nominal_xy - stance_xy)
        min_forward = min(min_forward, nominal[0] - nominal_margin_m)
        max_forward = max(max_forward, nominal[0] + nominal_margin_m)
        min_lateral = max(min(min_lateral, side * nominal[1] - nominal_margin_m), 0.0)
        max_lateral = max(max_lateral, side * nominal[1] + nominal_margin_m)
    local[0] = min(max(local[0], min_forward), max_forward)
    local[1] = side * min(max(side * local[1], min_lateral), max_lateral)
    return stance_xy + to_local.T @ local


def keep_on_level(
    nominal_xy: np.ndarray,
    target_xy: np.ndarray,
    level_m: float,
    terrain_height_m: Callable[[float, float], float],
    edge_margin_m: float = 0.06,
    tolerance_m: float = 0.01,
    iterations: int = 8,
    admissible: Callable[[np.ndarray], bool] | None = None,
    heading_rad: float = 0.0,
) -> np.ndarray:
    """The point furthest along nominal -> target whose neighbourhood lies on the planned level.

    Sec. VII-B moves the next foot by bisection so that the keyframe stays in its bounded set; here
    the bounded set is the planned foothold level: a point is admissible when the terrain within
    ``edge_margin_m`` (centre and four neighbours) is at ``level_m`` within ``tolerance_m``, or, when
    given, ``admissible(xy)`` holds (e.g. the robot's foothold model). An inadmissible nominal is
    first replaced by the nearest admissible point around it (search_admissible, along
    ``heading_rad`` and sideways), never used as is; the boundary is then found by bisection on the
    segment from there to the target. Where no admissible point is found near the nominal, the
    nominal is returned (the controller guards its nominal first: guarded_nominal).
    """
    if admissible is None:
        admissible = level_admissible(terrain_height_m, level_m, edge_margin_m, tolerance_m)
    if admissible(target_xy):
        return target_xy
    if not admissible(nominal_xy):
        found = search_admissible(nominal_xy, heading_rad, admissible)
        if found is None:
            return nominal_xy
        nominal_xy = found
    low, high = 0.0, 1.0
    for _ in range(iterations):
        middle = 0.5 * (low + high)
        if admissible(nominal_xy + middle * (target_xy - nominal_xy)):
            low = middle
        else:
            high = middle
    return nominal_xy + low * (target_xy - nominal_xy)


def level_admissible(
    terrain_height_m: Callable[[float, float], float], level_m: float, edge_margin_m: float = 0.06,
    tolerance_m: float = 0.01,
) -> Callable[[np.ndarray], bool]:
    """Test of a foothold xy [m]: the terrain at it and ``edge_margin_m`` around it (four points)
    is at ``level_m`` within ``tolerance_m`` (used where no robot foothold model is given)."""

    def admissible(xy: np.ndarray) -> bool:
        for dx, dy in ((0.0, 0.0), (edge_margin_m, 0.0), (-edge_margin_m, 0.0), (0.0, edge_margin_m),
                       (0.0, -edge_margin_m)):
            if abs(terrain_height_m(float(xy[0] + dx), float(xy[1] + dy)) - level_m) > tolerance_m:
                return False
        return True

    return admissible


# Directions of the foothold search in the heading frame, in the order tried on each ring:
# along the heading (a riser in front or behind), sideways (a side edge), then the diagonals.
_SEARCH_DIRECTIONS = tuple(
    (float(np.cos(a)), float(np.sin(a))) for a in np.deg2rad([0, 180, 90, -90, 45, -45, 135, -135])
)


def search_admissible(
    nominal_xy: np.ndarray,
    heading_rad: float,
    admissible: Callable[[np.ndarray], bool],
    max_radius_m: float = 0.15,
    spacing_m: float = 0.01,
) -> np.ndarray | None:
    """The admissible point nearest ``nominal_xy`` [m] on rings of ``spacing_m`` up to ``max_radius_m``
    (eight directions of the heading frame per ring, along the heading first), or None."""
    nominal_xy = np.asarray(nominal_xy, dtype=float)
    if admissible(nominal_xy):
        return nominal_xy
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    for ring in range(1, int(round(max_radius_m / spacing_m)) + 1):
        radius = ring * spacing_m
        for fx, fy in _SEARCH_DIRECTIONS:
            candidate = nominal_xy + radius * np.array([c * fx - s * fy, s * fx + c * fy])
            if admissible(candidate):
                return candidate
    return None


def lateral_offset_m(xy: np.ndarray, stance_xy: np.ndarray, heading_rad: float, swing_is_left: bool) -> float:
    """How far ``xy`` lies to the swing foot's own side of the stance foot in the heading frame [m]."""
    side = 1.0 if swing_is_left else -1.0
    d = np.asarray(xy, dtype=float) - np.asarray(stance_xy, dtype=float)
    return float(side * (-np.sin(heading_rad) * d[0] + np.cos(heading_rad) * d[1]))


@dataclass(frozen=True)
class GuardedFoothold:
    """A planned foothold after the guards (guarded_nominal).

    xy: the foothold the placement law starts from [m]. found: False when no admissible,
    uncrossed point was found within the search radius (xy is then the planned one). moved_m:
    distance from the planned foothold [m]. was_crossed / was_inadmissible: what the planned one failed.
    """

    xy: np.ndarray
    found: bool
    moved_m: float
    was_crossed: bool
    was_inadmissible: bool


def guarded_nominal(
    nominal_xy: np.ndarray,
    stance_xy: np.ndarray,
    heading_rad: float,
    swing_is_left: bool,
    admissible: Callable[[np.ndarray], bool] | None,
    limits: PlacementLimits,
    max_radius_m: float = 0.15,
) -> GuardedFoothold:
    """The nearest point to the planned foothold that is admissible (when ``admissible`` is given)
    and not crossed (at least ``limits.min_nominal_lateral_m`` to its side of the stance foot).

    A crossed nominal would reach clamp_to_reach, which moves the nominal itself (and with it the
    step timing); an inadmissible one would turn keep_on_level's bisection off. Both are searched
    around instead (search_admissible).
    """
    nominal_xy = np.asarray(nominal_xy, dtype=float)

    def uncrossed(xy: np.ndarray) -> bool:
        return lateral_offset_m(xy, stance_xy, heading_rad, swing_is_left) >= limits.min_nominal_lateral_m

    was_crossed = not uncrossed(nominal_xy)
    was_inadmissible = admissible is not None and not admissible(nominal_xy)
    if not (was_crossed or was_inadmissible):
        return GuardedFoothold(nominal_xy, True, 0.0, False, False)

    def ok(xy: np.ndarray) -> bool:
        return uncrossed(xy) and (admissible is None or admissible(xy))

    found = search_admissible(nominal_xy, heading_rad, ok, max_radius_m)
    if found is None:
        return GuardedFoothold(nominal_xy, False, 0.0, was_crossed, was_inadmissible)
    return GuardedFoothold(found, True, float(np.linalg.norm(found - nominal_xy)), was_crossed, was_inadmissible)


def next_apex_velocity(com_x_m: float, com_v_m_s: float, step_length_m: float, omega_1_s: float) -> float:
    """Apex speed over the next foot placed ``step_length_m`` ahead, from the CoM state at the
    switch (x relative to the current foot, v), by the LIP's orbital energy
    v_apex^2 = v^2 - ω^2 (x - l)^2 (eq. (13)-(14) with a constant height). A CoM that never
    reaches the apex gives a negative value: -sqrt(-v_apex^2) [m/s]."""
    energy = com_v_m_s**2 - omega_1_s**2 * (com_x_m - step_length_m) ** 2
    return float(np.sign(energy) * np.sqrt(abs(energy)))


def bisect_step_length(
    com_x_m: float,
    com_v_m_s: float,
    omega_1_s: float,
    step_length_m: float,
    step_length_bounds_m: tuple[float, float],
    apex_velocity_bounds_m_s: tuple[float, float],
    iterations: int = 20,
) -> float:
    """Sec. VII-B: move the next foot so the keyframe stays in its bounded set.

    ``step_length_m`` (e.g. from the step-to-step law) is kept when its next apex velocity lies in
    ``apex_velocity_bounds_m_s``; otherwise the length in ``step_length_bounds_m`` whose apex
    velocity meets the violated bound is found by bisection (the apex velocity decreases with the
    length once the foot is ahead of the CoM); when no length reaches it, the nearest end of the
    length bounds is returned [m].
    """
    low_l, high_l = step_length_bounds_m
    low_v, high_v = apex_velocity_bounds_m_s
    length = float(np.clip(step_length_m, low_l, high_l))
    apex = next_apex_velocity(com_x_m, com_v_m_s, length, omega_1_s)
    if low_v <= apex <= high_v:
        return length
    wanted = high_v if apex > high_v else low_v
    a, b = low_l, high_l
    value_a = next_apex_velocity(com_x_m, com_v_m_s, a, omega_1_s) - wanted
    value_b = next_apex_velocity(com_x_m, com_v_m_s, b, omega_1_s) - wanted
    if value_a * value_b > 0.0:
        return a if abs(value_a) < abs(value_b) else b
    for _ in range(iterations):
        middle = 0.5 * (a + b)
        value = next_apex_velocity(com_x_m, com_v_m_s, middle, omega_1_s) - wanted
        if value * value_a > 0.0:
            a, value_a = middle, value
        else:
            b = middle
    return 0.5 * (a + b)
