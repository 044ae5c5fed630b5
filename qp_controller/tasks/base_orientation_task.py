"""Base attitude task (added to eq. (15a)): the free-flyer angular acceleration in the base frame.

For Pinocchio's free-flyer, q̈[3:6] is the base angular acceleration in the base frame, with no
drift term, so the task is a plain selection.
"""

import numpy as np

from qp_controller.problem import CostTerm, VariableLayout


def base_orientation_task(
    layout: VariableLayout, angular_acceleration_in_base: np.ndarray, weights: tuple[float, float, float]
) -> CostTerm:
    """Cost on the base angular acceleration error [rad/s^2], one weight per base axis."""
    jacobian = np.zeros((3, layout.size))
    jacobian[:, 3:6] = np.eye(3)
    return CostTerm("base_orientation", jacobian, angular_acceleration_in_base, np.asarray(weights, dtype=float))
