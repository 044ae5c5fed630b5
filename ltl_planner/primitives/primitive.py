"""One motion primitive of Sec. IV in the local frame of its step, and its global transform (eq. 14)."""

import math
from dataclasses import dataclass

import numpy as np

from ltl_planner.exceptions import PrimitiveError
from ltl_planner.primitives.keyframe import Keyframe
from ltl_planner.primitives.lip import pendulum_frequency, sagittal_state, switch_point


@dataclass(frozen=True)
class SurfacePlanes:
    """The two CoM planes z = gamma_i x + nu_i of eq. (7) (local frame, z above the stance foot) [m]."""

    gamma1: float
    nu1: float
    gamma2: float
    nu2: float


class MotionPrimitive:
    """CoM trajectory of one step for a start state (v0, z0) and keyframe theta_k (eqs. 7-13).

    The sagittal motion x(t) does not depend on the terrain, so it is computed once here and
    sampled every ``sample_period_s`` (plus the step end); the height z(t) depends on the step's
    rise delta z_k only through the planes (Sec. IV-B) and is evaluated per use by ``heights``.
    Local frame: origin at the stance foot p_k, x along the heading psi_k; y stays 0 because the
    next foot lies on the local x axis (eq. 1).
    """

    def __init__(self, v0_mps: float, z0_m: float, keyframe: Keyframe, sample_period_s: float):
        self.v0_mps = v0_mps
        self.z0_m = z0_m
        self.keyframe = keyframe
        self.omega1 = pendulum_frequency(z0_m)
        self.omega2 = pendulum_frequency(keyframe.apex_height_m)
        switch = switch_point(v0_mps, self.omega1, keyframe.step_length_m, keyframe.apex_velocity_mps,
                              self.omega2)
        if switch is None:
            raise PrimitiveError(
                f"keyframe {keyframe.symbols()} (l={keyframe.step_length_m} m, apex velocity "
                f"{keyframe.apex_velocity_mps} m/s, apex height {keyframe.apex_height_m} m) from v0={v0_mps} "
                f"m/s, z0={z0_m} m: the pendulum orbits do not cross inside (0, l). Fix: pick values with "
                f"v0^2 < v1^2 + g l^2 / z1 and v1^2 < v0^2 + g l^2 / z0.", keyframe)
        self.switch = switch
        self.duration_s = switch.step_duration_s
        n = int(math.floor(self.duration_s / sample_period_s - 1e-9))
        times = np.arange(1, n + 1) * sample_period_s
        # Sample times t_k + j dt for j >= 1, and the step end t_{k+1} (t_k belongs to the previous step).
        self.sample_times_s = np.append(times, self.duration_s)
        self.x, self.xdot, self.xddot = sagittal_state(
            self.sample_times_s, v0_mps, self.omega1, keyframe.step_length_m, keyframe.apex_velocity_mps,
            self.omega2, switch)
        self.x[-1] = keyframe.step_length_m  # exact boundary condition at t_{k+1}
        self.xdot[-1] = keyframe.apex_velocity_mps
        self.in_phase1 = self.sample_times_s < switch.phase1_duration_s
        for array in (self.sample_times_s, self.x, self.xdot, self.xddot, self.in_phase1):
            array.setflags(write=False)

    def planes(self, rise_m: float) -> SurfacePlanes:
        """Plane constants of Sec. IV-B for a step rising ``rise_m`` (delta z_k).

        z(zeta_k) is measured above the straight line joining the two feet, so that on stairs the
        switch height keeps its meaning; z(t_{k+1}) is above the next foot (eq. 10).
        """
        length = self.keyframe.step_length_m
        x_s = self.switch.x_m
        z_s = self.keyframe.switch_height_m + rise_m * x_s / length
        gamma1 = (z_s - self.z0_m) / x_s
        gamma2 = (rise_m + self.keyframe.apex_height_m - z_s) / (length - x_s)
        return SurfacePlanes(gamma1, self.z0_m, gamma2, z_s - gamma2 * x_s)

    def heights(self, rise_m: float):
        """z, z_dot, z_ddot of the samples above the stance foot [m, m/s, m/s^2] (eq. 7)."""
        p = self.planes(rise_m)
        gamma = np.where(self.in_phase1, p.gamma1, p.gamma2)
        nu = np.where(self.in_phase1, p.nu1, p.nu2)
        return gamma * self.x + nu, gamma * self.xdot, gamma * self.xddot

    def state_at(self, t_s, rise_m: float):
        """Local (x, xdot, xddot, z, zdot, zddot) at arbitrary local times (closed form, eq. 13)."""
        k = self.keyframe
        x, xd, xdd = sagittal_state(t_s, self.v0_mps, self.omega1, k.step_length_m, k.apex_velocity_mps,
                                    self.omega2, self.switch)
        p = self.planes(rise_m)
        phase1 = np.asarray(t_s) < self.switch.phase1_duration_s
        gamma = np.where(phase1, p.gamma1, p.gamma2)
        nu = np.where(phase1, p.nu1, p.nu2)
        return x, xd, xdd, gamma * x + nu, gamma * xd, gamma * xdd

    def step_cost(self, rise_m: float, r_matrix, g_matrix) -> float:
        """rho(c(t_k), c(t_{k+1})) + u^T R u + v^T G v of Alg. 1 line 10 / eq. (18).

        rho is the 6-D distance between the CoM states at the step's start and end, both taken in
        this step's frame (the velocity at t_k points along psi_k).
        """
        k = self.keyframe
        p = self.planes(rise_m)
        delta = np.array([
            k.step_length_m, 0.0, rise_m + k.apex_height_m - self.z0_m,
            k.apex_velocity_mps - self.v0_mps, 0.0, p.gamma2 * k.apex_velocity_mps - p.gamma1 * self.v0_mps,
        ])
        u = np.array(k.u)
        v = np.array(k.v)
        return float(np.linalg.norm(delta) + u @ r_matrix @ u + v @ g_matrix @ v)


def to_world(x_local, z_local, foot_in_world, heading_rad: float):
    """World (x, y, z) of local sagittal samples: eq. (14) with y_local = 0."""
    c, s = math.cos(heading_rad), math.sin(heading_rad)
    return (foot_in_world[0] + c * np.asarray(x_local), foot_in_world[1] + s * np.asarray(x_local),
            foot_in_world[2] + np.asarray(z_local))
