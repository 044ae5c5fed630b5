"""CoM acceleration task of eq. (15a): w_com ||J_com q̈ + J̇_com q̇ - ẍ_k||^2."""

import numpy as np

from qp_controller.model_terms import ModelTerms
from qp_controller.problem import CostTerm, VariableLayout


def com_task(layout: VariableLayout, terms: ModelTerms, com_acceleration_in_world: np.ndarray,
             weight: float) -> CostTerm:
    """Cost on the CoM acceleration error in world [m/s^2]."""
    jacobian = np.zeros((3, layout.size))
    jacobian[:, layout.accelerations] = terms.com_jacobian
    return CostTerm("com", jacobian, com_acceleration_in_world - terms.com_drift, weight)
