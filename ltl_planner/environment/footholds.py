"""The robot's footholds: one model of where this biped's feet may stand, shared by planner and controller.

Pure Python (no ROS). The paper's planner (Sec. V, Alg. 1 line 8) checks only its contact point
p_k on the CoM line; the robot stands on two point feet half a step width beside that line, and
its shanks lean over the edges it steps across. This module states the robot-level rules once;
the planner's successor generator (both engines), the plan conversion and the controller's step
adaptation use the same functions and numbers.

API (the model, its numbers and the foot positions are in foothold_model.py):

    from ltl_planner.environment.foothold_model import (
        FootholdModel, LEFT_SIDE, RIGHT_SIDE, load_foothold_model, foot_position_in_world)
    from ltl_planner.environment.footholds import (
        FootholdCheck, Contact, foothold_admissible, lateral_separation_check, swing_path_check,
        step_contacts, step_admissible, plan_contacts, plan_footholds, check_plan)

    model = FootholdModel()                                   # or load_foothold_model(path, key)
    xy = foot_position_in_world((x, y), heading_rad, LEFT_SIDE)    # LEFT_SIDE = +1, RIGHT_SIDE = -1 (also "left_foot")
    check = foothold_admissible(env, xy, level_height_m, model)
    check.ok, check.rule, check.distance_m, check.required_m, check.reason
    contacts = step_contacts(Contact(x, y, z, heading), Contact(...))  # the robot contacts of a planner step
    step_admissible(env, previous, from_contact, to_contact, model) -> FootholdCheck
    previous_contact(before, from_contact) -> Contact   # the robot contact before from_contact
    start_admissible(env, Contact(...), model) -> FootholdCheck     # both feet of p_0
    lateral_separation_check(stance_xy, landing_xy, landing_heading_rad, landing_side, model)
    swing_path_check(env, start_xy, end_xy, model)
    plan_contacts(footsteps) -> [Contact]   # the robot contact line of p_0 .. p_K
    plan_footholds(footsteps) -> [(contact index, side, foot (x, y), level z, heading)]
    check_plan(env, footsteps, model) -> [FootholdCheck] of the failures (empty: every foothold admissible)
    step_ok(foothold_map(env, model), previous, a, b) -> bool   # step_admissible(...).ok, no messages (search)
    FOOTHOLD_FIELD_RULES[field] = (expected, minimum, maximum, hint)  # config ranges

Rules of one foothold (foot centre f on the level of its contact, heights in world z):
    world_edge     f stays foot_radius_m + level_margin_m inside the world (outside is a drop).
    obstacle       f stays obstacle_clearance_m from every obstacle box (foot and shank).
    off_level      the terrain under f is the contact's level (|dz| <= 1e-6 m; on a ramp, the
                   ramp's slope x the distance to the line point).
    level_edge     f stays drop_edge_distance_m(h) = max(foot_radius_m + level_margin_m,
                   drop_margin_per_drop * h) from every terrain h lower than its level (a drop edge):
                   beside a deep drop the step-to-step law keeps room to move the foot outwards (the
                   controller's guard keeps only foot_radius_m + level_margin_m, RobotFootholds).
    edge_distance  f stays edge_distance_m(h) = step_down_base_m + step_down_per_drop * h (at least
                   the level_edge distance) from every terrain h higher than its level: the riser
                   in front of a step up, the edge stepped over on a step down, a side wall.
Rules of a robot step (consecutive robot contacts A -> B, feet alternating):
    crossed        in B's heading frame the landing foot is lateral_separation_min_m on its own
                   side of the stance foot at A (checked for both foot assignments).
    swing_obstacle the straight path of the swing foot, from its previous foothold (two contacts
                   back) to its new one, stays obstacle_clearance_m from every obstacle box.
    leg_obstacle   the top-view sweep of the swinging leg stays leg_clearance_m from every obstacle
                   box: at lift-off and at touchdown the leg is the segment from leg_behind_m behind
                   its foot (thigh, hip) to leg_ahead_m in front of it (the knee) along the contact's
                   heading, and the sweep is the quadrilateral between the two (leg_sweep_check).
                   During a turn this is not the straight foot path; every stance leg is one of the
                   sweep's ends, so it is checked too.

Robot contacts of one planner step p_k -> p_k+1 (step_contacts; qp_controller.gait.robot_paced walks
them): on one level the midpoint (position and heading interpolated at 0.5, as the conversion
computes them) and p_k+1; a step that changes level is one robot step to p_k+1 (no contact on
the riser), or, when it rises or drops at least step_to_rise_m, it is walked step-to: p_k again
where the feet do not stand together there yet, then p_k+1 twice (one foot steps up or down, the
other joins it), so no swing is longer than the planner step. Which foot stands on which
contact depends on the conversion's history, so the planner checks both feet at every contact and
both assignments of every step.

Why these numbers (docs/planner.md, ../shared/walking-diagnosis.md): the URDF's foot is a 1 cm
sphere and its hips are 0.2 m apart; the shank's collision cylinder (radius 0.02 m) starts
about 0.1 m above the foot and leans back 20-45 degrees at touchdown, so next to terrain h above
the foot the shank axis is h tan(lean) closer to that edge: a lean of 26.6 degrees (tan = 0.5),
the shank radius and 3 cm of tracking error give 0.05 + 0.5 h (0.125 m at 0.15 m, 0.20 m at
0.30 m), the distance that fitted the measured falls and walks.
"""

import math
from dataclasses import dataclass
from typing import NamedTuple

from ltl_planner.environment.environment import MAX_FOOT_SLOPE
from ltl_planner.environment.foothold_model import (
    DEFAULT_FOOTHOLD_MODEL,
    LEFT_SIDE,
    RIGHT_SIDE,
    FootholdModel,
    side_sign,
)
from ltl_planner.environment.planar_distance import (
    point_box_distance,
    quad_bounds,
    quad_box_distance,
    segment_box_distance,
)
from ltl_planner.environment.terrain import DIRECTIONS

# Heights closer than this are one level [m] (YAML heights are exact decimals).
HEIGHT_TOLERANCE_M = 1e-6
RULES = ("world_edge", "obstacle", "off_level", "level_edge", "edge_distance", "crossed", "swing_obstacle",
         "leg_obstacle")
# Bucket size of the terrain-cell index [m] (a speed-up only: every bucket lists all cells that
# any rule can reach from a foot inside it, so the answer is that of a scan over all cells).
_BUCKET_M = 0.25


@dataclass(frozen=True)
class FootholdCheck:
    """Answer of a foothold or robot-step check.

    Attributes:
        ok: True when every rule holds.
        rule: the violated rule (one of RULES), "" when ok.
        distance_m: the measured distance of that rule [m] (lateral offset for "crossed").
        required_m: the distance the rule asks for [m].
        reason: one sentence naming the foothold, the rule, both distances and the fix.
    """

    ok: bool
    rule: str = ""
    distance_m: float = math.inf
    required_m: float = 0.0
    reason: str = ""


OK = FootholdCheck(True)


class Contact(NamedTuple):
    """A robot contact on the planner's CoM line: line point (x, y) [m], level z [m], heading [rad]."""

    x: float
    y: float
    z: float
    heading: float


# --- terrain cells ---------------------------------------------------------------------------------
class FootholdMap:
    """The environment cut into cells of one surface each, indexed by bucket, for the terrain rules.

    Cells: the top view cut along every level, tread and ramp edge; a cell is (x0, y0, x1, y1,
    height, ramp index or -1), flat runs of one height merged along x. Each bucket lists, in cell
    order, every cell within ``reach_m`` of it (the largest distance any terrain rule asks for), and
    whether they all share one flat height (then no terrain rule can fail there).
    """

    def __init__(self, env, model: FootholdModel):
        self.env, self.model = env, model
        self.drop_edge_m = model.drop_edge_distance_m
        terrain = env.terrain
        self.ramps = list(terrain.ramps)
        self.pieces = []  # (x0, y0, x1, y1, height, ramp index or -1), highest precedence first
        for x0, y0, x1, y1, height, ramp in terrain._compiled():
            index = -1 if ramp is None else next(i for i, r in enumerate(self.ramps) if r is ramp)
            self.pieces.append((x0, y0, x1, y1, 0.0 if ramp is not None else height, index))
        self.ramp_rows = []  # start x, start y, ux, uy, start height, end height, length
        for ramp in self.ramps:
            (ux, uy), _ = DIRECTIONS[ramp.direction]
            self.ramp_rows.append((ramp.start_xy[0], ramp.start_xy[1], ux, uy, ramp.start_height_m,
                                   ramp.end_height_m, ramp.length_m))
        self.ground_height = terrain.ground_height_m
        b = env.bounds
        self.bounds = (b.min_xy[0], b.min_xy[1], b.max_xy[0], b.max_xy[1])
        self.obstacles = [(o.box.min_xy[0], o.box.min_xy[1], o.box.max_xy[0], o.box.max_xy[1]) for o in env.obstacles]
        self.cells = self._cells()
        heights = [c[4] for c in self.cells if c[5] < 0]
        for row in self.ramp_rows:
            heights += [row[4], row[5]]
        span = (max(heights) - min(heights)) if heights else 0.0
        self.reach_m = max(model.drop_distance_m(span), model.edge_distance_m(span)) + 1e-6
        self._buckets()

    def _cells(self) -> list:
        x0, y0, x1, y1 = self.bounds
        xs, ys = {x0, x1}, {y0, y1}
        for px0, py0, px1, py1, _, _ in self.pieces:
            for x in (px0, px1):
                if x0 < x < x1:
                    xs.add(x)
            for y in (py0, py1):
                if y0 < y < y1:
                    ys.add(y)
        xs, ys = sorted(xs), sorted(ys)
        cells = []
        for j in range(len(ys) - 1):
            run = None
            for i in range(len(xs) - 1):
                cx, cy = 0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1])
                height, ramp = self.surface_at(cx, cy)
                if ramp >= 0:
                    height = 0.0
                if run is not None and ramp < 0 and run[5] < 0 and run[4] == height:
                    run[2] = xs[i + 1]
                    continue
                if run is not None:
                    cells.append(tuple(run))
                run = [xs[i], ys[j], xs[i + 1], ys[j + 1], height, ramp]
            if run is not None:
                cells.append(tuple(run))
        return cells

    def _buckets(self) -> None:
        x0, y0, x1, y1 = self.bounds
        b = _BUCKET_M
        self.nx = max(1, int(math.ceil((x1 - x0) / b)))
        self.ny = max(1, int(math.ceil((y1 - y0) / b)))
        r = self.reach_m
        self.bucket_cells = []   # per bucket (i * ny + j): tuple of cell indices
        self.bucket_uniform = []  # per bucket: True when its cells are all flat at one height
        for i in range(self.nx):
            bx0, bx1 = x0 + i * b - r, x0 + (i + 1) * b + r
            for j in range(self.ny):
                by0, by1 = y0 + j * b - r, y0 + (j + 1) * b + r
                near = tuple(k for k, c in enumerate(self.cells)
                             if c[0] <= bx1 and bx0 <= c[2] and c[1] <= by1 and by0 <= c[3])
                self.bucket_cells.append(near)
                first = self.cells[near[0]] if near else None
                self.bucket_uniform.append(bool(near) and all(
                    self.cells[k][5] < 0 and self.cells[k][4] == first[4] for k in near))

    def ramp_height(self, index: int, x: float, y: float) -> float:
        sx, sy, ux, uy, h0, h1, length = self.ramp_rows[index]
        along = (x - sx) * ux + (y - sy) * uy
        return h0 + (h1 - h0) * along / length

    def surface_at(self, x: float, y: float) -> tuple:
        """(height [m], ramp index or -1) of the walking surface at (x, y), as Terrain.height_scalar."""
        for px0, py0, px1, py1, height, ramp in self.pieces:
            if px0 <= x <= px1 and py0 <= y <= py1:
                return (height, -1) if ramp < 0 else (self.ramp_height(ramp, x, y), ramp)
        return self.ground_height, -1

    def bucket_of(self, x: float, y: float) -> int:
        i = int((x - self.bounds[0]) / _BUCKET_M)
        j = int((y - self.bounds[1]) / _BUCKET_M)
        i = min(max(i, 0), self.nx - 1)
        j = min(max(j, 0), self.ny - 1)
        return i * self.ny + j


def foothold_map(env, model: FootholdModel) -> FootholdMap:
    """The FootholdMap of (env, model), built once and kept on the environment's terrain object.

    Keyed by what it is made of (model, bounds, obstacles), so an environment copied with another
    start (a re-plan from a step boundary, dataclasses.replace) reuses it.
    """
    cache = env.terrain.__dict__.setdefault("_foothold_maps", {})
    key = (model, env.bounds, env.obstacles)
    found = cache.get(key)
    if found is None:
        found = cache[key] = FootholdMap(env, model)
    return found


def _fail(rule: str, distance_m: float, required_m: float, text: str) -> FootholdCheck:
    return FootholdCheck(False, rule, distance_m, required_m, text)


def _xy(x: float, y: float) -> str:
    return f"({x:.3f}, {y:.3f})"


def _foothold_violation(fm: FootholdMap, x: float, y: float, level_height_m: float, line_x: float, line_y: float):
    """None when a foot may stand at (x, y) on ``level_height_m``, else (rule, distance, required, detail).

    The search's fast path (no message is formatted); _astar_core.c (foothold_ok) repeats it.
    """
    model = fm.model
    x0, y0, x1, y1 = fm.bounds
    edge = x - x0
    for d in (x1 - x, y - y0, y1 - y):
        if d < edge:
            edge = d
    need = fm.drop_edge_m
    if edge < need:
        return ("world_edge", edge, need, None)
    clearance = model.obstacle_clearance_m
    for k, (ox0, oy0, ox1, oy1) in enumerate(fm.obstacles):
        if x < ox0 - clearance or x > ox1 + clearance or y < oy0 - clearance or y > oy1 + clearance:
            continue  # farther than the clearance along one axis
        d = point_box_distance(x, y, ox0, oy0, ox1, oy1)
        if d < clearance:
            return ("obstacle", d, clearance, k)
    height, ramp = fm.surface_at(x, y)
    allowance = HEIGHT_TOLERANCE_M
    if ramp >= 0:
        dx, dy = x - line_x, y - line_y
        allowance = HEIGHT_TOLERANCE_M + MAX_FOOT_SLOPE * math.sqrt(dx * dx + dy * dy)
    if abs(height - level_height_m) > allowance:
        return ("off_level", abs(height - level_height_m), allowance, height)
    bucket = fm.bucket_of(x, y)
    if fm.bucket_uniform[bucket]:
        return None
    base, per = model.step_down_base_m, model.step_down_per_drop
    per_drop = model.drop_margin_per_drop
    cells = fm.cells
    for k in fm.bucket_cells[bucket]:
        cx0, cy0, cx1, cy1, ch, cramp = cells[k]
        if ramp >= 0 and cramp == ramp:
            continue  # one continuous surface
        d = point_box_distance(x, y, cx0, cy0, cx1, cy1)
        if cramp >= 0:
            nx = cx0 if x < cx0 else (cx1 if x > cx1 else x)
            ny = cy0 if y < cy0 else (cy1 if y > cy1 else y)
            ch = fm.ramp_height(cramp, nx, ny)
        dh = ch - height
        if dh < -HEIGHT_TOLERANCE_M:
            required = per_drop * -dh
            if required < need:
                required = need
            if d < required:
                return ("level_edge", d, required, -dh)
        elif dh > HEIGHT_TOLERANCE_M:
            required = base + per * dh
            if required < need:
                required = need
            if d < required:
                return ("edge_distance", d, required, dh)
    return None


def foothold_admissible(env, foothold_in_world_xy, level_height_m: float,
                        model: FootholdModel = DEFAULT_FOOTHOLD_MODEL, line_point_xy=None) -> FootholdCheck:
    """Whether a foot may stand at ``foothold_in_world_xy`` on the level ``level_height_m`` (rules in the
    module docstring).

    ``line_point_xy``: the contact's line point, for the slope allowance of off_level on a ramp
    (default: the foothold itself, no allowance).
    """
    fm = foothold_map(env, model)
    x, y = float(foothold_in_world_xy[0]), float(foothold_in_world_xy[1])
    lx, ly = (x, y) if line_point_xy is None else (float(line_point_xy[0]), float(line_point_xy[1]))
    found = _foothold_violation(fm, x, y, float(level_height_m), lx, ly)
    if found is None:
        return OK
    rule, d, need, detail = found
    where = _xy(x, y)
    if rule == "world_edge":
        text = (f"foothold {where} is {d:.3f} m from the world's edge; the rule world_edge needs >= {need:.3f} m "
                "(foot radius + level margin): plan away from it or enlarge 'world'")
    elif rule == "obstacle":
        text = (f"foothold {where} is {d:.3f} m from obstacle '{env.obstacles[detail].name}'; the rule obstacle needs "
                f">= {need:.3f} m (foot and shank clearance): keep the feet away from it or move the obstacle")
    elif rule == "off_level":
        text = (f"foothold {where} stands on terrain at {detail:.3f} m, not on its contact's level "
                f"{float(level_height_m):.3f} m; the rule off_level needs both feet on the contact's level: move the "
                "contact away from the level's edge or widen the level")
    elif rule == "level_edge":
        text = (f"foothold {where} is {d:.3f} m from the edge of its level (a drop of {detail:.3f} m); the rule "
                f"level_edge needs >= {need:.3f} m (the larger of foot radius + level margin and "
                f"{model.drop_margin_per_drop:g} x {detail:.3f}): place the contact further inside the level or "
                "widen it")
    else:
        text = (f"foothold {where} is {d:.3f} m from the edge of terrain {detail:.3f} m higher; the rule "
                f"edge_distance needs >= {need:.3f} m ({model.step_down_base_m:g} + {model.step_down_per_drop:g} x "
                f"{detail:.3f}, the shank's room): land further from that riser or give the stairs longer treads or "
                "a landing")
    return _fail(rule, d, need, text)


def lateral_separation_check(stance_in_world_xy, landing_in_world_xy, landing_heading_rad: float, landing_side,
                             model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> FootholdCheck:
    """Rule crossed: in the landing heading's frame the landing foot is on its own side of the stance foot."""
    s = side_sign(landing_side)
    dx = float(landing_in_world_xy[0]) - float(stance_in_world_xy[0])
    dy = float(landing_in_world_xy[1]) - float(stance_in_world_xy[1])
    lateral = s * (math.cos(landing_heading_rad) * dy - math.sin(landing_heading_rad) * dx)
    if lateral < model.lateral_separation_min_m:
        foot = "left" if s == LEFT_SIDE else "right"
        return _fail("crossed", lateral, model.lateral_separation_min_m,
                     f"{foot} foot landing at {_xy(float(landing_in_world_xy[0]), float(landing_in_world_xy[1]))} is "
                     f"{lateral:.3f} m to its side of the stance foot at "
                     f"{_xy(float(stance_in_world_xy[0]), float(stance_in_world_xy[1]))} in the landing heading's "
                     f"frame; the rule crossed needs >= {model.lateral_separation_min_m:.3f} m: "
                     "turn less on this step or make it shorter")
    return OK


def swing_path_check(env, start_in_world_xy, end_in_world_xy,
                     model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> FootholdCheck:
    """Rule swing_obstacle: the straight top-view path of a swing foot keeps obstacle_clearance_m from every
    obstacle."""
    fm = foothold_map(env, model)
    ax, ay = float(start_in_world_xy[0]), float(start_in_world_xy[1])
    bx, by = float(end_in_world_xy[0]), float(end_in_world_xy[1])
    for k, (ox0, oy0, ox1, oy1) in enumerate(fm.obstacles):
        d = segment_box_distance(ax, ay, bx, by, ox0, oy0, ox1, oy1)
        if d < model.obstacle_clearance_m:
            return _fail("swing_obstacle", d, model.obstacle_clearance_m,
                         f"swing {_xy(ax, ay)} -> {_xy(bx, by)} passes {d:.3f} m from obstacle "
                         f"'{env.obstacles[k].name}'; the rule swing_obstacle needs >= "
                         f"{model.obstacle_clearance_m:.3f} m: keep the path away from it")
    return OK


def _leg_sweep(fx0, fy0, sn0, cs0, fx1, fy1, sn1, cs1, ahead, behind) -> tuple:
    """The quadrilateral (b0, a0, a1, b1) a leg sweeps in top view while its foot swings from
    (fx0, fy0) (heading sin sn0, cos cs0) to (fx1, fy1): at each end the leg is the segment from
    ``behind`` m behind its foot (thigh and hip) to ``ahead`` m in front of it (the knee)."""
    return (fx0 - behind * cs0, fy0 - behind * sn0, fx0 + ahead * cs0, fy0 + ahead * sn0,
            fx1 + ahead * cs1, fy1 + ahead * sn1, fx1 - behind * cs1, fy1 - behind * sn1)


def leg_sweep_check(env, lift_off: Contact, touchdown: Contact, side,
                    model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> FootholdCheck:
    """Rule leg_obstacle: the top-view sweep of the ``side`` leg swinging from its foot at robot
    contact ``lift_off`` to its foot at ``touchdown`` (_leg_sweep: leg_behind_m behind to
    leg_ahead_m in front of the foot along each contact's heading) keeps leg_clearance_m from
    every obstacle box. During a turn this is not the straight foot path: the knee in front of
    the foot swings with the heading."""
    fm = foothold_map(env, model)
    s = side_sign(side)
    half = model.half_width_m
    a, b = Contact(*lift_off), Contact(*touchdown)
    fa, fb = _foot(a, s, half), _foot(b, s, half)
    quad = _leg_sweep(fa[0], fa[1], math.sin(a.heading), math.cos(a.heading), fb[0], fb[1], math.sin(b.heading),
                      math.cos(b.heading), model.leg_ahead_m, model.leg_behind_m)
    for k, (ox0, oy0, ox1, oy1) in enumerate(fm.obstacles):
        d = quad_box_distance(quad, ox0, oy0, ox1, oy1)
        if d < model.leg_clearance_m:
            foot = "left" if s == LEFT_SIDE else "right"
            return _fail("leg_obstacle", d, model.leg_clearance_m,
                         f"the {foot} leg swinging {_xy(*fa)} -> {_xy(*fb)} (knee {model.leg_ahead_m:g} m ahead of the "
                         f"foot, thigh {model.leg_behind_m:g} m behind it) sweeps {d:.3f} m from obstacle "
                         f"'{env.obstacles[k].name}'; the rule leg_obstacle needs >= {model.leg_clearance_m:.3f} m: "
                         "keep the path, and the turns on it, further from the obstacle")
    return OK


# --- robot steps -----------------------------------------------------------------------------------
def changes_level(a: Contact, b: Contact) -> bool:
    """True when the planner step a -> b goes to another level (a stair, a drop)."""
    return abs(a.z - b.z) > HEIGHT_TOLERANCE_M


def feet_together(previous, from_contact: Contact) -> bool:
    """True when both feet stand beside ``from_contact``: at the plan's start (``previous`` None) or
    after a step-to level change (its last two robot contacts are the same contact)."""
    if previous is None:
        return True
    p, a = previous, from_contact
    return p.x == a.x and p.y == a.y and p.z == a.z and p.heading == a.heading


def steps_to(a: Contact, b: Contact, model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> bool:
    """True when the planner step a -> b is a level change walked step-to (model.step_to_rise_m)."""
    return abs(a.z - b.z) > HEIGHT_TOLERANCE_M and abs(a.z - b.z) + HEIGHT_TOLERANCE_M >= model.step_to_rise_m


def step_contacts(from_contact: Contact, to_contact: Contact, previous=None,
                  model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> tuple:
    """The robot contacts after ``from_contact`` that walk the planner step to ``to_contact``.

    One level: the midpoint (a + 0.5 (b - a) in x, y, z and heading, the conversion's arithmetic)
    and ``to_contact``. A level change: ``to_contact`` only (step-over-step: no contact fits on a
    0.6 m stair run between two risers with the edge distances above), or, when it rises or drops
    at least ``model.step_to_rise_m``, step-to: ``to_contact`` twice (one foot steps onto the new
    level, the other joins it), after ``from_contact`` once more when the feet do not stand together
    there yet (``previous``, the robot contact before ``from_contact``: feet_together), so no swing
    is longer than the planner step (step-over-step on 0.6 m treads swings a foot two treads on:
    1.2 m in 0.45 s, which landed 11-23 cm short on env2 and env3).
    """
    a, b = from_contact, to_contact
    if changes_level(a, b):
        if not steps_to(a, b, model):
            return (Contact(*b),)
        if feet_together(previous, a):
            return (Contact(*b), Contact(*b))
        return (Contact(*a), Contact(*b), Contact(*b))
    mid = Contact(a.x + 0.5 * (b.x - a.x), a.y + 0.5 * (b.y - a.y), a.z + 0.5 * (b.z - a.z),
                  a.heading + 0.5 * (b.heading - a.heading))
    return (mid, Contact(*b))


def previous_contact(before: Contact, from_contact: Contact, model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> Contact:
    """The robot contact just before ``from_contact``, given the planner contact ``before`` it."""
    if changes_level(before, from_contact) and not steps_to(before, from_contact, model):
        return Contact(*before)
    return step_contacts(before, from_contact, None, model)[-2]


def _foot(c: Contact, side: int, half: float) -> tuple:
    return (c.x - side * half * math.sin(c.heading), c.y + side * half * math.cos(c.heading))


def step_admissible(env, previous: Contact, from_contact: Contact, to_contact: Contact,
                    model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> FootholdCheck:
    """Every rule for the robot footholds of the planner step from_contact -> to_contact (Alg. 1 line 8 for feet).

    ``previous``: the robot contact before ``from_contact`` (``previous_contact``), or None at the
    plan's start (both feet stand beside p_0). Checks, for each robot contact of the step, both feet
    (foothold rules), both foot assignments of each robot step (crossed), and both swing paths
    (swing_obstacle). The search (successors.py, _astar_core.c) evaluates the same rules.
    """
    a = Contact(*from_contact)
    prev = a if previous is None else Contact(*previous)
    contacts = step_contacts(a, Contact(*to_contact), previous, model)
    standing = contacts[-1:] if changes_level(a, Contact(*to_contact)) else contacts
    half = model.half_width_m
    for c in standing:
        for side in (LEFT_SIDE, RIGHT_SIDE):
            check = foothold_admissible(env, _foot(c, side, half), c.z, model, (c.x, c.y))
            if not check.ok:
                return check
    stance = a
    for c in contacts:
        for side in (LEFT_SIDE, RIGHT_SIDE):
            check = lateral_separation_check(_foot(stance, -side, half), _foot(c, side, half), c.heading, side, model)
            if not check.ok:
                return check
        stance = c
    # The foot landing on contacts[i] swung from the contact two robot steps before it.
    line = (prev, a, *contacts)
    for i in range(2, len(line)):
        for side in (LEFT_SIDE, RIGHT_SIDE):
            check = swing_path_check(env, _foot(line[i - 2], side, half), _foot(line[i], side, half), model)
            if not check.ok:
                return check
    for i in range(2, len(line)):
        for side in (LEFT_SIDE, RIGHT_SIDE):
            check = leg_sweep_check(env, line[i - 2], line[i], side, model)
            if not check.ok:
                return check
    return OK


def step_ok(fm: FootholdMap, previous: Contact, a: Contact, b: Contact) -> bool:
    """step_admissible(env, previous, a, b, model).ok without messages, for the search (fm = foothold_map(env, model)).

    Same rules and arithmetic; _astar_core.c (step_ok) repeats these operations in this order.
    """
    model = fm.model
    half = model.half_width_m
    if abs(a.z - b.z) > HEIGHT_TOLERANCE_M:
        if abs(a.z - b.z) + HEIGHT_TOLERANCE_M >= model.step_to_rise_m:
            # Step-to (step_contacts): b twice, after a once more unless the feet stand together at a.
            together = previous is None or (previous.x == a.x and previous.y == a.y and previous.z == a.z
                                            and previous.heading == a.heading)
            contacts = (b, b) if together else (a, b, b)
        else:
            contacts = (b,)
        standing = (b,)
    else:
        contacts = (Contact(a.x + 0.5 * (b.x - a.x), a.y + 0.5 * (b.y - a.y), a.z + 0.5 * (b.z - a.z),
                            a.heading + 0.5 * (b.heading - a.heading)), b)
        standing = contacts
    # Feet of each contact: (left x, left y, right x, right y), one sin and cos per contact.
    feet = []
    for c in (previous if previous is not None else a, a, *contacts):
        sn, cs = math.sin(c.heading), math.cos(c.heading)
        feet.append((c.x - half * sn, c.y + half * cs, c.x - -1 * half * sn, c.y + -1 * half * cs, sn, cs))
    # Foothold rules at each new contact (a's feet were checked when they landed there).
    first = len(feet) - len(standing)
    for i, c in enumerate(standing):
        f = feet[first + i]
        if _foothold_violation(fm, f[0], f[1], c.z, c.x, c.y) is not None:
            return False
        if _foothold_violation(fm, f[2], f[3], c.z, c.x, c.y) is not None:
            return False
    lateral_min = model.lateral_separation_min_m
    for i in range(len(contacts)):
        stance, land = feet[1 + i], feet[2 + i]
        sn, cs = land[4], land[5]
        # Left lands beside the right stance foot, then right beside the left one (both assignments).
        if 1 * (cs * (land[1] - stance[3]) - sn * (land[0] - stance[2])) < lateral_min:
            return False
        if -1 * (cs * (land[3] - stance[1]) - sn * (land[2] - stance[0])) < lateral_min:
            return False
    if fm.obstacles:
        clearance = model.obstacle_clearance_m
        for i in range(2, len(feet)):
            p, q = feet[i - 2], feet[i]
            for ox0, oy0, ox1, oy1 in fm.obstacles:
                lo_x, hi_x, lo_y, hi_y = ox0 - clearance, ox1 + clearance, oy0 - clearance, oy1 + clearance
                for ax, ay, bx, by in ((p[0], p[1], q[0], q[1]), (p[2], p[3], q[2], q[3])):
                    if ((ax < lo_x and bx < lo_x) or (ax > hi_x and bx > hi_x) or (ay < lo_y and by < lo_y)
                            or (ay > hi_y and by > hi_y)):
                        continue  # farther than the clearance along one axis
                    if segment_box_distance(ax, ay, bx, by, ox0, oy0, ox1, oy1) < clearance:
                        return False
        ahead, behind, leg = model.leg_ahead_m, model.leg_behind_m, model.leg_clearance_m
        for i in range(2, len(feet)):
            p, q = feet[i - 2], feet[i]
            for k in (0, 2):
                quad = _leg_sweep(p[k], p[k + 1], p[4], p[5], q[k], q[k + 1], q[4], q[5], ahead, behind)
                lo_x, lo_y, hi_x, hi_y = quad_bounds(quad)
                for ox0, oy0, ox1, oy1 in fm.obstacles:
                    if hi_x < ox0 - leg or lo_x > ox1 + leg or hi_y < oy0 - leg or lo_y > oy1 + leg:
                        continue  # farther than the clearance along one axis
                    if quad_box_distance(quad, ox0, oy0, ox1, oy1) < leg:
                        return False
    return True


def start_admissible(env, start: Contact, model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> FootholdCheck:
    """Both feet of the plan's start contact p_0."""
    c = Contact(*start)
    for side in (LEFT_SIDE, RIGHT_SIDE):
        check = foothold_admissible(env, _foot(c, side, model.half_width_m), c.z, model, (c.x, c.y))
        if not check.ok:
            return check
    return OK


def plan_contacts(footsteps, model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> list:
    """The robot contact line of a plan's p_0 .. p_K [(x, y, z, heading)]: p_0 then step_contacts of each step."""
    points = [Contact(*map(float, p)) for p in footsteps]
    line = points[:1]
    for a, b in zip(points[:-1], points[1:]):
        line.extend(step_contacts(a, b, line[-2] if len(line) > 1 else None, model))
    return line


def plan_footholds(footsteps, model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> list:
    """[(contact index, side, foot (x, y), level z, heading)] of both feet at every robot contact of the plan."""
    out = []
    for i, c in enumerate(plan_contacts(footsteps, model)):
        for side in (LEFT_SIDE, RIGHT_SIDE):
            out.append((i, side, _foot(c, side, model.half_width_m), c.z, c.heading))
    return out


def check_plan(env, footsteps, model: FootholdModel = DEFAULT_FOOTHOLD_MODEL) -> list:
    """[FootholdCheck] of every failing start or step check of a plan's p_0 .. p_K (empty: all admissible)."""
    points = [Contact(*map(float, p)) for p in footsteps]
    failures = []
    if points:
        check = start_admissible(env, points[0], model)
        if not check.ok:
            failures.append(check)
    for k in range(1, len(points)):
        previous = None if k == 1 else previous_contact(points[k - 2], points[k - 1], model)
        check = step_admissible(env, previous, points[k - 1], points[k], model)
        if not check.ok:
            failures.append(check)
    return failures
