"""Joint position limits of eq. (15g), enforced on accelerations over a short horizon.

q + q̇ h + 1/2 q̈ h^2 in [q_min, q_max]  =>  q̈ in [2 (q_min - q - q̇ h) / h^2, 2 (q_max - q - q̇ h) / h^2].
When a joint is already outside its range the bound would be infeasible with the others, so the
interval is widened to contain the braking acceleration -q̇ / h (move back, never further out).
"""

import numpy as np

from qp_controller.model_terms import ModelTerms
from qp_controller.problem import InequalityRows, VariableLayout


def joint_limit_bounds(
    q_rad: np.ndarray, qd_rad_s: np.ndarray, lower_rad: np.ndarray, upper_rad: np.ndarray, horizon_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds on the actuated q̈ [rad/s^2] of eq. (15g) (module docstring)."""
    h = horizon_s
    lower = 2.0 * (lower_rad - q_rad - qd_rad_s * h) / h**2
    upper = 2.0 * (upper_rad - q_rad - qd_rad_s * h) / h**2
    braking = -qd_rad_s / h
    lower = np.minimum(lower, np.minimum(braking, upper))
    upper = np.maximum(upper, np.maximum(braking, lower))
    return lower, upper


def joint_limit_constraint(
    layout: VariableLayout, terms: ModelTerms, lower_rad: np.ndarray, upper_rad: np.ndarray, horizon_s: float
) -> InequalityRows:
    """One row per actuated joint on q̈ [rad/s^2]."""
    lower, upper = joint_limit_bounds(
        terms.joint_positions_rad, terms.joint_velocities_rad_s, lower_rad, upper_rad, horizon_s
    )
    C = np.zeros((layout.na, layout.size))
    C[:, 6 : layout.nv] = np.eye(layout.na)
    return InequalityRows("joint_limits", C, lower, upper)
