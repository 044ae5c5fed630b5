"""The robot's foot model of the foothold rules: step width, foot size, edge and clearance distances.

Pure Python (no ROS). Where each foot of a contact stands (half the step width to its side of the
contact's line point) and the numbers of the rules in ltl_planner/environment/footholds.py, with
their config ranges and YAML loading (file, key, expected, value, fix on a bad value).
"""

import math
from dataclasses import dataclass, fields
from pathlib import Path

from ltl_planner.exceptions import FootholdConfigError
from ltl_planner.yaml_reader import load_yaml_mapping

# The lateral sign of a foot about the CoM line (+1 left, -1 right); not Footstep.msg's foot values
# (ltl_planner.plan_outcome.LEFT / RIGHT, 0 / 1).
LEFT_SIDE, RIGHT_SIDE = 1, -1
SIDE_OF_FOOT = {"left_foot": LEFT_SIDE, "right_foot": RIGHT_SIDE, "left": LEFT_SIDE, "right": RIGHT_SIDE}


@dataclass(frozen=True)
class FootholdModel:
    """Where this biped's feet may stand (footholds.py's docstring: the rules and why these defaults).

    Attributes:
        step_width_m: lateral distance between the feet [m]; each foot is half of it beside the
            contact's line point, to its own side of the contact's heading.
        foot_radius_m: radius of the foot's contact sphere [m] (URDF).
        level_margin_m: free level around the foot's sphere before a drop edge [m].
        drop_margin_per_drop: foot centre to the edge of a drop, per metre of its depth [m/m]
            (level_edge: at least foot_radius_m + level_margin_m); 0: the same distance to any drop.
        step_down_base_m: edge distance to higher terrain at zero height difference [m].
        step_down_per_drop: growth of that distance per metre of height difference [m/m].
        lateral_separation_min_m: landing foot on its own side of the stance foot by at least this [m].
        obstacle_clearance_m: foot centre and swing path to any obstacle box, for foot and shank [m].
        leg_ahead_m: top view, how far in front of its foot (along the contact's heading) a leg
            reaches: the knee [m].
        leg_behind_m: top view, how far behind its foot a leg reaches: thigh and hip [m].
        leg_clearance_m: the legs' top-view sweep to any obstacle box (rule leg_obstacle) [m].
        step_to_rise_m: a level change at least this high is walked step-to (step_contacts) [m];
            0.1 walks the shipped 0.15 m stairs step-to (docs/robot_and_control.md, "Legs' sweep
            and step-to stairs"); 1.0 (above max_step_rise_m): none, every level change is one
            robot step.
    """

    step_width_m: float = 0.2
    foot_radius_m: float = 0.01
    level_margin_m: float = 0.07
    drop_margin_per_drop: float = 0.0
    step_down_base_m: float = 0.05
    step_down_per_drop: float = 0.5
    lateral_separation_min_m: float = 0.08
    obstacle_clearance_m: float = 0.12
    leg_ahead_m: float = 0.40
    leg_behind_m: float = 0.15
    leg_clearance_m: float = 0.05
    step_to_rise_m: float = 0.1

    @property
    def half_width_m(self) -> float:
        return 0.5 * self.step_width_m

    @property
    def drop_edge_distance_m(self) -> float:
        """Foot centre to a lower level's edge, at least (any drop depth) [m]."""
        return self.foot_radius_m + self.level_margin_m

    def drop_distance_m(self, drop_m: float) -> float:
        """Foot centre to the edge of a drop ``drop_m`` deep (rule level_edge) [m]."""
        return max(self.drop_edge_distance_m, self.drop_margin_per_drop * drop_m)

    def edge_distance_m(self, height_difference_m: float) -> float:
        """Foot centre to the edge of terrain ``height_difference_m`` above its level [m]."""
        return max(self.drop_edge_distance_m, self.step_down_base_m + self.step_down_per_drop * height_difference_m)

    def foot_position_in_world(self, line_point_xy, heading_rad: float, side) -> tuple:
        return foot_position_in_world(line_point_xy, heading_rad, side, self)


DEFAULT_FOOTHOLD_MODEL = FootholdModel()

# Per field: (expected, minimum, maximum, hint) of its config value (files and ROS parameters).
FOOTHOLD_FIELD_RULES = {
    "step_width_m": ("a number of metres in (0, 1]", 1e-3, 1.0, "the robot's hips are 0.2 m apart"),
    "foot_radius_m": ("a number of metres in [0, 0.2]", 0.0, 0.2, "the URDF's foot sphere is 0.01 m"),
    "level_margin_m": ("a number of metres in [0, 0.5]", 0.0, 0.5, "e.g. 0.07"),
    "drop_margin_per_drop": ("a number in [0, 2] (metres per metre of drop depth)", 0.0, 2.0,
                             "e.g. 0.4 (0.18 m from a 0.45 m drop), 0 for the same distance to any drop"),
    "step_down_base_m": ("a number of metres in [0, 0.5]", 0.0, 0.5, "e.g. 0.05"),
    "step_down_per_drop": ("a number in [0, 3] (metres per metre of height difference)", 0.0, 3.0, "e.g. 0.5"),
    "lateral_separation_min_m": ("a number of metres in [0, 0.5]", 0.0, 0.5, "e.g. 0.08"),
    "obstacle_clearance_m": ("a number of metres in [0, 1]", 0.0, 1.0, "e.g. 0.12"),
    "leg_ahead_m": ("a number of metres in [0, 1]", 0.0, 1.0, "the knee stands about 0.2-0.45 m ahead of the foot"),
    "leg_behind_m": ("a number of metres in [0, 1]", 0.0, 1.0, "the hip stands up to 0.15-0.3 m behind a landing foot"),
    "leg_clearance_m": ("a number of metres in [0, 1]", 0.0, 1.0, "e.g. 0.05 (shank radius 0.02 + tracking)"),
    "step_to_rise_m": ("a number of metres in [0, 1]", 0.0, 1.0, "0.1 walks the 0.15 m stairs step-to, 1.0 none"),
}


def foothold_model_from_mapping(mapping, path="<mapping>", key: str = "footholds") -> FootholdModel:
    """FootholdModel from a mapping of its field names; missing fields keep the dataclass defaults.

    Raises:
        FootholdConfigError: not a mapping, an unknown key, or a value of the wrong type or range
            (file, key, expected, value, fix).
    """
    names = [f.name for f in fields(FootholdModel)]
    if mapping is None:
        mapping = {}
    if not isinstance(mapping, dict):
        raise FootholdConfigError(path, key, f"a mapping of {', '.join(names)}", mapping,
                                  "write the section as 'footholds: {step_width_m: 0.2, ...}'")
    values = {}
    for name, value in mapping.items():
        if name not in names:
            raise FootholdConfigError(
                path, f"{key}.{name}", f"one of {', '.join(names)}", name,
                "remove or rename the key (see FootholdModel in ltl_planner/environment/foothold_model.py)")
        expected, lo, hi, hint = FOOTHOLD_FIELD_RULES[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= float(value) <= hi:
            raise FootholdConfigError(path, f"{key}.{name}", expected, value, f"set a number: {hint}")
        values[name] = float(value)
    return FootholdModel(**values)


def load_foothold_model(path, key: str = "footholds") -> FootholdModel:
    """FootholdModel from the ``key`` section of the YAML file ``path`` (absent section: defaults)."""
    data = load_yaml_mapping(Path(path), FootholdConfigError)
    section = data
    for part in key.split("."):
        section = section.get(part) if isinstance(section, dict) else None
    return foothold_model_from_mapping(section, path, key)


def side_sign(side) -> int:
    if isinstance(side, str):
        if side not in SIDE_OF_FOOT:
            raise ValueError(f"unknown foot side {side!r}; expected one of {', '.join(SIDE_OF_FOOT)} or +1/-1")
        return SIDE_OF_FOOT[side]
    if side not in (LEFT_SIDE, RIGHT_SIDE):
        raise ValueError(f"unknown foot side {side!r}; expected +1 (left) or -1 (right)")
    return int(side)


def foot_position_in_world(line_point_xy, heading_rad: float, side,
                           model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> tuple:
    """Foot (x, y) [m] half the step width to ``side`` (LEFT_SIDE +1 / RIGHT_SIDE -1) of the line point, across
    ``heading_rad``."""
    s = side_sign(side)
    half = model.half_width_m
    x, y = float(line_point_xy[0]), float(line_point_xy[1])
    # The C core (_astar_core.c, foot_xy) repeats these operations in this order.
    return (x - s * half * math.sin(heading_rad), y + s * half * math.cos(heading_rad))
