"""The measured LIP state of one tick: CoM, divergent component of motion (DCM) and ω about the stance foot.

In qp_controller.gait because both the step adaptation and the tick references act on this one
measurement; it is taken once per tick, before the step clock moves, about the stance foot as it
was at the start of the tick.
"""

from dataclasses import dataclass

import numpy as np

from qp_controller.foot_placement import GRAVITY_M_S2, angular_momentum_velocity

# The LIP height ω is measured over is at least this, so ω stays bounded in a deep crouch [m].
MIN_LIP_HEIGHT_M = 0.3


@dataclass(frozen=True)
class LipState:
    """com_in_world: measured CoM [m]; dcm_in_world: measured DCM ξ = c + v / ω, xy [m];
    omega_1_s: ω = sqrt(g / (c_z - p_z)) of the measured height above the stance foot (eq. 10) [1/s]."""

    com_in_world: np.ndarray
    dcm_in_world: np.ndarray
    omega_1_s: float


def unmeasured_lip_state() -> LipState:
    """The state before the first tick: zeros, and ω not a number (nothing may use it yet)."""
    return LipState(np.zeros(3), np.zeros(2), float("nan"))


def measure_lip_state(com_in_world: np.ndarray, com_velocity_in_world: np.ndarray,
                      angular_momentum_about_com_in_world: np.ndarray, mass_kg: float, stance_z_in_world_m: float,
                      use_angular_momentum: bool) -> LipState:
    """The LIP state of the measured CoM position [m] and velocity [m/s] about a stance foot at
    height ``stance_z_in_world_m`` [m]. With ``use_angular_momentum`` the DCM's velocity is the
    centroidal momentum's ALIP velocity L_p / (m z) (foot_placement.angular_momentum_velocity; centroidal
    angular momentum [kg m^2/s], total mass [kg]), which the swing leg's reaction does not disturb."""
    height = max(float(com_in_world[2] - stance_z_in_world_m), MIN_LIP_HEIGHT_M)
    omega_1_s = float(np.sqrt(GRAVITY_M_S2 / height))
    velocity_eq = com_velocity_in_world[:2]
    if use_angular_momentum:
        velocity_eq = angular_momentum_velocity(com_velocity_in_world, angular_momentum_about_com_in_world, mass_kg,
                                                height)
    return LipState(com_in_world, com_in_world[:2] + velocity_eq / omega_1_s, omega_1_s)
