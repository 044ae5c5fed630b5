"""Swing-foot reference from piecewise-constant-acceleration profiles (paper Sec. VI).

Horizontal: one profile s(φ) that accelerates for the first half of the swing and decelerates
for the second (zero velocity at t_k and t_{k+1}). Vertical: two such profiles, up from the
lift-off height to the apex and down to the touchdown height (zero vertical velocity at t_k,
at the apex and at t_{k+1}).
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SwingSample:
    """Swing-foot reference in world: position [m], velocity [m/s], acceleration [m/s^2]."""

    position_in_world: np.ndarray
    velocity_in_world: np.ndarray
    acceleration_in_world: np.ndarray


def _bang_bang(phase: float) -> tuple[float, float, float]:
    """s, ds/dφ, d2s/dφ2 of the unit constant-acceleration profile on φ in [0, 1]."""
    if phase < 0.5:
        return 2.0 * phase * phase, 4.0 * phase, 4.0
    rest = 1.0 - phase
    return 1.0 - 2.0 * rest * rest, 4.0 * rest, -4.0


def swing_sample(
    start_in_world: np.ndarray,
    target_in_world: np.ndarray,
    elapsed_s: float,
    duration_s: float,
    clearance_m: float,
) -> SwingSample:
    """Reference at ``elapsed_s`` of a swing of ``duration_s`` from start to target.

    The apex is ``clearance_m`` above the higher of the two end heights, reached at mid-swing.
    Beyond the duration the reference stays at the target with zero velocity.
    """
    phase = float(np.clip(elapsed_s / duration_s, 0.0, 1.0))
    s, ds, dds = _bang_bang(phase)
    rate = 1.0 / duration_s
    delta = target_in_world - start_in_world
    position = start_in_world + s * delta
    velocity = ds * rate * delta
    acceleration = dds * rate * rate * delta
    if phase >= 1.0:
        velocity = np.zeros(3)
        acceleration = np.zeros(3)
    apex = max(start_in_world[2], target_in_world[2]) + clearance_m
    if phase < 0.5:
        half, z0, z1 = phase / 0.5, start_in_world[2], apex
    else:
        half, z0, z1 = (phase - 0.5) / 0.5, apex, target_in_world[2]
    sz, dsz, ddsz = _bang_bang(min(half, 1.0))
    half_rate = rate / 0.5
    position[2] = z0 + sz * (z1 - z0)
    velocity[2] = 0.0 if phase >= 1.0 else dsz * half_rate * (z1 - z0)
    acceleration[2] = 0.0 if phase >= 1.0 else ddsz * half_rate * half_rate * (z1 - z0)
    return SwingSample(position, velocity, acceleration)


def _hermite_descent(s: float, z_top: float, z_end: float, speed_end: float,
                     span_s: float) -> tuple[float, float, float]:
    """Cubic from z_top (zero velocity) to z_end arriving with downward ``speed_end`` [m, m/s, m/s^2]."""
    h00, h01, h11 = 2 * s**3 - 3 * s**2 + 1, -2 * s**3 + 3 * s**2, s**3 - s**2
    d00, d01, d11 = 6 * s**2 - 6 * s, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    a00, a01, a11 = 12 * s - 6, -12 * s + 6, 6 * s - 2
    slope = -speed_end * span_s
    z = h00 * z_top + h01 * z_end + h11 * slope
    dz = (d00 * z_top + d01 * z_end + d11 * slope) / span_s
    ddz = (a00 * z_top + a01 * z_end + a11 * slope) / span_s**2
    return z, dz, ddz


def swing_sample_timed(
    start_in_world: np.ndarray,
    target_in_world: np.ndarray,
    elapsed_s: float,
    duration_s: float,
    clearance_m: float,
    apex_phase: float = 0.45,
    horizontal_end_phase: float = 0.8,
    touchdown_speed_m_s: float = 0.3,
) -> SwingSample:
    """Swing reference whose touchdown time is well defined (used by the walking controller).

    Horizontal: the piecewise-constant-acceleration profile of Sec. VI, completed at
    ``horizontal_end_phase`` so that the foot comes down onto the target from above (stairs).
    Vertical: a constant-acceleration rise to the apex (``clearance_m`` above the higher end) at
    ``apex_phase``, then a cubic descent that reaches the target height exactly at ``duration_s``
    with a downward speed ``touchdown_speed_m_s``. The paper's profile arrives with zero vertical
    velocity, which makes the contact instant depend on millimetres of tracking error (early
    touchdowns were measured to slow the gait down step after step); past ``duration_s`` the
    reference keeps descending at that speed until contact is detected.
    """
    phase = elapsed_s / duration_s
    horizontal = min(max(phase / horizontal_end_phase, 0.0), 1.0)
    s, ds, dds = _bang_bang(horizontal)
    rate = 1.0 / (horizontal_end_phase * duration_s)
    delta = target_in_world - start_in_world
    position = start_in_world + s * delta
    velocity = ds * rate * delta if horizontal < 1.0 else np.zeros(3)
    acceleration = dds * rate * rate * delta if horizontal < 1.0 else np.zeros(3)
    apex = max(start_in_world[2], target_in_world[2]) + clearance_m
    if phase < apex_phase:
        rise_rate = 1.0 / (apex_phase * duration_s)
        sz, dsz, ddsz = _bang_bang(max(phase, 0.0) / apex_phase)
        z0 = start_in_world[2]
        position[2], velocity[2], acceleration[2] = (z0 + sz * (apex - z0), dsz * rise_rate * (apex - z0),
                                                     ddsz * rise_rate**2 * (apex - z0))
    elif phase <= 1.0:
        span = (1.0 - apex_phase) * duration_s
        position[2], velocity[2], acceleration[2] = _hermite_descent(
            (phase - apex_phase) / (1.0 - apex_phase), apex, target_in_world[2], touchdown_speed_m_s, span
        )
    else:
        position[2] = target_in_world[2] - touchdown_speed_m_s * (elapsed_s - duration_s)
        velocity[2], acceleration[2] = -touchdown_speed_m_s, 0.0
    return SwingSample(position, velocity, acceleration)


# ---------------------------------------------------------------------- terrain-aware swing


@dataclass(frozen=True)
class SwingTerrainSettings:
    """How a swing clears the terrain under its path (lengths [m], phases of the swing [-]).

    pad_m: half width of the band along the path that must clear the terrain (foot sphere and
    the shank above it; the band ends at the path's ends: the foot never goes beyond its target).
    apex_margin_m: the apex stands this far above the highest terrain in that band (foot sphere
    bottom). late_start_phase / late_start_step_phase / rise_margin_m: when terrain higher than
    the lift-off lies under the path and the foot, moving at once, would come within
    rise_margin_m of it while it rises, it only lifts before it moves forward, for the shortest
    of late_start_step_phase, 2 x that, ... up to late_start_phase that keeps that margin. descent_past_m: the descent
    starts once the foot is this far past the last path point whose band is higher than the
    target. max_descent_progress: the descent starts no later than this fraction of the path
    (IHMC's CollisionFreeSwingCalculator keeps the foot high until 85 % of the path).
    sample_spacing_m: spacing of the terrain samples along the path. level_tolerance_m: terrain
    within this of a level counts as that level.
    """

    pad_m: float = 0.05
    apex_margin_m: float = 0.05
    late_start_phase: float = 0.25
    late_start_step_phase: float = 0.05
    rise_margin_m: float = 0.02
    descent_past_m: float = 0.04
    max_descent_progress: float = 0.85
    sample_spacing_m: float = 0.02
    level_tolerance_m: float = 0.005


@dataclass(frozen=True)
class SwingShape:
    """Timing and height of one swing in phase φ in [0, 1] of the swing.

    apex_z_in_world_m: apex height of the foot centre [m]. rise_end_phase: the apex is reached at
    this phase. horizontal_start_phase / horizontal_end_phase: the horizontal profile runs between
    these phases. descent_start_phase: the foot leaves the apex at this phase.
    """

    apex_z_in_world_m: float
    rise_end_phase: float
    horizontal_start_phase: float
    horizontal_end_phase: float
    descent_start_phase: float


def padded_terrain_height_m(terrain_height_m: Callable[[float, float], float], x: float, y: float,
                            pad_m: float) -> float:
    """Highest terrain [m] at (x, y) and on a ring of eight points ``pad_m`` around it."""
    best = terrain_height_m(x, y)
    if pad_m <= 0.0:
        return best
    for dx, dy in _RING:
        best = max(best, terrain_height_m(x + pad_m * dx, y + pad_m * dy))
    return best


_RING = tuple((float(np.cos(a)), float(np.sin(a))) for a in np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False))


def _path_profile(start: np.ndarray, target: np.ndarray, terrain_height_m, settings: SwingTerrainSettings):
    """(path fractions, band heights [m], path length [m]): the highest terrain across the band of
    half width ``pad_m`` at ``sample_spacing_m`` along start -> target (xy)."""
    dx, dy = float(target[0] - start[0]), float(target[1] - start[1])
    length = float(np.hypot(dx, dy))
    count = max(int(np.ceil(length / settings.sample_spacing_m)), 1) + 1
    fractions = np.linspace(0.0, 1.0, count)
    nx, ny = (-dy / length, dx / length) if length > 0.0 else (0.0, 0.0)
    offsets = [settings.pad_m * w for w in (-1.0, -0.5, 0.0, 0.5, 1.0)] if length > 0.0 else [0.0]
    heights = np.array([
        max(terrain_height_m(float(start[0] + f * dx + o * nx), float(start[1] + f * dy + o * ny)) for o in offsets)
        for f in fractions
    ])
    return fractions, heights, length


def _rise_clears(start, target, shape: SwingShape, terrain_height_m, settings: SwingTerrainSettings,
                 foot_radius_m: float, duration_s: float = 1.0) -> bool:
    """True when, while it rises, the foot's bottom stays ``rise_margin_m`` above the terrain higher
    than the lift-off within ``pad_m`` of it (outside ``pad_m`` of the lift-off point)."""
    start_level = start[2] - foot_radius_m
    for phase in np.linspace(0.0, shape.rise_end_phase, 24):
        x, y, z = swing_sample_shaped(start, target, phase * duration_s, duration_s, shape).position_in_world
        if np.hypot(x - start[0], y - start[1]) < settings.pad_m:
            continue
        highest = padded_terrain_height_m(terrain_height_m, float(x), float(y), settings.pad_m)
        if highest > start_level + settings.level_tolerance_m and z - foot_radius_m - highest < settings.rise_margin_m:
            return False
    return True


def _phase_of_progress(progress: float, start_phase: float, end_phase: float) -> float:
    """Swing phase at which the constant-acceleration horizontal profile has covered ``progress``."""
    progress = min(max(progress, 0.0), 1.0)
    u = np.sqrt(progress / 2.0) if progress < 0.5 else 1.0 - np.sqrt((1.0 - progress) / 2.0)
    return float(start_phase + u * (end_phase - start_phase))


def plan_swing_shape(
    start_in_world: np.ndarray,
    target_in_world: np.ndarray,
    terrain_height_m: Callable[[float, float], float],
    settings: SwingTerrainSettings,
    clearance_m: float,
    foot_radius_m: float,
    rise_end_phase: float = 0.45,
    horizontal_end_phase: float = 0.85,
    horizontal_start_phase: float | None = None,
) -> SwingShape:
    """The swing's apex and timing that keep its padded path clear of the terrain (settings' docstring).

    The apex is the higher of ``clearance_m`` above the higher end and ``apex_margin_m`` above the
    highest padded terrain under the straight path (foot centres: one ``foot_radius_m`` higher).
    ``horizontal_start_phase`` given: kept (a swing under way must not jump back); None: decided
    from the risers near the lift-off.
    """
    fractions, heights, length = _path_profile(start_in_world, target_in_world, terrain_height_m, settings)
    apex = max(max(start_in_world[2], target_in_world[2]) + clearance_m,
               float(np.max(heights)) + foot_radius_m + settings.apex_margin_m)
    if horizontal_start_phase is None:
        horizontal_start_phase = 0.0
        if np.any(heights > start_in_world[2] - foot_radius_m + settings.level_tolerance_m):
            # Lift before moving, no longer than the riser needs (a late start speeds the horizontal up).
            candidates = np.arange(settings.late_start_step_phase, settings.late_start_phase + 1e-9,
                                   settings.late_start_step_phase)
            horizontal_start_phase = float(candidates[-1]) if candidates.size else settings.late_start_phase
            for candidate in (0.0, *candidates):
                trial = SwingShape(apex, rise_end_phase, float(candidate), horizontal_end_phase, rise_end_phase)
                if _rise_clears(start_in_world, target_in_world, trial, terrain_height_m, settings, foot_radius_m):
                    horizontal_start_phase = float(candidate)
                    break
    higher = np.nonzero(heights > target_in_world[2] - foot_radius_m + settings.level_tolerance_m)[0]
    descent = rise_end_phase
    if higher.size and length > 0.0:
        clear = min(fractions[higher[-1]] + settings.descent_past_m / length, settings.max_descent_progress)
        descent = max(descent, _phase_of_progress(clear, horizontal_start_phase, horizontal_end_phase))
    return SwingShape(apex, rise_end_phase, horizontal_start_phase, horizontal_end_phase, descent)


def swing_sample_shaped(
    start_in_world: np.ndarray,
    target_in_world: np.ndarray,
    elapsed_s: float,
    duration_s: float,
    shape: SwingShape,
    touchdown_speed_m_s: float = 0.3,
) -> SwingSample:
    """Swing reference of ``shape`` (as swing_sample_timed, with a hold at the apex).

    Horizontal: the constant-acceleration profile between the shape's horizontal phases. Vertical:
    a constant-acceleration rise to the apex, a hold until ``descent_start_phase``, then a cubic
    descent reaching the target height at ``duration_s`` moving down at ``touchdown_speed_m_s``;
    past ``duration_s`` the reference keeps descending at that speed until contact is detected.
    """
    phase = elapsed_s / duration_s
    h0, h1 = shape.horizontal_start_phase, shape.horizontal_end_phase
    horizontal = min(max((phase - h0) / (h1 - h0), 0.0), 1.0)
    s, ds, dds = _bang_bang(horizontal)
    rate = 1.0 / ((h1 - h0) * duration_s)
    delta = target_in_world - start_in_world
    position = start_in_world + s * delta
    moving = phase >= h0 and horizontal < 1.0
    velocity = ds * rate * delta if moving else np.zeros(3)
    acceleration = dds * rate * rate * delta if moving else np.zeros(3)
    apex = shape.apex_z_in_world_m
    if phase < shape.rise_end_phase:
        rise_rate = 1.0 / (shape.rise_end_phase * duration_s)
        sz, dsz, ddsz = _bang_bang(max(phase, 0.0) / shape.rise_end_phase)
        z0 = start_in_world[2]
        position[2], velocity[2], acceleration[2] = (z0 + sz * (apex - z0), dsz * rise_rate * (apex - z0),
                                                     ddsz * rise_rate**2 * (apex - z0))
    elif phase < shape.descent_start_phase:
        position[2], velocity[2], acceleration[2] = apex, 0.0, 0.0
    elif phase <= 1.0:
        span = (1.0 - shape.descent_start_phase) * duration_s
        position[2], velocity[2], acceleration[2] = _hermite_descent(
            (phase - shape.descent_start_phase) / (1.0 - shape.descent_start_phase), apex, target_in_world[2],
            touchdown_speed_m_s, span,
        )
    else:
        position[2] = target_in_world[2] - touchdown_speed_m_s * (elapsed_s - duration_s)
        velocity[2], acceleration[2] = -touchdown_speed_m_s, 0.0
    return SwingSample(position, velocity, acceleration)
