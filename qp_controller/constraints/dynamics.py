"""Floating-base and actuated dynamics of eq. (15b, 15c): H q̈ + C = J_c^T λ + B τ, all nv rows."""

import numpy as np

from qp_controller.model_terms import ModelTerms
from qp_controller.problem import EqualityRows, VariableLayout


def dynamics_constraint(layout: VariableLayout, terms: ModelTerms, feet: tuple[str, ...]) -> EqualityRows:
    """Rows 0..5 are eq. (15b) (unactuated base), rows 6.. are eq. (15c) with B_a = identity."""
    A = np.zeros((layout.nv, layout.size))
    A[:, layout.accelerations] = terms.mass_matrix
    for index, foot in enumerate(feet):
        A[:, layout.force(index)] = -terms.foot_jacobians[foot].T
    A[6:, layout.torques] = -np.eye(layout.na)
    return EqualityRows("dynamics", A, -terms.bias_forces)
