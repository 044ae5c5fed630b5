"""Closed-form sagittal motion of one step: two linear pendulums joined at the foot switch (Sec. IV-A).

Phase 1 (t_k <= t < zeta_k) is a pendulum about the stance foot at x = 0,
    x'' = w1^2 x,            x(0) = 0, x'(0) = v0,
phase 2 (zeta_k <= t <= t_{k+1}) a pendulum about the next foot at x = l,
    x'' = w2^2 (x - l),      x(T) = l, x'(T) = v1
(eq. 11 with the typo fixed, see docs/planner.md). Both conserve an orbital energy,
    E1 = x'^2 - w1^2 x^2 = v0^2,      E2 = x'^2 - w2^2 (x - l)^2 = v1^2,
so the switch point is where the two orbits cross in the phase plane (Fig. 3): the root in
[0, l] of  v0^2 + w1^2 x^2 = v1^2 + w2^2 (x - l)^2. This replaces the paper's epsilon-perturbation
integration; tests compare it with numerical integration.
"""

import math
from dataclasses import dataclass

import numpy as np

GRAVITY_MPS2 = 9.81


@dataclass(frozen=True)
class SwitchPoint:
    """Where and when the stance foot switches.

    Attributes:
        x_m: x_k(zeta_k), CoM position along the step [m].
        xdot_mps: x_dot_k(zeta_k) [m/s], the same on both orbits.
        phase1_duration_s: zeta_k - t_k [s].
        phase2_duration_s: t_{k+1} - zeta_k [s].
    """

    x_m: float
    xdot_mps: float
    phase1_duration_s: float
    phase2_duration_s: float

    @property
    def step_duration_s(self) -> float:
        return self.phase1_duration_s + self.phase2_duration_s


def pendulum_frequency(height_m: float) -> float:
    """omega = sqrt(g / z) of eq. (10) [1/s]."""
    return math.sqrt(GRAVITY_MPS2 / height_m)


def switch_point(v0_mps: float, omega1: float, length_m: float, v1_mps: float, omega2: float):
    """The orbit intersection of the two pendulums, or None when it is not inside (0, l).

    The difference E1(x) - E2(x) rises strictly on [0, l] (E1 grows, E2 shrinks), so there is
    at most one crossing, and one exactly when it changes sign there.
    """
    def gap(x):
        return v0_mps ** 2 + omega1 ** 2 * x ** 2 - v1_mps ** 2 - omega2 ** 2 * (x - length_m) ** 2

    if not (gap(0.0) < 0.0 < gap(length_m)):
        return None
    a = omega1 ** 2 - omega2 ** 2
    b = 2.0 * omega2 ** 2 * length_m
    c = v0_mps ** 2 - v1_mps ** 2 - omega2 ** 2 * length_m ** 2
    if abs(a) < 1e-12:
        x_s = -c / b
    else:
        # Numerically stable quadratic roots; keep the one in (0, l).
        q = -0.5 * (b + math.copysign(math.sqrt(b * b - 4 * a * c), b))
        roots = [q / a, c / q]
        x_s = min(roots, key=lambda r: abs(r - min(max(r, 0.0), length_m)))
    xdot_s = math.sqrt(v0_mps ** 2 + omega1 ** 2 * x_s ** 2)
    t1 = math.asinh(omega1 * x_s / v0_mps) / omega1
    t2 = math.asinh(omega2 * (length_m - x_s) / v1_mps) / omega2
    return SwitchPoint(x_s, xdot_s, t1, t2)


def sagittal_state(t_s, v0_mps: float, omega1: float, length_m: float, v1_mps: float, omega2: float,
                   switch: SwitchPoint):
    """x, x_dot, x_ddot [m, m/s, m/s^2] at local times ``t_s`` (0 = t_k), eq. (13) in closed form."""
    t = np.asarray(t_s, dtype=float)
    phase1 = t < switch.phase1_duration_s
    tau = t - switch.step_duration_s  # <= 0 in phase 2
    x1 = v0_mps / omega1 * np.sinh(omega1 * t)
    xd1 = v0_mps * np.cosh(omega1 * t)
    x2 = length_m + v1_mps / omega2 * np.sinh(omega2 * tau)
    xd2 = v1_mps * np.cosh(omega2 * tau)
    x = np.where(phase1, x1, x2)
    xd = np.where(phase1, xd1, xd2)
    xdd = np.where(phase1, omega1 ** 2 * x1, omega2 ** 2 * (x2 - length_m))
    return x, xd, xdd
