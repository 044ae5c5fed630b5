"""Typed terrain description: collision boxes (levels, stairs, ramps, obstacles) and visual-only regions.

The description is the backend-independent input of the terrain builder in
sim_bridge.pybullet_backend; ``terrain_from_environment`` adapts the planner's Environment.
"""

from collections.abc import Callable
from dataclasses import dataclass, field

from sim_bridge.exceptions import TerrainError


@dataclass(frozen=True)
class TerrainBox:
    """A solid box. centre_in_world [m], half_extents_m [m] (x, y, z in the box frame),
    yaw_rad and pitch_rad [rad] (a ramp is a pitched box)."""

    centre_in_world: tuple[float, float, float]
    half_extents_m: tuple[float, float, float]
    yaw_rad: float = 0.0
    pitch_rad: float = 0.0

    def __post_init__(self) -> None:
        if min(self.half_extents_m) <= 0.0:
            raise TerrainError(
                f"TerrainBox half_extents_m={self.half_extents_m}: every half extent must be > 0 m; "
                "give the box a positive size in x, y and z"
            )

    @property
    def top_z_m(self) -> float:
        """Height of the top face for an unpitched box [m]."""
        return self.centre_in_world[2] + self.half_extents_m[2]


@dataclass(frozen=True)
class TerrainRegion:
    """A visual-only rectangle (no collision) that marks an LTL region. rgba in [0, 1]."""

    name: str
    centre_in_world: tuple[float, float, float]
    half_extents_m: tuple[float, float]
    rgba: tuple[float, float, float, float] = (0.2, 0.4, 1.0, 0.4)


@dataclass(frozen=True)
class TerrainDescription:
    """Flat ground plane at ``ground_height_m`` (z = 0 by default) plus boxes and regions.

    height_function: optional exact walking-surface height z(x, y) [m] (e.g. the planner's
    terrain); when absent ``height_at`` is computed from the boxes.
    """

    boxes: tuple[TerrainBox, ...] = field(default_factory=tuple)
    regions: tuple[TerrainRegion, ...] = field(default_factory=tuple)
    ground_height_m: float = 0.0
    height_function: Callable[[float, float], float] | None = None

    def height_at(self, x_m: float, y_m: float) -> float:
        """Highest top face of unrotated, unpitched boxes over (x, y), or the plane's height [m]."""
        if self.height_function is not None:
            return float(self.height_function(x_m, y_m))
        height = self.ground_height_m
        for box in self.boxes:
            cx, cy, _ = box.centre_in_world
            hx, hy, _ = box.half_extents_m
            inside = abs(x_m - cx) <= hx and abs(y_m - cy) <= hy
            if inside and box.yaw_rad == 0.0 and box.pitch_rad == 0.0:
                height = max(height, box.top_z_m)
        return height


def stairs(
    first_step_x_m: float, rise_m: float, run_m: float, count: int, width_m: float = 2.0, top_length_m: float = 2.0
) -> tuple[TerrainBox, ...]:
    """Straight stairs along +x: ``count`` steps of ``rise_m`` and ``run_m``; the last is a landing."""
    boxes = []
    for index in range(count):
        height = rise_m * (index + 1)
        length = run_m if index < count - 1 else top_length_m
        x_start = first_step_x_m + run_m * index
        boxes.append(
            TerrainBox(
                centre_in_world=(x_start + length / 2.0, 0.0, height / 2.0),
                half_extents_m=(length / 2.0, width_m / 2.0, height / 2.0),
            )
        )
    return tuple(boxes)


def terrain_from_environment(environment) -> TerrainDescription:
    """Adapt a planner ``ltl_planner.environment.Environment`` to a TerrainDescription.

    Levels, stair treads and ramps become the planner's own non-overlapping solid boxes
    (``Environment.terrain_boxes``), obstacles solid boxes up to their height, and task regions
    visual-only rectangles (their bounding boxes) 2 mm above the terrain at their centre. The
    PyBullet plane sits at the bottom of the boxes (0.5 m under the lowest surface), and
    ``height_at`` is the planner's exact height function, so the controller and the planner agree
    on every foothold level.
    """
    boxes = []
    for box in list(environment.terrain_boxes()) + list(environment.obstacle_boxes()):
        boxes.append(
            TerrainBox(
                centre_in_world=tuple(float(v) for v in box.centre_in_world),
                half_extents_m=tuple(float(v) for v in box.half_extents_m),
                yaw_rad=float(box.yaw_rad),
                pitch_rad=float(box.pitch_rad),
            )
        )
    colours = {"blue": (0.1, 0.3, 1.0, 0.5), "red": (1.0, 0.1, 0.1, 0.5), "gold": (1.0, 0.8, 0.1, 0.5),
               "yellow": (1.0, 0.9, 0.1, 0.5), "green": (0.1, 0.8, 0.2, 0.5)}
    regions = []
    for region in environment.regions:
        outline = region.shape.bounding_box
        (cx, cy), (sx, sy) = outline.centre_xy, outline.size_xy
        z = float(environment.height_at(cx, cy)) + 0.002
        regions.append(
            TerrainRegion(
                name=region.prop,
                centre_in_world=(float(cx), float(cy), z),
                half_extents_m=(float(sx) / 2.0, float(sy) / 2.0),
                rgba=colours.get(region.colour, (0.5, 0.5, 0.5, 0.5)),
            )
        )
    return TerrainDescription(
        boxes=tuple(boxes),
        regions=tuple(regions),
        ground_height_m=float(environment.floor_z_m()),
        height_function=environment.terrain.height_scalar,
    )
