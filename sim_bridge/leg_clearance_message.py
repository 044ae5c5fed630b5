"""SimDiagnostics fields of the closest leg–terrain distance (the ROS side of sim_bridge.leg_clearance)."""

from geometry_msgs.msg import Point

from sim_bridge.leg_clearance import LegClearanceMonitor


def leg_clearance_fields(monitor: LegClearanceMonitor | None) -> dict:
    """SimDiagnostics keyword arguments for the closest pair since the last report (clears it);
    NaN and empty when no leg came within the search distance or there is no monitor."""
    pair = monitor.window_minimum() if monitor is not None else None
    if pair is None:
        return {"min_leg_terrain_distance_m": float("nan"), "closest_leg_link": "", "closest_leg_time_s": float("nan")}
    x, y, z = (float(v) for v in pair.point_on_terrain_in_world)
    return {
        "min_leg_terrain_distance_m": float(pair.distance_m),
        "closest_leg_link": pair.link,
        "closest_leg_time_s": float(pair.time_s),
        "closest_leg_point_on_terrain": Point(x=x, y=y, z=z),
    }
