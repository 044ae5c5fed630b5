"""Joint posture task (added to eq. (15a)): resolves the leg redundancy left by the other tasks."""

import numpy as np

from qp_controller.problem import CostTerm, VariableLayout


def posture_task(layout: VariableLayout, joint_acceleration_rad_s2: np.ndarray, weight: float) -> CostTerm:
    """Cost on the actuated joint acceleration error [rad/s^2]."""
    jacobian = np.zeros((layout.na, layout.size))
    jacobian[:, 6 : layout.nv] = np.eye(layout.na)
    return CostTerm("posture", jacobian, joint_acceleration_rad_s2, weight)
