"""/viz/environment markers (terrain, task regions in their colours, obstacles) of an Environment.

Pure builder: no I/O.
"""

import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from ltl_planner.messages import WORLD_FRAME_ID, box_marker

# Region colour names of environment files, RGB in [0, 1].
_NAMED_COLOURS = {
    "red": (0.90, 0.15, 0.15),
    "blue": (0.15, 0.35, 0.95),
    "yellow": (0.95, 0.85, 0.10),
    "gold": (1.00, 0.84, 0.00),
    "green": (0.15, 0.75, 0.25),
    "orange": (1.00, 0.55, 0.00),
    "purple": (0.60, 0.25, 0.80),
    "magenta": (0.90, 0.20, 0.80),
    "cyan": (0.10, 0.80, 0.85),
    "black": (0.10, 0.10, 0.10),
    "white": (0.95, 0.95, 0.95),
    "grey": (0.50, 0.50, 0.50),
    "gray": (0.50, 0.50, 0.50),
}
_TERRAIN_RGBA = {
    "ground": (0.55, 0.55, 0.55, 1.0),
    "level": (0.62, 0.58, 0.52, 1.0),
    "stair_tread": (0.70, 0.62, 0.50, 1.0),
    "ramp": (0.60, 0.66, 0.55, 1.0),
    "ramp_support": (0.50, 0.50, 0.50, 1.0),
}
_OBSTACLE_RGBA = (0.25, 0.25, 0.25, 0.95)
_REGION_ALPHA = 0.45
_REGION_THICKNESS_M = 0.01



def colour_rgb(colour: str) -> tuple:
    """RGB in [0, 1] of a colour name or ``#rrggbb``; unknown names are grey."""
    text = str(colour).strip().lower()
    if text.startswith("#") and len(text) == 7:
        return tuple(int(text[i:i + 2], 16) / 255.0 for i in (1, 3, 5))
    return _NAMED_COLOURS.get(text, (0.5, 0.5, 0.5))


def environment_markers(environment, stamp: Time) -> MarkerArray:
    """Markers of the terrain boxes, obstacles and task regions (regions as thin slabs on the terrain)."""
    markers = [Marker(header=Header(stamp=stamp, frame_id=WORLD_FRAME_ID), ns="environment", id=0,
                      action=Marker.DELETEALL)]
    for index, box in enumerate(environment.terrain_boxes()):
        markers.append(_oriented_box("terrain", index, stamp, box, _TERRAIN_RGBA.get(box.kind, (0.5, 0.5, 0.5, 1.0))))
    for index, box in enumerate(environment.obstacle_boxes()):
        markers.append(_oriented_box("obstacles", index, stamp, box, _OBSTACLE_RGBA))
    for index, region in enumerate(environment.regions):
        outline = region.shape.bounding_box
        (x0, y0), (x1, y1) = outline.min_xy, outline.max_xy
        surface_z = float(environment.height_at((x0 + x1) / 2, (y0 + y1) / 2))
        r, g, b = colour_rgb(region.colour)
        markers.extend(
            box_marker(
                "regions", index, stamp,
                (x0, y0, surface_z + 0.002), (x1, y1, surface_z + 0.002 + _REGION_THICKNESS_M),
                (r, g, b, _REGION_ALPHA), text=region.prop,
            )
        )
    return MarkerArray(markers=markers)


def _oriented_box(namespace: str, marker_id: int, stamp: Time, box, rgba) -> Marker:
    # Yaw then pitch about the box's own y axis, as TerrainBox documents.
    half_yaw, half_pitch = 0.5 * float(box.yaw_rad), 0.5 * float(getattr(box, "pitch_rad", 0.0))
    qz = Quaternion(x=0.0, y=0.0, z=math.sin(half_yaw), w=math.cos(half_yaw))
    qy = (math.cos(half_pitch), 0.0, math.sin(half_pitch), 0.0)  # (w, x, y, z)
    w = qz.w * qy[0] - qz.z * qy[3]
    x = qz.w * qy[1] - qz.z * qy[2]
    y = qz.w * qy[2] + qz.z * qy[1]
    z = qz.w * qy[3] + qz.z * qy[0]
    cx, cy, cz = box.centre_in_world
    hx, hy, hz = box.half_extents_m
    r, g, b, a = rgba
    return Marker(
        header=Header(stamp=stamp, frame_id=WORLD_FRAME_ID),
        ns=namespace,
        id=marker_id,
        type=Marker.CUBE,
        action=Marker.ADD,
        pose=Pose(position=Point(x=float(cx), y=float(cy), z=float(cz)), orientation=Quaternion(x=x, y=y, z=z, w=w)),
        scale=Vector3(x=2.0 * hx, y=2.0 * hy, z=2.0 * hz),
        color=ColorRGBA(r=float(r), g=float(g), b=float(b), a=float(a)),
    )
