"""The walking controller's configuration: gains, timing, limits (one concept per file).

Pure data; qp_controller.walking_controller and the offline checks (qp_controller.gait) read it.
"""

from dataclasses import dataclass, field

from qp_controller.foot_placement import PlacementLimits
from qp_controller.references import QpWeights
from qp_controller.solve import SolverSettings
from qp_controller.swing_trajectory import SwingTerrainSettings

#: Radius of the sphere feet (config/robot/biped.urdf): foot targets are sphere centres [m].
FOOT_RADIUS_M = 0.01


@dataclass(frozen=True)
class ControllerConfig:
    """Gains [1/s^2, 1/s], timing and limits of the walking controller."""

    weights: QpWeights = field(default_factory=QpWeights)
    # No wall-clock guard: a result must not depend on how busy the machine is (SolverSettings'
    # iteration caps bound a solve; docs/faults_control.md, "Solver settings").
    solver: SolverSettings = field(default_factory=lambda: SolverSettings(wall_clock_guard_s=float("inf")))
    placement: PlacementLimits = field(default_factory=PlacementLimits)
    stop_ticks: int = 10
    friction_coefficient: float = 0.8
    com_height_kp: float = 100.0
    com_height_kd: float = 20.0
    # Fraction of the next foothold's level change the CoM height reference takes during the stance.
    com_level_anticipation: float = 0.0
    dcm_gain: float = 3.0
    swing_kp: float = 600.0
    swing_kd: float = 50.0
    swing_clearance_m: float = 0.08
    # Swing apex above the higher end when the target is lower than the lift-off (None: as above).
    swing_clearance_down_m: float | None = None
    swing_target_freeze_phase: float = 0.8
    touchdown_min_phase: float = 0.7
    # A swing-foot contact this far (or more) above or below the target's height is not a touchdown
    # (an edge caught on the way) [m]; the swing goes on.
    touchdown_level_tolerance_m: float = 0.03
    touchdown_sink_m: float = 0.0
    touchdown_speed_m_s: float = 0.3
    swing_apex_phase: float = 0.45
    swing_horizontal_end_phase: float = 0.85
    # Terrain-aware swing (apex over the padded path, lift before moving near a riser, descent past
    # the last higher point) for plans with a terrain; None: the apex only clears the higher end.
    swing_terrain: SwingTerrainSettings | None = field(default_factory=SwingTerrainSettings)
    base_kp: float = 150.0
    base_kd: float = 25.0
    base_yaw_kp: float = 10.0
    base_yaw_kd: float = 4.0
    posture_kp: float = 50.0
    posture_kd: float = 10.0
    knee_posture_rad: float = 0.6
    safe_kp: float = 150.0
    safe_kd: float = 8.0
    time_step_s: float = 1e-3
    # Ticks from the state a command answers to the tick that applies it (sim_node's
    # actuation_delay_ticks): compute solves at the state predicted that far ahead
    # (qp_controller/delay_compensation.py) [ticks].
    actuation_delay_ticks: int = 0
    use_angular_momentum: bool = True
    adapt_step_timing: bool = True
    relative_placement: bool = False
    balance_steps: int = 12
    step_double_support_s: float = 0.0
    stance_hip_yaw_posture: bool = True
    # In the inter-step double support the two contacts can exert a yaw moment: weight yaw up.
    double_support_base_orientation_weights: tuple[float, float, float] = (1e5, 1e5, 1e5)
    balance_step_duration_s: float = 0.4
    placement_integral_gain: float = 0.0
    prediction_bias_rate: float = 0.5
    prediction_bias_max_m: float = 0.05
    placement_integral_max_m: float = 0.3
    timing_clamp_tolerance_m: float = 0.01
    min_step_duration_s: float = 0.3
    min_remaining_swing_s: float = 0.12
    placement_decay_per_step: float = 0.6
