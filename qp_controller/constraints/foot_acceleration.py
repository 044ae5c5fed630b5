"""Foot acceleration equalities with slack: stance no-slip (15d, α = 0) and swing tracking (15e).

J_f q̈ + J̇_f q̇ = f̈_des + η_f, written as J_f q̈ - η_f = f̈_des - J̇_f q̇.
"""

import numpy as np

from qp_controller.model_terms import ModelTerms
from qp_controller.problem import EqualityRows, VariableLayout


def foot_acceleration_constraint(
    layout: VariableLayout, terms: ModelTerms, foot: str, foot_index: int, acceleration_in_world: np.ndarray
) -> EqualityRows:
    """Three rows for one foot; ``acceleration_in_world`` is zero for a stance foot [m/s^2]."""
    A = np.zeros((3, layout.size))
    A[:, layout.accelerations] = terms.foot_jacobians[foot]
    A[:, layout.slack(foot_index)] = -np.eye(3)
    return EqualityRows(f"foot_acceleration_{foot}", A, acceleration_in_world - terms.foot_drifts[foot])
