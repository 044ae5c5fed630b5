"""A LIP-based WalkingPlan generator for the flat10 / stairs4 / turns30 scenarios.

Footsteps are laid out from step lengths, heading changes and terrain heights; the planned CoM is
the LIP solution whose DCM follows the nominal step DCMs of qp_controller.foot_placement
(ċ = ω (ξ* - c)), integrated at 1 ms and sampled into the N x 7 (t, x, y, z, vx, vy, vz) array
the planner also produces.
"""

from collections.abc import Callable, Sequence

import numpy as np

from qp_controller.exceptions import PlanError
from qp_controller.foot_placement import nominal_step_dcms, omega
from qp_controller.plan import FEET, Footstep, WalkingPlan


def lip_walking_plan(
    step_lengths_m: Sequence[float],
    heading_changes_rad: Sequence[float],
    terrain_height_m: Callable[[float, float], float] = lambda x, y: 0.0,
    step_duration_s: float = 0.4,
    initial_double_support_s: float = 0.5,
    step_width_m: float = 0.2,
    com_height_m: float = 0.70,
) -> WalkingPlan:
    """Plan straight or turning walking starting from feet side by side at the origin (heading 0).

    The right foot steps first; step i moves the swing foot ``step_lengths_m[i]`` ahead of the
    stance foot along heading ψ_i = ψ_{i-1} + heading_changes_rad[i], ``step_width_m`` to the side.
    """
    if len(step_lengths_m) != len(heading_changes_rad) or len(step_lengths_m) == 0:
        raise PlanError(
            f"step_lengths_m has {len(step_lengths_m)} entries and heading_changes_rad {len(heading_changes_rad)}; "
            "give one length and one heading change per step (at least one step)"
        )
    half = step_width_m / 2.0
    footsteps = [
        Footstep(FEET[1], np.array([0.0, -half, terrain_height_m(0.0, -half) + 0.01]), 0.0, 0.0),
        Footstep(FEET[0], np.array([0.0, half, terrain_height_m(0.0, half) + 0.01]), 0.0, initial_double_support_s),
    ]
    heading = 0.0
    time_s = initial_double_support_s
    for length, turn in zip(step_lengths_m, heading_changes_rad):
        heading += turn
        stance = footsteps[-1]
        swing_foot = FEET[1] if stance.foot == FEET[0] else FEET[0]
        side = 1.0 if swing_foot == FEET[0] else -1.0
        # Stance foot offset from the walking line, then the new foot on the other side of it.
        c, s = np.cos(heading), np.sin(heading)
        forward, left = np.array([c, s]), np.array([-s, c])
        line_point = stance.position_in_world[:2] + side * half * left
        xy = line_point + length * forward + side * half * left
        time_s += step_duration_s
        z = terrain_height_m(float(xy[0]), float(xy[1])) + 0.01
        footsteps.append(Footstep(swing_foot, np.array([xy[0], xy[1], z]), heading, time_s))
    return WalkingPlan(
        tuple(footsteps), _com_samples(footsteps, com_height_m), com_height_m=com_height_m,
        terrain_height_m=terrain_height_m
    )


def _com_samples(footsteps: list[Footstep], com_height_m: float, dt_s: float = 1e-3) -> np.ndarray:
    w = omega(com_height_m)
    xy = np.array([f.position_in_world[:2] for f in footsteps])
    durations = np.array([footsteps[k + 1].touchdown_time_s - footsteps[k].touchdown_time_s
                          for k in range(len(footsteps) - 1)] + [1.0])
    durations[0] = durations[1]
    dcm_start = nominal_step_dcms(xy, durations, com_height_m)
    t_ds = footsteps[1].touchdown_time_s
    feet_mid = 0.5 * (xy[0] + xy[1])
    # Across the line between the feet the CoM is an uncontrolled pendulum in double support, so
    # the plan starts with the lean whose growth e^{ω t} reaches the first step's DCM at t_ds.
    line = (xy[1] - xy[0]) / np.linalg.norm(xy[1] - xy[0])
    across = np.array([line[1], -line[0]])
    lean = float(np.dot(dcm_start[1] - feet_mid, across)) * np.exp(-w * t_ds)
    com = feet_mid + lean * across
    initial_dcm = com.copy()
    end = footsteps[-1].touchdown_time_s + 0.5
    rows = []
    stance = 1
    for t in np.arange(0.0, end, dt_s):
        while stance + 1 < len(footsteps) and t >= footsteps[stance + 1].touchdown_time_s:
            stance += 1
        if t < t_ds:
            blend = t / t_ds
            along = np.dot(initial_dcm + blend * (dcm_start[1] - initial_dcm) - feet_mid, line)
            dcm = feet_mid + along * line + lean * np.exp(w * t) * across
        elif stance + 1 < len(footsteps):
            p = xy[stance]
            dcm = p + (dcm_start[stance] - p) * np.exp(w * (t - footsteps[stance].touchdown_time_s))
        else:
            dcm = 0.5 * (xy[-1] + xy[-2])
        velocity = w * (dcm - com)
        z = com_height_m + footsteps[stance].position_in_world[2] - 0.01
        rows.append([t, com[0], com[1], z, velocity[0], velocity[1], 0.0])
        com = com + velocity * dt_s
    return np.array(rows)
