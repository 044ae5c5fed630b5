"""Per-tick controller diagnostics (mirrors ltl_locomotion_msgs/ControllerDiagnostics)."""

from dataclasses import dataclass

import numpy as np

#: Gait phases reported in ControllerDiagnostics.phase.
PHASE_STOP = "stop"
PHASE_DOUBLE_SUPPORT = "double_support"
PHASE_SINGLE_SUPPORT_LEFT = "single_support_left"
PHASE_SINGLE_SUPPORT_RIGHT = "single_support_right"
PHASE_DONE = "done"
PHASE_FALLEN = "fallen"


@dataclass(frozen=True)
class ControllerDiagnostics:
    """One tick's report. Times in seconds; errors are planned minus measured, world frame."""

    time_s: float
    qp_solve_time_s: float
    tick_compute_time_s: float
    qp_iterations: int
    solver_status: str
    safe_command_active: bool
    safe_command_count: int
    com_position_error: np.ndarray
    com_velocity_error: np.ndarray
    swing_foot_error_m: float
    foot_placement_error_m: float
    step_index: int
    steps_completed: int
    phase: str
