"""Closed-form motion primitives (Sec. IV) against numerical integration of eqs. (8)-(11)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ltl_planner.exceptions import PrimitiveError
from ltl_planner.primitives.keyframe import Keyframe, KeyframeValues
from ltl_planner.primitives.lip import GRAVITY_MPS2, pendulum_frequency, switch_point
from ltl_planner.primitives.primitive import MotionPrimitive
from ltl_planner.rules import expand_pattern

KEYFRAMES = expand_pattern(("m", "*", "*", "*", "*"), KeyframeValues())


def _integrate(primitive):
    """Integrate x'' = w1^2 x until zeta, then x'' = w2^2 (x - l) until t_{k+1} (eq. 11, typo fixed)."""
    k = primitive.keyframe
    w1, w2 = primitive.omega1, primitive.omega2
    zeta, end = primitive.switch.phase1_duration_s, primitive.duration_s
    t1 = primitive.sample_times_s[primitive.sample_times_s < zeta]
    t2 = primitive.sample_times_s[primitive.sample_times_s >= zeta]
    first = solve_ivp(lambda t, s: [s[1], w1 ** 2 * s[0]], (0.0, zeta), [0.0, primitive.v0_mps],
                      t_eval=t1, rtol=1e-12, atol=1e-13, dense_output=True)
    at_switch = first.sol(zeta)
    second = solve_ivp(lambda t, s: [s[1], w2 ** 2 * (s[0] - k.step_length_m)], (zeta, end), at_switch,
                       t_eval=t2, rtol=1e-12, atol=1e-13)
    return np.concatenate([first.y[0], second.y[0]]), np.concatenate([first.y[1], second.y[1]])


@pytest.mark.parametrize("v0, z0", [(0.4, 0.6), (0.5, 0.65), (0.6, 0.7)])
def test_closed_form_matches_integration(v0, z0):
    worst = 0.0
    for keyframe in KEYFRAMES:
        primitive = MotionPrimitive(v0, z0, keyframe, 0.02)
        x_num, xd_num = _integrate(primitive)
        worst = max(worst, np.max(np.abs(x_num - primitive.x)), np.max(np.abs(xd_num - primitive.xdot)))
    assert worst < 1e-6


def test_boundary_conditions_and_continuity_at_switch():
    for keyframe in KEYFRAMES:
        primitive = MotionPrimitive(0.5, 0.65, keyframe, 0.02)
        zeta = primitive.switch.phase1_duration_s
        before = primitive.state_at(np.array([zeta - 1e-9]), 0.15)
        after = primitive.state_at(np.array([zeta + 1e-9]), 0.15)
        for index in (0, 1, 3):  # x, x_dot, z are continuous (z_dot jumps between the planes)
            assert abs(before[index][0] - after[index][0]) < 1e-6
        end = primitive.state_at(np.array([primitive.duration_s]), 0.15)
        assert abs(end[0][0] - keyframe.step_length_m) < 1e-9
        assert abs(end[1][0] - keyframe.apex_velocity_mps) < 1e-9
        assert abs(end[3][0] - (0.15 + keyframe.apex_height_m)) < 1e-9
        start = primitive.state_at(np.array([0.0]), 0.15)
        assert abs(start[0][0]) < 1e-12 and abs(start[1][0] - 0.5) < 1e-12 and abs(start[3][0] - 0.65) < 1e-12
        x_s = primitive.switch.x_m
        assert abs(primitive.state_at(np.array([zeta]), 0.15)[3][0]
                   - (keyframe.switch_height_m + 0.15 * x_s / keyframe.step_length_m)) < 1e-9


def test_switch_point_lies_on_both_orbital_energies():
    w1, w2 = pendulum_frequency(0.65), pendulum_frequency(0.7)
    s = switch_point(0.4, w1, 0.6, 0.6, w2)
    assert abs(s.xdot_mps ** 2 - (0.4 ** 2 + w1 ** 2 * s.x_m ** 2)) < 1e-12
    assert abs(s.xdot_mps ** 2 - (0.6 ** 2 + w2 ** 2 * (s.x_m - 0.6) ** 2)) < 1e-12
    assert abs(w1 ** 2 - GRAVITY_MPS2 / 0.65) < 1e-12


def test_orbits_that_do_not_cross_raise_with_the_keyframe():
    keyframe = Keyframe(0.0, 0.1, 3.0, 0.65, 0.65, (1, 0, 2, 1, 1))
    with pytest.raises(PrimitiveError, match="do not cross"):
        MotionPrimitive(0.5, 0.65, keyframe, 0.02)


def test_samples_are_read_only_and_end_at_the_step_end():
    primitive = MotionPrimitive(0.5, 0.65, KEYFRAMES[0], 0.02)
    assert primitive.sample_times_s[-1] == primitive.duration_s
    assert np.all(np.diff(primitive.sample_times_s) <= 0.02 + 1e-12)
    with pytest.raises(ValueError):
        primitive.x[0] = 1.0
