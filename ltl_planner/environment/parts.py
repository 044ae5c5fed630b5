"""The parts an Environment is made of besides its terrain: task regions, obstacles, the start
pose and the robot's geometric limits (paper Sec. III-A/B)."""

from dataclasses import dataclass

from ltl_planner.environment.geometry import AxisBox


@dataclass(frozen=True)
class Region:
    """A task region R_i: ``prop`` is true when the CoM's (x, y) lies inside ``shape``."""

    prop: str
    colour: str
    shape: object  # AxisBox or Polygon
    name: str = ""


@dataclass(frozen=True)
class Obstacle:
    """A solid box standing on the terrain; CoM and feet may never enter it (Alg. 1 line 8)."""

    name: str
    box: AxisBox
    height_m: float


@dataclass(frozen=True)
class StartPose:
    """Initial stance foot (x, y) [m], heading psi_0 [rad] and CoM state above it."""

    position_xy: tuple
    heading_rad: float
    com_height_m: float = 0.65
    com_velocity_mps: float = 0.5


@dataclass(frozen=True)
class RobotLimits:
    """Geometric limits used by the successor checks.

    Attributes:
        clearance_m: CoM samples and feet keep this distance from obstacles and the world edge.
        max_step_rise_m: largest |delta z_k| of one step (eq. 1); higher edges are cliffs.
        foot_edge_margin_m: a foot must have the same terrain height this far around it.
    """

    clearance_m: float = 0.1
    max_step_rise_m: float = 0.2
    foot_edge_margin_m: float = 0.05
