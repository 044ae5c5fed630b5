"""One step's swing-foot reference, terrain-aware when the plan knows its terrain.

The controller and the offline check (qp_controller.gait.swing_check) build references through
this one class, so what the check measures is what the robot is asked to do.

Within a step the target may move (DCM feedback until the target freezes); the shape follows it
only in ways that keep the reference continuous: the horizontal start phase is fixed at lift-off,
the apex only rises, and the descent, once begun, is not moved.
"""

from collections.abc import Callable

import numpy as np

from qp_controller.controller_config import FOOT_RADIUS_M, ControllerConfig
from qp_controller.swing_trajectory import SwingSample, SwingShape, plan_swing_shape, swing_sample_shaped

# The terrain-aware shape is re-planned when the target has moved this far since it was planned [m].
RESHAPE_DISTANCE_M = 0.01
# A target this much lower than the lift-off is a step down (swing_clearance_down_m applies) [m].
STEP_DOWN_M = 0.02


class StepSwing:
    """Swing reference of one step from ``start_in_world`` (sphere centres, world [m])."""

    def __init__(self, config: ControllerConfig, terrain_height_m: Callable[[float, float], float] | None,
                 start_in_world: np.ndarray, target_in_world: np.ndarray) -> None:
        self._config = config
        self._terrain = terrain_height_m if config.swing_terrain is not None else None
        self._start = np.array(start_in_world, dtype=float)
        self._shape: SwingShape | None = None
        self._shaped_target: np.ndarray | None = None
        if self._terrain is not None:
            self._reshape(np.asarray(target_in_world, dtype=float), phase=0.0)

    @property
    def shape(self) -> SwingShape:
        """The current shape (for a swing without terrain: the apex over the higher end)."""
        return self._shape if self._shape is not None else self._flat_shape(self._shaped_target_or_start())

    def _shaped_target_or_start(self) -> np.ndarray:
        return self._shaped_target if self._shaped_target is not None else self._start

    def _clearance_m(self, target: np.ndarray) -> float:
        cfg = self._config
        if cfg.swing_clearance_down_m is not None and target[2] < self._start[2] - STEP_DOWN_M:
            # Stepping down: the swing shank crosses the edge it steps off, so it needs more lift.
            return cfg.swing_clearance_down_m
        return cfg.swing_clearance_m

    def _flat_shape(self, target: np.ndarray) -> SwingShape:
        cfg = self._config
        apex = max(self._start[2], target[2]) + self._clearance_m(target)
        return SwingShape(apex, cfg.swing_apex_phase, 0.0, cfg.swing_horizontal_end_phase, cfg.swing_apex_phase)

    def _reshape(self, target: np.ndarray, phase: float) -> None:
        cfg = self._config
        previous = self._shape
        shape = plan_swing_shape(
            self._start, target, self._terrain, cfg.swing_terrain, self._clearance_m(target), FOOT_RADIUS_M,
            cfg.swing_apex_phase, cfg.swing_horizontal_end_phase,
            None if previous is None else previous.horizontal_start_phase,
        )
        if previous is not None:
            descent = shape.descent_start_phase
            if phase >= previous.descent_start_phase:
                descent = previous.descent_start_phase  # descending: keep the descent where it began
            elif descent < phase:
                descent = phase  # holding at the apex: the descent cannot start in the past
            shape = SwingShape(max(shape.apex_z_in_world_m, previous.apex_z_in_world_m), shape.rise_end_phase,
                               shape.horizontal_start_phase, shape.horizontal_end_phase, descent)
        self._shape = shape
        self._shaped_target = target.copy()

    def sample(self, target_in_world: np.ndarray, elapsed_s: float, duration_s: float) -> SwingSample:
        """Reference ``elapsed_s`` into a swing of ``duration_s`` towards ``target_in_world``."""
        cfg = self._config
        target = np.asarray(target_in_world, dtype=float)
        if self._terrain is None:
            shape = self._flat_shape(target)
        else:
            if float(np.max(np.abs(target - self._shaped_target))) > RESHAPE_DISTANCE_M:
                self._reshape(target, elapsed_s / duration_s)
            shape = self._shape
        return swing_sample_shaped(self._start, target, elapsed_s, duration_s, shape, cfg.touchdown_speed_m_s)
