"""Contact and solver parameters of the PyBullet world, in one documented place."""

from dataclasses import dataclass


@dataclass(frozen=True)
class ContactParameters:
    """Friction and solver settings applied to every foot and terrain body.

    lateral_friction: Coulomb coefficient mu [-]; the QP's linearised friction cone uses the
        same value so that a force the QP deems feasible does not slip in simulation.
    spinning_friction / rolling_friction: zero, so the 1 cm sphere behaves as a point foot
        (no torsional or rolling moment).
    restitution: zero, feet do not bounce at touchdown.
    solver_iterations: PyBullet's constraint solver iterations per step (PyBullet default 50).
    erp / contact_erp: error reduction of joints and contacts (PyBullet defaults 0.2).
    """

    lateral_friction: float = 0.8
    spinning_friction: float = 0.0
    rolling_friction: float = 0.0
    restitution: float = 0.0
    solver_iterations: int = 50
    erp: float = 0.2
    contact_erp: float = 0.2
