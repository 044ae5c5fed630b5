"""Closest leg–terrain distance from the simulator, sampled cheaply every tick.

A PyBullet closest-point query of the four leg links against the terrain costs a large part of
a physics step (docs/robot_and_control.md), so ``LegClearanceMonitor`` does not query every tick: after a
query that found the legs ``d`` from the terrain it waits as many ticks as a leg moving at
``max_leg_speed_m_s`` needs to close ``d - resolution_m``. The minimum it reports is therefore at
most ``resolution_m`` above the true one while no leg moves faster than that speed.
"""

from dataclasses import dataclass

from sim_bridge.exceptions import SimBridgeError

#: The links checked: thighs and shanks (feet are meant to touch the terrain).
LEG_LINK_NAMES = ("left_thigh", "left_shank", "right_thigh", "right_shank")


@dataclass(frozen=True)
class LinkTerrainDistance:
    """Closest point pair between one robot link and the terrain (levels, stairs, obstacles).

    distance_m: signed distance, negative when penetrating [m]; link: robot link name;
    point_on_link_in_world / point_on_terrain_in_world [m]; time_s: simulation time of the query [s].
    """

    distance_m: float
    link: str
    point_on_link_in_world: tuple[float, float, float]
    point_on_terrain_in_world: tuple[float, float, float]
    time_s: float = 0.0


class LegClearanceSettingsError(SimBridgeError):
    """A LegClearanceMonitor setting is out of range."""

    def __init__(self, name: str, value: float, rule: str) -> None:
        self.name = name
        self.value = value
        super().__init__(f"LegClearanceMonitor {name} = {value!r}: must be {rule}; pass a value {rule}")


class LegClearanceMonitor:
    """Minimum leg–terrain distance of a PyBullet backend, queried at an adaptive stride.

    ``update(time_s)`` once per tick; ``window_minimum()`` returns and clears the minimum since the
    last call (for /sim/diagnostics); ``overall_minimum`` is the minimum since construction.
    """

    def __init__(self, backend, link_names: tuple[str, ...] = LEG_LINK_NAMES, search_distance_m: float = 0.1,
                 max_leg_speed_m_s: float = 3.0, resolution_m: float = 0.005, max_stride_ticks: int = 20) -> None:
        """``backend``: anything with ``closest_terrain_distances(link_names, max_distance_m)`` and
        ``time_step_s`` (sim_bridge.pybullet_backend.PyBulletBackend)."""
        for name, value in (("search_distance_m", search_distance_m), ("max_leg_speed_m_s", max_leg_speed_m_s),
                            ("resolution_m", resolution_m)):
            if not value > 0.0:
                raise LegClearanceSettingsError(name, value, "> 0")
        if max_stride_ticks < 1:
            raise LegClearanceSettingsError("max_stride_ticks", max_stride_ticks, ">= 1")
        self._backend = backend
        self._links = tuple(link_names)
        self._search_m = search_distance_m
        self._closing_per_tick_m = max_leg_speed_m_s * backend.time_step_s
        self._resolution_m = resolution_m
        self._max_stride = max_stride_ticks
        self._wait_ticks = 0
        self.queries = 0
        self.ticks = 0
        self._window: LinkTerrainDistance | None = None
        self.overall_minimum: LinkTerrainDistance | None = None

    def update(self, time_s: float) -> LinkTerrainDistance | None:
        """Query when due; return the closest pair found this tick (None: not queried or none within
        ``search_distance_m``)."""
        self.ticks += 1
        if self._wait_ticks > 0:
            self._wait_ticks -= 1
            return None
        self.queries += 1
        closest = None
        for pair in self._backend.closest_terrain_distances(self._links, self._search_m):
            if closest is None or pair.distance_m < closest.distance_m:
                closest = pair
        distance_m = self._search_m if closest is None else closest.distance_m
        # Ticks a leg at the maximum speed needs to come within resolution_m of the terrain.
        stride = int((distance_m - self._resolution_m) / self._closing_per_tick_m)
        self._wait_ticks = min(max(stride, 0), self._max_stride - 1)
        if closest is None:
            return None
        closest = LinkTerrainDistance(closest.distance_m, closest.link, closest.point_on_link_in_world,
                                      closest.point_on_terrain_in_world, float(time_s))
        if self._window is None or closest.distance_m < self._window.distance_m:
            self._window = closest
        if self.overall_minimum is None or closest.distance_m < self.overall_minimum.distance_m:
            self.overall_minimum = closest
        return closest

    def window_minimum(self) -> LinkTerrainDistance | None:
        """The closest pair since the previous call (None: no leg within ``search_distance_m``)."""
        window, self._window = self._window, None
        return window

    @property
    def search_distance_m(self) -> float:
        """Legs farther than this from the terrain are reported as no distance [m]."""
        return self._search_m


def distance_or_nan(pair: LinkTerrainDistance | None) -> float:
    """``pair.distance_m``, NaN when no leg came within the search distance (messages carry floats)."""
    return float("nan") if pair is None else float(pair.distance_m)


def monitor_for(backend) -> LegClearanceMonitor | None:
    """A LegClearanceMonitor on ``backend``, or None for a backend without the closest-point query
    (a test double): the simulator then reports no leg distance (NaN)."""
    if not callable(getattr(backend, "closest_terrain_distances", None)):
        return None
    return LegClearanceMonitor(backend)


__all__ = ["LEG_LINK_NAMES", "LegClearanceMonitor", "LegClearanceSettingsError", "LinkTerrainDistance",
           "distance_or_nan", "monitor_for"]
