"""The world a plan lives in: terrain, task regions, obstacles, start pose (paper Sec. III-A/B).

Load one with ``Environment.from_yaml(path)``; see docs/planner.md for the schema.
"""

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ltl_planner.environment.geometry import AxisBox
from ltl_planner.environment.loader import check_environment, read_environment
from ltl_planner.environment.parts import RobotLimits, StartPose
from ltl_planner.environment.terrain import Terrain, TerrainBox
from ltl_planner.primitives.keyframe import KeyframeValues

# Steepest terrain a point foot may stand on [m/m]; steeper height changes count as an edge.
MAX_FOOT_SLOPE = 0.5


@dataclass(frozen=True)
class Environment:
    """One environment file: bounds, terrain, regions, obstacles, start pose, keyframe values."""

    name: str
    bounds: AxisBox
    propositions: tuple
    regions: tuple
    obstacles: tuple
    terrain: Terrain
    start: StartPose
    keyframe_values: KeyframeValues = field(default_factory=KeyframeValues)
    robot: RobotLimits = field(default_factory=RobotLimits)
    description: str = ""
    source_path: str = ""

    @staticmethod
    def from_yaml(path) -> "Environment":
        """Load and validate an environment file; raises EnvironmentConfigError naming key and fix."""
        fields, reader = read_environment(Path(path))
        environment = Environment(**fields)
        check_environment(reader, environment)
        return environment

    # --- terrain -------------------------------------------------------------------------------
    def height_at(self, x, y) -> np.ndarray:
        """Walking-surface height [m] at world (x, y); vectorised."""
        return self.terrain.height_at(x, y)

    def actions_at(self, x: float, y: float) -> frozenset:
        """Environment actions (eq. 6: st, ll, gd, ul) for a CoM above world (x, y)."""
        return self.terrain.actions_at(x, y)

    def floor_z_m(self) -> float:
        """Bottom of every terrain box: 0.5 m under the lowest surface [m]."""
        return self.terrain.min_height_m() - 0.5

    def terrain_boxes(self) -> list:
        """Non-overlapping TerrainBox list of ground, levels, stair treads and ramps (no obstacles)."""
        return self.terrain.boxes(self.bounds, self.floor_z_m())

    def obstacle_boxes(self) -> list:
        """TerrainBox of each obstacle, from the floor to ``height_m`` above the terrain at its centre."""
        floor = self.floor_z_m()
        boxes = []
        for obstacle in self.obstacles:
            cx, cy = obstacle.box.centre_xy
            sx, sy = obstacle.box.size_xy
            top = float(self.height_at(cx, cy)) + obstacle.height_m
            boxes.append(TerrainBox("obstacle", (cx, cy, (top + floor) / 2),
                                    (sx / 2, sy / 2, (top - floor) / 2), name=obstacle.name))
        return boxes

    # --- labels --------------------------------------------------------------------------------
    def label(self, x: float, y: float, z: float = 0.0) -> frozenset:
        """Task propositions true for a CoM at world (x, y, z) (labelling function l of Sec. II-C).

        Regions are vertical prisms over their footprint, so ``z`` does not matter.
        """
        return frozenset(region.prop for region in self.regions if bool(region.shape.contains(x, y)))

    def label_masks(self, x, y, propositions) -> np.ndarray:
        """Vectorised labels as bit masks: bit i set when ``propositions[i]`` holds at (x, y)."""
        x = np.asarray(x, dtype=float)
        masks = np.zeros(x.shape, dtype=np.int64)
        for i, prop in enumerate(propositions):
            for region in self.regions:
                if region.prop == prop:
                    masks |= region.shape.contains(x, y).astype(np.int64) << i
        return masks

    def regions_of(self, prop: str) -> list:
        """The regions labelled ``prop`` (may be empty: a known proposition with no region)."""
        return [region for region in self.regions if region.prop == prop]

    def with_body_clearance(self, clearance_m: float) -> "Environment":
        """This environment with robot.clearance_m raised to at least ``clearance_m`` [m]: the
        planner's centre-line clearance to obstacles and the world edge, set to what a walking
        robot's feet and shanks need (Table I keeps the file's value)."""
        robot = replace(self.robot, clearance_m=max(self.robot.clearance_m, float(clearance_m)))
        return replace(self, robot=robot)

    # --- collisions ----------------------------------------------------------------------------
    def in_collision(self, x, y, clearance_m=None) -> np.ndarray:
        """True where (x, y) is within ``clearance_m`` of an obstacle or of the world edge."""
        clearance = self.robot.clearance_m if clearance_m is None else clearance_m
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        hit = ~self.bounds.inflated(-clearance).contains(x, y)
        for obstacle in self.obstacles:
            hit |= obstacle.box.inflated(clearance).contains(x, y)
        return hit

    def point_in_collision(self, x: float, y: float) -> bool:
        """in_collision for one point, in plain Python."""
        c = self.robot.clearance_m
        b = self.bounds
        if not (b.min_xy[0] + c <= x <= b.max_xy[0] - c and b.min_xy[1] + c <= y <= b.max_xy[1] - c):
            return True
        for obstacle in self.obstacles:
            o = obstacle.box
            if o.min_xy[0] - c <= x <= o.max_xy[0] + c and o.min_xy[1] - c <= y <= o.max_xy[1] + c:
                return True
        return False

    def foot_placement_ok(self, x: float, y: float) -> bool:
        """A foot may stand at (x, y): collision free and on one flat-or-ramp patch (no tread edge)."""
        if self.point_in_collision(x, y):
            return False
        m = self.robot.foot_edge_margin_m
        h = self.terrain.height_scalar
        around = (h(x, y), h(x + m, y), h(x - m, y), h(x, y + m), h(x, y - m))
        # A ramp changes height by slope * 2m across the probe; a tread edge by a whole rise.
        return max(around) - min(around) <= MAX_FOOT_SLOPE * 2.0 * m
