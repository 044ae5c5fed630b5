"""Per-step evidence (qp_controller.step_report) on hand-made terrain: edge distances, swing clearance."""

import math

import numpy as np
import pytest

from ltl_locomotion.walk import terrain_geometry
from qp_controller.step_report import (
    StepEvidence,
    StepEvidenceError,
    TouchdownRecord,
    edge_distance_m,
    swing_foot_of_phase,
    swing_min_clearance,
)
from sim_bridge.terrain import TerrainBox, TerrainDescription, stairs

# Treads of 0.15 m rise and 0.4 m run from x = 0.6 m, 1 m wide (|y| <= 0.5).
STAIRS = terrain_geometry(TerrainDescription(boxes=stairs(0.6, 0.15, 0.4, 3, width_m=1.0)))
FLAT = terrain_geometry(TerrainDescription())


def test_edge_distance_is_the_riser_in_front_or_the_side_drop_whichever_is_nearer():
    # 0.1 m before the riser up to tread 2 (x = 1.0 m), 0.5 m from the sides.
    assert edge_distance_m(STAIRS, (0.9, 0.0, 0.16)) == pytest.approx(0.1, abs=0.003)
    # 0.04 m from the side drop, 0.2 m from either riser.
    assert edge_distance_m(STAIRS, (0.8, 0.46, 0.16)) == pytest.approx(0.04, abs=0.003)
    assert edge_distance_m(FLAT, (0.0, 0.0, 0.01)) == 0.5


def test_a_ramp_is_not_an_edge_but_an_obstacle_is():
    ramp = TerrainDescription(height_function=lambda x, y: 0.3 * max(x, 0.0))
    assert edge_distance_m(terrain_geometry(ramp), (0.5, 0.0, 0.16)) == 0.5
    obstacle = TerrainBox(centre_in_world=(1.0, 0.0, 0.5), half_extents_m=(0.1, 0.1, 0.5))
    with_obstacle = TerrainDescription(boxes=(obstacle,), height_function=lambda x, y: 0.0)
    assert edge_distance_m(terrain_geometry(with_obstacle), (0.75, 0.0, 0.01)) == pytest.approx(0.15, abs=0.003)
    assert edge_distance_m(terrain_geometry(with_obstacle), (1.0, 0.0, 0.01)) == 0.0


def _swing_over_the_first_riser(height_above_tread_m: float, samples: int = 400):
    """A straight swing from the ground at x = 0.5 m to tread 1 at x = 0.8 m, whose middle stays at
    one height: the sphere bottom ``height_above_tread_m`` above the tread's top (0.15 m)."""
    times = np.linspace(0.0, 0.4, samples)
    x = np.linspace(0.5, 0.8, samples)
    z = np.full(samples, 0.15 + 0.01 + height_above_tread_m)
    return times, np.column_stack([x, np.zeros(samples), z])


def test_a_swing_6_mm_below_a_tread_edge_has_a_negative_clearance():
    times, path = _swing_over_the_first_riser(-0.006)
    clearance, phase = swing_min_clearance(STAIRS, times, path, (0.5, 0.0, 0.01), (0.8, 0.0, 0.16), pad_m=0.05)
    assert clearance == pytest.approx(-0.006, abs=1e-9)
    assert 0.15 <= phase <= 0.85


def test_a_swing_over_flat_ground_has_no_terrain_to_clear():
    times, path = _swing_over_the_first_riser(0.03)
    path[:, 2] = 0.05
    clearance, _ = swing_min_clearance(FLAT, times, path, (0.5, 0.0, 0.01), (0.8, 0.0, 0.01), pad_m=0.05)
    assert math.isinf(clearance)


def test_a_report_joins_the_touchdown_and_the_swing_it_ended():
    evidence = StepEvidence(STAIRS)
    times, path = _swing_over_the_first_riser(0.02)
    for time_s, position in zip(times, path):
        evidence.add_swing_sample(float(time_s), "left_foot", position)
    record = TouchdownRecord(
        touchdown_index=3, time_s=0.4, foot="left_foot", step_index=4, planned_step=True,
        planned_foothold_in_world=np.array([0.8, 0.1, 0.16]), landed_foothold_in_world=np.array([0.83, 0.14, 0.161]),
        stance_foothold_in_world=np.array([0.5, -0.1, 0.01]), lift_off_in_world=np.array([0.5, 0.0, 0.01]),
        dcm_error_in_world=np.array([0.03, -0.04]),
    )
    report = evidence.on_touchdown(record)
    assert report.foothold_error_horizontal_m == pytest.approx(0.05)
    assert report.foothold_error_vertical_m == pytest.approx(0.001)
    assert report.landed_height_above_terrain_m == pytest.approx(0.001)
    assert report.landed_edge_distance_m == pytest.approx(0.17, abs=0.003)  # riser at x = 1.0
    assert report.stance_edge_distance_m == pytest.approx(0.1, abs=0.003)  # first riser at x = 0.6
    assert report.swing_min_clearance_m == pytest.approx(0.02, abs=1e-9)
    assert report.dcm_error_m == pytest.approx(0.05)
    assert math.isnan(report.leg_terrain_distance_m)
    assert report.as_json()["leg_terrain_distance_m"] is None
    # The next touchdown without swing samples has no clearance to report.
    assert math.isnan(evidence.on_touchdown(record).swing_min_clearance_m)


def test_a_non_finite_sample_names_the_foot_and_the_fix():
    with pytest.raises(StepEvidenceError,
                       match=r"swing sample of right_foot at t = 1.000 s is \(nan, 0.0, 0.0\).*finite"):
        StepEvidence(FLAT).add_swing_sample(1.0, "right_foot", (float("nan"), 0.0, 0.0))


def test_the_swing_foot_is_named_by_the_phase_or_after_the_plan_by_the_last_landing():
    assert swing_foot_of_phase("single_support_left") == "right_foot"
    assert swing_foot_of_phase("done", "right_foot") == "left_foot"
    assert swing_foot_of_phase("double_support", "right_foot") is None
