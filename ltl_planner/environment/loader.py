"""Environment YAML -> the fields of an Environment, validated key by key (schema in docs/planner.md);
``Environment.from_yaml`` builds the Environment and runs check_environment on it."""

import re
from pathlib import Path

from ltl_planner.environment.geometry import AxisBox, Polygon
from ltl_planner.environment.parts import Obstacle, Region, RobotLimits, StartPose
from ltl_planner.environment.terrain import DIRECTIONS, Level, Ramp, Stairs, Terrain
from ltl_planner.exceptions import EnvironmentConfigError
from ltl_planner.primitives.keyframe import KeyframeValues
from ltl_planner.yaml_reader import YamlReader, load_yaml_mapping

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")
_TOP_KEYS = ("name", "description", "world", "propositions", "start", "robot", "keyframe_values",
             "terrain", "regions", "obstacles")
_KEYFRAME_KEYS = ("heading_change", "step_length", "apex_velocity", "apex_height", "switch_height")


def read_environment(path: Path) -> tuple[dict, YamlReader]:
    """The Environment fields of one file, each checked key by key (see module docstring), and the
    reader that names the file and key in errors (check_environment needs it)."""
    data = load_yaml_mapping(path, EnvironmentConfigError)
    r = YamlReader(path, EnvironmentConfigError)
    r.mapping(data, "", "see docs/planner.md for the environment schema", _TOP_KEYS)
    name = r.string(data.get("name", path.stem), "name", "give the environment a name")
    world = r.mapping(r.require(data, "world", "", "add 'world: {min: [x, y], max: [x, y]}'"),
                      "world", "world: {min: [x, y], max: [x, y]}", ("min", "max"))
    bounds = _box(r, world, "world")
    terrain = _terrain(r, data.get("terrain", {}))
    regions = tuple(_region(r, entry, f"regions[{i}]")
                    for i, entry in enumerate(r.sequence(data.get("regions", []), "regions",
                                                         "regions: a list of {prop, box|polygon}")))
    obstacles = tuple(_obstacle(r, entry, f"obstacles[{i}]")
                      for i, entry in enumerate(r.sequence(data.get("obstacles", []), "obstacles",
                                                           "obstacles: a list of {box, height}")))
    region_props = sorted({region.prop for region in regions})
    if "propositions" in data:
        props = r.sequence(data["propositions"], "propositions", "a list of proposition names")
        props = [r.string(p, f"propositions[{i}]", "lower-case names like red") for i, p in enumerate(props)]
        for region in regions:
            if region.prop not in props:
                r.fail("propositions", f"a list containing '{region.prop}' (used by a region)", props,
                       f"add {region.prop} to 'propositions' or remove it from the regions")
    else:
        props = region_props
    actions = terrain.action_names
    for prop in props:
        if prop in actions:
            r.fail("propositions", "task propositions distinct from the environment actions", prop,
                   f"rename the region proposition '{prop}'; {sorted(actions)} are terrain actions")
    robot = _robot(r, data.get("robot", {}))
    start = _start(r, r.require(data, "start", "", "add 'start: {position: [x, y], heading: rad}'"))
    keyframe_values = _keyframe_values(r, data.get("keyframe_values", {}))
    fields = dict(name=name, bounds=bounds, propositions=tuple(sorted(set(props))), regions=regions,
                  obstacles=obstacles, terrain=terrain, start=start, keyframe_values=keyframe_values,
                  robot=robot, description=str(data.get("description", "")), source_path=str(path))
    return fields, r


def check_environment(r: YamlReader, env) -> None:
    """The checks that need the whole Environment ``env`` built from ``r``'s file: stairs the robot
    can climb onto walkable landings, regions inside the world, a start clear of obstacles."""
    _check_stairs_reachable(r, env)
    _check_regions_inside_world(r, env)
    if bool(env.in_collision(*env.start.position_xy)):
        r.fail("start.position", "a point inside the world and clear of obstacles by robot.clearance_m",
               list(env.start.position_xy), "move the start or the obstacle")


# How far beyond a stair's first or last tread the terrain it connects to is read [m].
_STAIR_LANDING_PROBE_M = 0.05


def _check_stairs_reachable(r: YamlReader, env) -> None:
    # A stair the robot cannot climb, or whose ends meet no walkable surface, is a half-valid world:
    # the planner would search it in vain. Each |rise| and both landings within max_step_rise_m (eq. 1).
    max_rise_m = env.robot.max_step_rise_m
    for i, stairs in enumerate(env.terrain.stairs):
        key = f"terrain.stairs[{i}]"
        if abs(stairs.rise_m) > max_rise_m:
            r.fail(f"{key}.rise", f"|rise| <= robot.max_step_rise_m = {max_rise_m} m (a step the robot can climb)",
                   stairs.rise_m, "lower the rise and add treads, or raise robot.max_step_rise_m")
        (dx, dy), _ = DIRECTIONS[stairs.direction]
        x0, y0 = stairs.start_xy
        length_m = stairs.count * stairs.run_m
        landings = (
            ("start", "bottom", x0 - _STAIR_LANDING_PROBE_M * dx, y0 - _STAIR_LANDING_PROBE_M * dy,
             stairs.base_height_m),
            ("count", "top", x0 + (length_m + _STAIR_LANDING_PROBE_M) * dx,
             y0 + (length_m + _STAIR_LANDING_PROBE_M) * dy, stairs.treads()[-1][1]),
        )
        for field, end, x, y, tread_height_m in landings:
            if not bool(env.bounds.contains(x, y)):
                r.fail(f"{key}.{field}", f"the {end} of the stairs inside the world {list(env.bounds.min_xy)}.."
                       f"{list(env.bounds.max_xy)}", [round(x, 3), round(y, 3)],
                       "move the stairs or change start/count/run so both ends meet walkable terrain")
            landing_height_m = env.terrain.height_scalar(x, y)
            if abs(landing_height_m - tread_height_m) > max_rise_m:
                r.fail(f"{key}.{field}", f"the {end} tread (height {tread_height_m:.3f} m) to meet terrain within "
                       f"robot.max_step_rise_m = {max_rise_m} m of it", f"terrain at {landing_height_m:.3f} m at "
                       f"[{x:.2f}, {y:.2f}]", "end the stairs at a level of the top tread's height, or change "
                       "count, rise or base_height")


def _check_regions_inside_world(r: YamlReader, env) -> None:
    # A region wholly outside the world can never be visited: its proposition could only be infeasible.
    world = env.bounds
    for i, region in enumerate(env.regions):
        box = region.shape.bounding_box
        if (box.max_xy[0] <= world.min_xy[0] or box.min_xy[0] >= world.max_xy[0]
                or box.max_xy[1] <= world.min_xy[1] or box.min_xy[1] >= world.max_xy[1]):
            r.fail(f"regions[{i}]", f"a region overlapping the world {list(world.min_xy)}..{list(world.max_xy)}",
                   [list(box.min_xy), list(box.max_xy)], "move the region into the world or enlarge 'world'")


def _box(r: YamlReader, entry: dict, key: str) -> AxisBox:
    lo = r.vector(r.require(entry, "min", key, "box: {min: [x, y], max: [x, y]}"), f"{key}.min", 2,
                  "a box corner [x, y] in metres")
    hi = r.vector(r.require(entry, "max", key, "box: {min: [x, y], max: [x, y]}"), f"{key}.max", 2,
                  "a box corner [x, y] in metres")
    if not (lo[0] < hi[0] and lo[1] < hi[1]):
        r.fail(f"{key}.max", f"both coordinates greater than min {list(lo)}", list(hi),
               "swap min and max or give the box a positive size")
    return AxisBox(lo, hi)


def _region(r: YamlReader, entry, key: str) -> Region:
    r.mapping(entry, key, "{prop: NAME, box: {...}} or {prop: NAME, polygon: [[x, y], ...]}",
              ("prop", "colour", "color", "box", "polygon", "name"))
    prop = r.string(r.require(entry, "prop", key, "add 'prop: red'"), f"{key}.prop",
                    "a lower-case proposition name like red")
    if not _NAME.match(prop):
        r.fail(f"{key}.prop", "a lower-case identifier [a-z][a-z0-9_]*", prop, "rename the proposition")
    colour = str(entry.get("colour", entry.get("color", prop)))
    if ("box" in entry) == ("polygon" in entry):
        r.fail(key, "exactly one of 'box' or 'polygon'", sorted(entry), "keep one shape per region")
    if "box" in entry:
        shape = _box(r, r.mapping(entry["box"], f"{key}.box", "{min: [x, y], max: [x, y]}", ("min", "max")),
                     f"{key}.box")
    else:
        points = r.sequence(entry["polygon"], f"{key}.polygon", "a list of [x, y] vertices")
        if len(points) < 3:
            r.fail(f"{key}.polygon", "at least 3 vertices", points, "list the corners in order")
        shape = Polygon(tuple(r.vector(p, f"{key}.polygon[{i}]", 2, "a vertex [x, y]")
                              for i, p in enumerate(points)))
    return Region(prop=prop, colour=colour, shape=shape, name=str(entry.get("name", prop)))


def _obstacle(r: YamlReader, entry, key: str) -> Obstacle:
    r.mapping(entry, key, "{name, box: {min, max}, height}", ("name", "box", "height"))
    box = _box(r, r.mapping(r.require(entry, "box", key, "add 'box: {min: [x, y], max: [x, y]}'"),
                            f"{key}.box", "{min: [x, y], max: [x, y]}", ("min", "max")), f"{key}.box")
    height = r.number(entry.get("height", 1.0), f"{key}.height", "obstacle height in metres", minimum=0.01)
    return Obstacle(name=str(entry.get("name", key)), box=box, height_m=height)


def _terrain(r: YamlReader, entry) -> Terrain:
    r.mapping(entry, "terrain", "{ground, levels, stairs, ramps}", ("ground", "levels", "stairs", "ramps"))
    ground = r.mapping(entry.get("ground", {}), "terrain.ground", "{height: 0.0, action: gd}",
                       ("height", "action"))
    ground_height = r.number(ground.get("height", 0.0), "terrain.ground.height", "height in metres")
    ground_action = r.string(ground.get("action", "gd"), "terrain.ground.action", "an action name like gd")
    levels = []
    for i, lv in enumerate(r.sequence(entry.get("levels", []), "terrain.levels", "a list of levels")):
        key = f"terrain.levels[{i}]"
        r.mapping(lv, key, "{name, action, height, box}", ("name", "action", "height", "box"))
        levels.append(Level(
            name=str(lv.get("name", key)),
            action=r.string(r.require(lv, "action", key, "add 'action: ul' (or ll, gd)"), f"{key}.action",
                            "an action name like ul"),
            height_m=r.number(r.require(lv, "height", key, "add 'height: 0.45'"), f"{key}.height",
                              "height in metres"),
            box=_box(r, r.mapping(r.require(lv, "box", key, "add 'box: {min, max}'"), f"{key}.box",
                                  "{min, max}", ("min", "max")), f"{key}.box"),
        ))
    stairs = []
    stair_keys = ("name", "start", "direction", "count", "rise", "run", "width", "base_height",
                  "action", "approach")
    for i, st in enumerate(r.sequence(entry.get("stairs", []), "terrain.stairs", "a list of stairs")):
        key = f"terrain.stairs[{i}]"
        r.mapping(st, key, "{start, direction, count, rise, run, width, base_height}", stair_keys)
        stairs.append(Stairs(
            name=str(st.get("name", key)),
            start_xy=r.vector(r.require(st, "start", key, "add 'start: [x, y]'"), f"{key}.start", 2,
                              "centre [x, y] of the bottom edge of the first tread"),
            direction=r.string(r.require(st, "direction", key, "add 'direction: +x'"), f"{key}.direction",
                               "the direction of ascent", choices=tuple(DIRECTIONS)),
            count=r.integer(r.require(st, "count", key, "add 'count: 2'"), f"{key}.count",
                            "number of treads", minimum=1),
            rise_m=r.number(r.require(st, "rise", key, "add 'rise: 0.15'"), f"{key}.rise",
                            "tread rise in metres (negative descends)"),
            run_m=r.number(r.require(st, "run", key, "add 'run: 0.6'"), f"{key}.run", "tread depth in metres",
                           minimum=0.05),
            width_m=r.number(r.require(st, "width", key, "add 'width: 1.5'"), f"{key}.width",
                             "stairs width in metres", minimum=0.05),
            base_height_m=r.number(st.get("base_height", 0.0), f"{key}.base_height",
                                   "height of the floor below the first tread in metres"),
            action=r.string(st.get("action", "st"), f"{key}.action", "an action name like st"),
            approach_m=r.number(st.get("approach", 0.6), f"{key}.approach",
                                "distance [m] within which 'st' holds (one step)", minimum=0.0),
        ))
    ramps = []
    ramp_keys = ("name", "start", "direction", "length", "width", "start_height", "end_height", "action",
                 "approach")
    for i, rp in enumerate(r.sequence(entry.get("ramps", []), "terrain.ramps", "a list of ramps")):
        key = f"terrain.ramps[{i}]"
        r.mapping(rp, key, "{start, direction, length, width, start_height, end_height}", ramp_keys)
        ramps.append(Ramp(
            name=str(rp.get("name", key)),
            start_xy=r.vector(r.require(rp, "start", key, "add 'start: [x, y]'"), f"{key}.start", 2,
                              "centre [x, y] of the start edge"),
            direction=r.string(r.require(rp, "direction", key, "add 'direction: +x'"), f"{key}.direction",
                               "the direction from start to end", choices=tuple(DIRECTIONS)),
            length_m=r.number(r.require(rp, "length", key, "add 'length: 2.0'"), f"{key}.length",
                              "ramp length in metres", minimum=0.1),
            width_m=r.number(r.require(rp, "width", key, "add 'width: 1.5'"), f"{key}.width",
                             "ramp width in metres", minimum=0.05),
            start_height_m=r.number(rp.get("start_height", 0.0), f"{key}.start_height", "height in metres"),
            end_height_m=r.number(r.require(rp, "end_height", key, "add 'end_height: 0.3'"),
                                  f"{key}.end_height", "height in metres"),
            action=r.string(rp.get("action", "st"), f"{key}.action", "an action name like st"),
            approach_m=r.number(rp.get("approach", 0.6), f"{key}.approach",
                                "distance [m] within which the action holds", minimum=0.0),
        ))
    return Terrain(ground_height, ground_action, tuple(levels), tuple(stairs), tuple(ramps))


def _robot(r: YamlReader, entry) -> RobotLimits:
    r.mapping(entry, "robot", "{clearance_m, max_step_rise_m, foot_edge_margin_m}",
              ("clearance_m", "max_step_rise_m", "foot_edge_margin_m"))
    d = RobotLimits()
    return RobotLimits(
        clearance_m=r.number(entry.get("clearance_m", d.clearance_m), "robot.clearance_m", "metres", minimum=0.0),
        max_step_rise_m=r.number(entry.get("max_step_rise_m", d.max_step_rise_m), "robot.max_step_rise_m",
                                 "metres", minimum=0.0),
        foot_edge_margin_m=r.number(entry.get("foot_edge_margin_m", d.foot_edge_margin_m),
                                    "robot.foot_edge_margin_m", "metres", minimum=0.0),
    )


def _start(r: YamlReader, entry) -> StartPose:
    r.mapping(entry, "start", "{position: [x, y], heading: rad, com_height, com_velocity}",
              ("position", "heading", "com_height", "com_velocity"))
    return StartPose(
        position_xy=r.vector(r.require(entry, "position", "start", "add 'position: [x, y]'"), "start.position", 2,
                             "the initial stance foot [x, y] in metres"),
        heading_rad=r.number(entry.get("heading", 0.0), "start.heading", "heading in radians"),
        com_height_m=r.number(entry.get("com_height", 0.65), "start.com_height",
                              "initial CoM height above the foot in metres", minimum=0.1),
        com_velocity_mps=r.number(entry.get("com_velocity", 0.5), "start.com_velocity",
                                  "initial CoM speed along the heading in m/s (a pendulum at rest "
                                  "above its foot never moves)", minimum=0.05),
    )


def _keyframe_values(r: YamlReader, entry) -> KeyframeValues:
    r.mapping(entry, "keyframe_values", "the five value lists of Sec. VII-A", _KEYFRAME_KEYS)
    d = KeyframeValues()
    defaults = dict(zip(_KEYFRAME_KEYS, (d.heading_change_rad, d.step_length_m, d.apex_velocity_mps,
                                         d.apex_height_m, d.switch_height_m)))
    values = {}
    for name in _KEYFRAME_KEYS:
        key = f"keyframe_values.{name}"
        raw = entry.get(name, list(defaults[name]))
        triple = r.vector(raw, key, 3, "three values [small, medium, high]")
        if not (triple[0] < triple[1] < triple[2]):
            r.fail(key, "three strictly increasing values [s, m, h]", list(triple), "sort the values")
        if name != "heading_change" and triple[0] <= 0:
            r.fail(key, "positive values", list(triple), "lengths, speeds and heights are > 0")
        values[name] = triple
    return KeyframeValues(values["heading_change"], values["step_length"], values["apex_velocity"],
                          values["apex_height"], values["switch_height"])
