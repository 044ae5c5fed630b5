"""Slack costs w_st ||η_st||^2 and w_sw ||η_sw||^2 of eq. (15a); the slacks live in eq. (15d, 15e)."""

import numpy as np

from qp_controller.problem import CostTerm, VariableLayout


def foot_slack_task(layout: VariableLayout, foot_index: int, weight: float) -> CostTerm:
    """Cost on one foot's slack; ``weight`` is w_st for a stance foot, w_sw for a swing foot."""
    jacobian = np.zeros((3, layout.size))
    jacobian[:, layout.slack(foot_index)] = np.eye(3)
    return CostTerm(f"foot_slack_{foot_index}", jacobian, np.zeros(3), weight)
