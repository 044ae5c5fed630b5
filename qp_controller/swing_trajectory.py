"""Swing-foot reference from piecewise-constant-acceleration profiles (paper Sec. VI).

Horizontal: one profile s(φ) that accelerates for the first half of the swing and decelerates
for the second (zero velocity at t_k and t_{k+1}). Vertical: two such profiles, up from the
lift-off height to the apex and down to the touchdown height (zero vertical velocity at t_k,
at the apex and at t_{k+1}).
"""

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


def _hermite_descent(s: float, z_top: float, z_end: float, speed_end: float, span_s: float) -> tuple[float, float, float]:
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
        position[2], velocity[2], acceleration[2] = z0 + sz * (apex - z0), dsz * rise_rate * (apex - z0), ddsz * rise_rate**2 * (apex - z0)
    elif phase <= 1.0:
        span = (1.0 - apex_phase) * duration_s
        position[2], velocity[2], acceleration[2] = _hermite_descent(
            (phase - apex_phase) / (1.0 - apex_phase), apex, target_in_world[2], touchdown_speed_m_s, span
        )
    else:
        position[2] = target_in_world[2] - touchdown_speed_m_s * (elapsed_s - duration_s)
        velocity[2], acceleration[2] = -touchdown_speed_m_s, 0.0
    return SwingSample(position, velocity, acceleration)
