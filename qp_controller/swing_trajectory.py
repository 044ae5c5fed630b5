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
