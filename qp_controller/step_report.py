"""Evidence of each robot step: where it was planned and where it landed, how far
both feet stand from the nearest terrain edge, how low the swing came to the terrain and the DCM
error at touchdown. Pure: no ROS, no simulator.

The controller records a ``TouchdownRecord`` at each touchdown (WalkingController.touchdown_records_since);
``StepEvidence`` turns it, with the swing foot path measured during the step, into a ``StepReport``
against a ``TerrainGeometry``. ltl_walk and controller_node both use it; the closest leg–terrain
distance comes from the simulator (sim_bridge.leg_clearance) and is joined by the caller.
"""

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from qp_controller.controller_config import FOOT_RADIUS_M
from qp_controller.exceptions import QpControllerError
from qp_controller.swing_trajectory import SwingTerrainSettings

#: Along a search ray, the terrain jumping by more than this between two samples is an edge (a ramp
#: of the planner's steepest slope, 0.5, rises 1 cm between the 2 cm coarse samples) [m].
EDGE_JUMP_M = 0.02
#: How far around a foot an edge is searched; the distance is capped there [m].
EDGE_SEARCH_RADIUS_M = 0.5
#: Edge search resolution: spacing along each ray [m] (after a first pass at COARSE_STEP_M) and number of rays [-].
EDGE_SEARCH_STEP_M = 0.002
COARSE_STEP_M = 0.02
EDGE_SEARCH_RAYS = 32
#: The swing's minimum clearance is taken between these fractions of the swing's duration.
SWING_WINDOW = (0.15, 0.85)
#: At most this many swing samples are checked per step (the path is recorded every tick) [-].
SWING_SAMPLES_CHECKED = 120
#: Terrain higher than the lower end's level by more than this is an obstacle to the swing [m]
#: (qp_controller.gait.swing_check.LEVEL_TOLERANCE_M).
SWING_LEVEL_TOLERANCE_M = 0.005
# Eight directions, as padded_terrain_height_m probes them.
_UNIT_RING = np.column_stack([np.cos(np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)),
                              np.sin(np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False))])


class StepEvidenceError(QpControllerError):
    """A swing sample or a touchdown record is unusable."""


@dataclass(frozen=True)
class TouchdownRecord:
    """What the controller knew at one touchdown (world frame, foot sphere centres) [m, s].

    touchdown_index: touchdowns since reset, this one included; time_s: simulator time;
    step_index: footstep k of the walked plan (balance steps continue the count); planned_step:
    False for a balance step after the plan; dcm_error_in_world: measured minus nominal DCM (xy).
    """

    touchdown_index: int
    time_s: float
    foot: str
    step_index: int
    planned_step: bool
    planned_foothold_in_world: np.ndarray
    landed_foothold_in_world: np.ndarray
    stance_foothold_in_world: np.ndarray
    lift_off_in_world: np.ndarray
    dcm_error_in_world: np.ndarray


@dataclass(frozen=True)
class TerrainGeometry:
    """The terrain as the evidence reads it.

    height_at(x, y) -> z [m], vectorised over arrays; blocked(x, y) -> bool array, True inside an
    obstacle's footprint or outside the world (None: nothing is blocked).
    """

    height_at: Callable
    blocked: Callable | None = None

    def height_scalar(self, x: float, y: float) -> float:
        """height_at for one point [m]."""
        return float(self.height_at(np.asarray(x, dtype=float), np.asarray(y, dtype=float)))


def terrain_geometry_from_environment(environment) -> TerrainGeometry:
    """TerrainGeometry of an ``ltl_planner`` Environment: its height map; obstacles and the world edge blocked."""
    return TerrainGeometry(
        height_at=environment.height_at,
        blocked=lambda x, y: environment.in_collision(x, y, clearance_m=0.0),
    )


def terrain_geometry_from_height(height_at_scalar: Callable[[float, float], float]) -> TerrainGeometry:
    """TerrainGeometry of a scalar height function (sim_bridge TerrainDescription.height_at)."""
    vectorised = np.vectorize(lambda x, y: float(height_at_scalar(float(x), float(y))), otypes=[float])
    return TerrainGeometry(height_at=vectorised)


@dataclass(frozen=True)
class StepReport:
    """Evidence of one step (units in the names; positions world frame, sphere centres).

    landed_height_above_terrain_m: landed sphere bottom above the terrain under its centre.
    *_edge_distance_m: horizontal distance from the foot to the nearest edge of the terrain it
    stands on: where the height jumps by more than EDGE_JUMP_M between two samples 5 mm apart (a
    riser, a side drop; a ramp does not), an obstacle's footprint or the world edge, searched on
    EDGE_SEARCH_RAYS rays and capped at edge_search_radius_m (the first sample past the edge, at
    most EDGE_SEARCH_STEP_M beyond it; rays 11° apart can miss a corner by ~r·0.1).
    swing_min_clearance_m: the foot sphere's bottom above the highest terrain within pad_m of its
    centre, where that terrain is higher than the lower end's level (a riser, the edge stepped
    off), over the samples of SWING_WINDOW that are at least pad_m from both ends
    (qp_controller.gait.swing_check's min_clearance_m on the measured path); inf when no such
    terrain was near the path (flat ground), NaN without samples.
    leg_terrain_distance_m: closest thigh/shank–terrain distance during the step from the
    simulator (NaN when not measured or no leg within its search distance).
    """

    touchdown_index: int
    time_s: float
    foot: str
    step_index: int
    planned_step: bool
    planned_foothold_in_world: tuple[float, float, float]
    landed_foothold_in_world: tuple[float, float, float]
    foothold_error_horizontal_m: float
    foothold_error_vertical_m: float
    landed_height_above_terrain_m: float
    landed_edge_distance_m: float
    stance_edge_distance_m: float
    edge_search_radius_m: float
    swing_min_clearance_m: float
    swing_min_clearance_phase: float
    dcm_error_in_world: tuple[float, float]
    dcm_error_m: float
    leg_terrain_distance_m: float = float("nan")

    def as_json(self) -> dict:
        """A JSON-safe dict: inf and NaN become None."""
        out = {}
        for name in self.__dataclass_fields__:
            value = getattr(self, name)
            if isinstance(value, tuple):
                value = [_finite_or_none(v) for v in value]
            elif isinstance(value, float):
                value = _finite_or_none(value)
            out[name] = value
        return out


def _finite_or_none(value):
    return float(value) if isinstance(value, (int, float)) and math.isfinite(value) else None


def _first_edge_radius(terrain: TerrainGeometry, x0: float, y0: float, radii: np.ndarray) -> float | None:
    """The smallest of ``radii`` at which some ray from (x0, y0) meets an edge (None: none)."""
    angles = np.linspace(0.0, 2.0 * np.pi, EDGE_SEARCH_RAYS, endpoint=False)
    xs = x0 + np.outer(np.cos(angles), radii)
    ys = y0 + np.outer(np.sin(angles), radii)
    heights = terrain.height_at(xs, ys)
    edge = np.zeros(xs.shape, dtype=bool)
    edge[:, 1:] = np.abs(np.diff(heights, axis=1)) > EDGE_JUMP_M
    if terrain.blocked is not None:
        edge |= np.asarray(terrain.blocked(xs, ys), dtype=bool)
    hits = np.nonzero(edge.any(axis=0))[0]
    return float(radii[hits[0]]) if len(hits) else None


def edge_distance_m(terrain: TerrainGeometry, foot_in_world, radius_m: float = EDGE_SEARCH_RADIUS_M) -> float:
    """Horizontal distance from ``foot_in_world`` to the nearest edge of the terrain it stands on
    (StepReport) [m], capped at ``radius_m``; 0 when the foot itself stands on an obstacle.

    Searched at COARSE_STEP_M, then again at EDGE_SEARCH_STEP_M over the last coarse interval (a
    ramp rises at most 0.5 x COARSE_STEP_M between coarse samples, well under EDGE_JUMP_M)."""
    x0, y0 = float(foot_in_world[0]), float(foot_in_world[1])
    coarse = _first_edge_radius(terrain, x0, y0, np.arange(0.0, radius_m + 1e-9, COARSE_STEP_M))
    if coarse is None:
        return float(radius_m)
    if coarse == 0.0:
        return 0.0
    fine = _first_edge_radius(terrain, x0, y0, np.arange(coarse - COARSE_STEP_M, coarse + 1e-9, EDGE_SEARCH_STEP_M))
    return coarse if fine is None else fine


def swing_min_clearance(terrain: TerrainGeometry, times_s: np.ndarray, path_in_world: np.ndarray,
                        lift_off_in_world, landed_in_world, pad_m: float) -> tuple[float, float]:
    """(clearance [m], phase [-]) of a measured swing path (StepReport.swing_min_clearance_m)."""
    if len(times_s) < 2:
        return float("nan"), float("nan")
    start_s, end_s = float(times_s[0]), float(times_s[-1])
    phases = (times_s - start_s) / max(end_s - start_s, 1e-9)
    inside = np.nonzero((phases >= SWING_WINDOW[0]) & (phases <= SWING_WINDOW[1]))[0]
    if len(inside) == 0:
        return float("nan"), float("nan")
    inside = inside[:: max(1, int(np.ceil(len(inside) / SWING_SAMPLES_CHECKED)))]
    x, y, z = path_in_world[inside, 0], path_in_world[inside, 1], path_in_world[inside, 2]
    far = ((np.hypot(x - lift_off_in_world[0], y - lift_off_in_world[1]) >= pad_m)
           & (np.hypot(x - landed_in_world[0], y - landed_in_world[1]) >= pad_m))
    # The highest terrain at the centre and on a ring of eight points pad_m around it, as
    # qp_controller.swing_trajectory.padded_terrain_height_m, in one vectorised call.
    ring = np.vstack([[0.0, 0.0], pad_m * _UNIT_RING])
    highest = np.max(terrain.height_at(x[:, None] + ring[:, 0], y[:, None] + ring[:, 1]), axis=1)
    lower_m = min(float(lift_off_in_world[2]), float(landed_in_world[2])) - FOOT_RADIUS_M
    clearance = z - FOOT_RADIUS_M - highest
    counted = far & (highest > lower_m + SWING_LEVEL_TOLERANCE_M)
    if not counted.any():
        return float("inf"), float("nan")
    best = int(np.argmin(np.where(counted, clearance, np.inf)))
    return float(clearance[best]), float(phases[inside[best]])


class StepEvidence:
    """Collects the swing foot path tick by tick and turns each TouchdownRecord into a StepReport."""

    def __init__(self, terrain: TerrainGeometry, pad_m: float = SwingTerrainSettings().pad_m,
                 edge_search_radius_m: float = EDGE_SEARCH_RADIUS_M) -> None:
        if not pad_m > 0.0 or not edge_search_radius_m > 0.0:
            raise StepEvidenceError(
                f"StepEvidence pad_m = {pad_m!r}, edge_search_radius_m = {edge_search_radius_m!r}: both must be > 0 m; "
                "pass positive lengths"
            )
        self._terrain = terrain
        self._pad_m = pad_m
        self._radius_m = edge_search_radius_m
        self._times: list[float] = []
        self._path: list[tuple[float, float, float]] = []
        self._swing_foot: str | None = None
        # (foothold, its edge distance) of the last touchdown: the next step's stance foot.
        self._last_landed: tuple[np.ndarray, float] | None = None
        self.reports: list[StepReport] = []

    def add_swing_sample(self, time_s: float, foot: str, position_in_world) -> None:
        """The swinging ``foot``'s measured sphere centre at ``time_s`` [s, m]; a change of foot starts a new path.

        Raises:
            StepEvidenceError: a non-finite position.
        """
        x, y, z = (float(v) for v in position_in_world)
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
            raise StepEvidenceError(
                f"swing sample of {foot} at t = {time_s:.3f} s is ({x}, {y}, {z}): a foot position must be finite; "
                "pass the measured (or forward-kinematics) foot centre"
            )
        if foot != self._swing_foot:
            self._swing_foot = foot
            self._times.clear()
            self._path.clear()
        self._times.append(float(time_s))
        self._path.append((x, y, z))

    def on_touchdown(self, record: TouchdownRecord) -> StepReport:
        """The StepReport of ``record``, from the path recorded since its foot began to swing."""
        terrain = self._terrain
        planned = np.asarray(record.planned_foothold_in_world, dtype=float)
        landed = np.asarray(record.landed_foothold_in_world, dtype=float)
        if self._swing_foot == record.foot and self._times:
            times = np.asarray(self._times)
            path = np.asarray(self._path)
        else:
            times, path = np.zeros(0), np.zeros((0, 3))
        clearance_m, clearance_phase = swing_min_clearance(
            terrain, times, path, np.asarray(record.lift_off_in_world, dtype=float), landed, self._pad_m)
        self._times.clear()
        self._path.clear()
        self._swing_foot = None
        dcm_error = np.asarray(record.dcm_error_in_world, dtype=float)[:2]
        landed_edge_m = edge_distance_m(terrain, landed, self._radius_m)
        stance = np.asarray(record.stance_foothold_in_world, dtype=float)
        if self._last_landed is not None and np.allclose(self._last_landed[0], stance, atol=1e-9):
            stance_edge_m = self._last_landed[1]  # the stance foot has not moved since it landed
        else:
            stance_edge_m = edge_distance_m(terrain, stance, self._radius_m)
        self._last_landed = (landed, landed_edge_m)
        report = StepReport(
            touchdown_index=int(record.touchdown_index),
            time_s=float(record.time_s),
            foot=record.foot,
            step_index=int(record.step_index),
            planned_step=bool(record.planned_step),
            planned_foothold_in_world=tuple(float(v) for v in planned),
            landed_foothold_in_world=tuple(float(v) for v in landed),
            foothold_error_horizontal_m=float(np.hypot(*(landed[:2] - planned[:2]))),
            foothold_error_vertical_m=float(landed[2] - planned[2]),
            landed_height_above_terrain_m=float(landed[2] - FOOT_RADIUS_M - terrain.height_scalar(landed[0],
                                                                                                  landed[1])),
            landed_edge_distance_m=landed_edge_m,
            stance_edge_distance_m=stance_edge_m,
            edge_search_radius_m=float(self._radius_m),
            swing_min_clearance_m=float(clearance_m),
            swing_min_clearance_phase=float(clearance_phase),
            dcm_error_in_world=(float(dcm_error[0]), float(dcm_error[1])),
            dcm_error_m=float(np.hypot(dcm_error[0], dcm_error[1])),
        )
        self.reports.append(report)
        return report


def swing_foot_of_phase(phase: str, last_landed_foot: str | None = None) -> str | None:
    """The swinging foot for a ControllerDiagnostics phase: from the phase in single support; in
    "done" (the balance steps after the plan, which the phase does not name) the foot that did not
    land last; None otherwise."""
    if phase == "single_support_left":
        return "right_foot"
    if phase == "single_support_right":
        return "left_foot"
    if phase == "done" and last_landed_foot is not None:
        return "left_foot" if last_landed_foot == "right_foot" else "right_foot"
    return None


__all__ = ["StepEvidence", "StepEvidenceError", "StepReport", "TerrainGeometry", "TouchdownRecord", "edge_distance_m",
           "swing_foot_of_phase", "swing_min_clearance", "terrain_geometry_from_environment",
           "terrain_geometry_from_height"]
