"""Keyframe states theta_k = (u_k, v_k) of paper Sec. III-C and their allowed values (Sec. VII-A)."""

from dataclasses import dataclass

# Order of the five keyframe dimensions (Example 3): heading change, step length, apex velocity,
# apex CoM height z(t_{k+1}), switching CoM height z(zeta_k).
DIMENSIONS = ("heading_change", "step_length", "apex_velocity", "apex_height", "switch_height")
# Symbols of Example 3 for the three allowed values of a dimension, in increasing order.
LEVEL_SYMBOLS = ("s", "m", "h")


@dataclass(frozen=True)
class KeyframeValues:
    """The three allowed values (small, medium, high) of each keyframe dimension.

    Attributes:
        heading_change_rad: delta psi_k [rad].
        step_length_m: l_k [m].
        apex_velocity_mps: x_dot_k(t_{k+1}) [m/s].
        apex_height_m: z_k(t_{k+1}) above the next stance foot [m].
        switch_height_m: z_k(zeta_k) above the line joining the two stance feet [m].
    """

    heading_change_rad: tuple = (-0.3, 0.0, 0.3)
    step_length_m: tuple = (0.4, 0.5, 0.6)
    apex_velocity_mps: tuple = (0.4, 0.5, 0.6)
    apex_height_m: tuple = (0.6, 0.65, 0.7)
    switch_height_m: tuple = (0.63, 0.65, 0.68)

    def values(self, dimension: int) -> tuple:
        """The allowed values of dimension index ``dimension`` (order of DIMENSIONS)."""
        return (self.heading_change_rad, self.step_length_m, self.apex_velocity_mps,
                self.apex_height_m, self.switch_height_m)[dimension]


@dataclass(frozen=True)
class Keyframe:
    """One keyframe state theta_k = (delta psi, l, apex velocity, z(t_{k+1}), z(zeta)) (Sec. III-C).

    ``indices`` are the value indices (0=s, 1=m, 2=h) in KeyframeValues, kept for lattice keys.
    """

    heading_change_rad: float
    step_length_m: float
    apex_velocity_mps: float
    apex_height_m: float
    switch_height_m: float
    indices: tuple

    @property
    def u(self) -> tuple:
        """Input u_k = (delta psi_k, l_k) of eq. (1)."""
        return (self.heading_change_rad, self.step_length_m)

    @property
    def v(self) -> tuple:
        """Constraints v_k = (apex velocity, z(t_{k+1}), z(zeta_k)) of Sec. II-B."""
        return (self.apex_velocity_mps, self.apex_height_m, self.switch_height_m)

    def symbols(self) -> str:
        """Example 3 notation, e.g. '(m, h, s, h, h)'."""
        return "(" + ", ".join(LEVEL_SYMBOLS[i] for i in self.indices) + ")"
