"""When a swing-foot contact counts as the step's touchdown (the step clock's switch rule)."""


def touchdown_accepted(in_contact: bool, phase: float, foot_z_in_world_m: float, target_z_in_world_m: float,
                       min_phase: float, level_tolerance_m: float) -> bool:
    """True when the swing foot touching the terrain ends the step: after ``min_phase`` of the step
    and within ``level_tolerance_m`` of the target's height [m]. A contact off the target's level
    is an edge caught on the way (measured on env1: a touchdown accepted on a tread edge 15 cm
    above its level became a fall one step later), so the swing goes on."""
    return in_contact and phase >= min_phase and abs(foot_z_in_world_m - target_z_in_world_m) < level_tolerance_m
