"""Duplicate detection lattice over (q, p_k, psi_k, CoM state) (paper Sec. V, our addition).

Two search states fall in one lattice cell when they share the automaton state, the keyframe
values of the CoM state at t_k (apex speed and height: exact, they are discrete), the stance foot
rounded to ``position_m`` in x and y, and the heading rounded to ``heading_rad``. The first state
to be expanded in a cell stands for all of them; successors are always generated from its exact
continuous state, so every plan stays exactly feasible, and the only approximation is possible
sub-optimality (measured in docs/planner.md against ``position_m`` -> 0).
"""

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Lattice:
    """Cell sizes of the duplicate-detection lattice."""

    position_m: float = 0.25
    heading_rad: float = 0.3

    def key(self, q: int, x: float, y: float, heading_rad: float, v0_mps: float, z0_m: float) -> tuple:
        wrapped = math.remainder(heading_rad, 2.0 * math.pi)
        return (q, round(x / self.position_m), round(y / self.position_m),
                round(wrapped / self.heading_rad) % max(1, round(2 * math.pi / self.heading_rad)),
                v0_mps, z0_m)

    def key_function(self):
        """key() of a SearchNode as one closure with the constants hoisted (called per generated node)."""
        inv_p, inv_h = 1.0 / self.position_m, 1.0 / self.heading_rad
        bins = max(1, round(2 * math.pi / self.heading_rad))
        two_pi, remainder = 2.0 * math.pi, math.remainder

        def key_of(node) -> tuple:
            return (node.q, round(node.x * inv_p), round(node.y * inv_p),
                    round(remainder(node.heading, two_pi) * inv_h) % bins, node.v0, node.z0)

        return key_of

    def values_key_function(self):
        """key() from the state's values (q, x, y, heading, v0, z0), before a SearchNode exists."""
        inv_p, inv_h = 1.0 / self.position_m, 1.0 / self.heading_rad
        bins = max(1, round(2 * math.pi / self.heading_rad))
        two_pi, remainder = 2.0 * math.pi, math.remainder

        def key_of(q, x, y, heading_rad, v0_mps, z0_m) -> tuple:
            return (q, round(x * inv_p), round(y * inv_p),
                    round(remainder(heading_rad, two_pi) * inv_h) % bins, v0_mps, z0_m)

        return key_of
