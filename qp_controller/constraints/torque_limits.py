"""Torque limits of eq. (15f): -τ_max <= τ <= τ_max, from the URDF effort limits."""

import numpy as np

from qp_controller.problem import InequalityRows, VariableLayout


def torque_limit_constraint(layout: VariableLayout, effort_limit_nm: np.ndarray) -> InequalityRows:
    """One row per actuated joint [N m]."""
    C = np.zeros((layout.na, layout.size))
    C[:, layout.torques] = np.eye(layout.na)
    return InequalityRows("torque_limits", C, -effort_limit_nm, effort_limit_nm)
