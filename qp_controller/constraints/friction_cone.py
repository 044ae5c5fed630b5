"""Linearised friction cone of eq. (15h) for a point contact on a horizontal-normal terrain.

The cone |λ_t| <= μ λ_n is replaced by the inscribed four-sided pyramid
|λ_x| <= μ/√2 λ_n, |λ_y| <= μ/√2 λ_n, which is conservative: every force it admits is inside the
true cone. A swinging foot gets 0 <= λ_n <= 0, i.e. no force at all.
"""

import numpy as np

from qp_controller.problem import InequalityRows, VariableLayout

#: Finite stand-in for an absent bound (ProxSuite treats |bound| >= 1e20 as infinite).
UNBOUNDED = 1e20


def friction_cone_constraint(
    layout: VariableLayout, foot_index: int, in_stance: bool, friction_coefficient: float, max_normal_force_n: float
) -> InequalityRows:
    """Five rows: four pyramid faces (<= 0) and the normal force range [N]."""
    mu = friction_coefficient / np.sqrt(2.0)
    faces = np.array([[1.0, 0.0, -mu], [-1.0, 0.0, -mu], [0.0, 1.0, -mu], [0.0, -1.0, -mu], [0.0, 0.0, 1.0]])
    C = np.zeros((5, layout.size))
    C[:, layout.force(foot_index)] = faces
    lower = np.array([-UNBOUNDED, -UNBOUNDED, -UNBOUNDED, -UNBOUNDED, 0.0])
    upper = np.array([0.0, 0.0, 0.0, 0.0, max_normal_force_n if in_stance else 0.0])
    return InequalityRows(f"friction_cone_{foot_index}", C, lower, upper)
