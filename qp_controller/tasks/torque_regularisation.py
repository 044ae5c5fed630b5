"""Torque-change regularisation w_τ ||τ - τ_pre||^2 of eq. (15a), plus a tiny absolute term."""

import numpy as np

from qp_controller.problem import CostTerm, VariableLayout


def torque_change_task(layout: VariableLayout, previous_torques_nm: np.ndarray, weight: float) -> CostTerm:
    """Penalise the change of torque from the previous tick [N m]."""
    jacobian = np.zeros((layout.na, layout.size))
    jacobian[:, layout.torques] = np.eye(layout.na)
    return CostTerm("torque_change", jacobian, previous_torques_nm, weight)


def torque_magnitude_task(layout: VariableLayout, weight: float) -> CostTerm:
    """Penalise torque magnitude so that redundant solutions pick the smaller effort."""
    jacobian = np.zeros((layout.na, layout.size))
    jacobian[:, layout.torques] = np.eye(layout.na)
    return CostTerm("torque", jacobian, np.zeros(layout.na), weight)
