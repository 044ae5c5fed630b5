"""Environments of the planner: terrain, task regions, obstacles (paper Sec. III-A/B).

    from ltl_planner.environment import Environment
    env = Environment.from_yaml("config/environments/env1.yaml")
"""

from ltl_planner.environment.environment import Environment
from ltl_planner.environment.geometry import AxisBox, Polygon
from ltl_planner.environment.parts import Obstacle, Region, RobotLimits, StartPose
from ltl_planner.environment.terrain import Level, Ramp, Stairs, Terrain, TerrainBox

__all__ = ["AxisBox", "Environment", "Level", "Obstacle", "Polygon", "Ramp", "Region", "RobotLimits",
           "Stairs", "StartPose", "Terrain", "TerrainBox"]
