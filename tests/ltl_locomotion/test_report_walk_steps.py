"""ltl_walk --json on stairs4 (real PyBullet, DIRECT): one step report per touchdown with the
stairs' edges, the swings over the risers and the legs' distance to the treads."""

import contextlib
import io
import json
import math

import pytest

from ltl_locomotion.walk import main


@pytest.fixture(scope="module")
def stairs4_json():
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(["stairs4", "--json"])
    return code, out.getvalue().splitlines()


def test_every_touchdown_has_a_step_report(stairs4_json):
    code, lines = stairs4_json
    result = json.loads(lines[-1])
    assert code == 0
    steps = result["steps"]
    assert len(steps) == result["steps_completed"] + result["balance_steps"]
    assert [s["touchdown_index"] for s in steps] == list(range(1, len(steps) + 1))
    assert [s["planned_step"] for s in steps].count(False) == result["balance_steps"]
    # The table printed before the JSON line: a header and one line per step.
    assert sum(1 for line in lines if line.startswith("step foot")) == 1


def test_the_stairs_show_in_edge_distances_and_swing_clearances(stairs4_json):
    _code, lines = stairs4_json
    steps = json.loads(lines[-1])["steps"]
    # 0.4 m treads: a foot on a tread is within 0.4 m of a riser; on the approach no edge within 0.5 m.
    on_treads = [s for s in steps if 0.05 < s["landed_foothold_in_world"][2] < 0.3]  # treads 1-3, not the landing
    assert on_treads and all(s["landed_edge_distance_m"] < 0.4 for s in on_treads)
    # Swings over a riser have a finite clearance, above the terrain (the terrain-aware swing).
    climbing = [s["swing_min_clearance_m"] for s in steps if s["swing_min_clearance_m"] is not None]
    assert len(climbing) >= 4 and min(climbing) > 0.0
    assert all(s["dcm_error_m"] is not None and s["dcm_error_m"] < 0.5 for s in steps)


def test_the_legs_distance_to_the_terrain_is_measured_and_costed(stairs4_json):
    _code, lines = stairs4_json
    result = json.loads(lines[-1])
    assert 0.0 < result["min_leg_terrain_distance_m"] < 0.1
    assert result["min_leg_terrain_link"].endswith(("shank", "thigh"))
    assert 0 < result["leg_queries"] < 4710  # the adaptive stride skips ticks
    assert not math.isnan(result["leg_query_mean_us"])
    legs = [s["leg_terrain_distance_m"] for s in result["steps"] if s["leg_terrain_distance_m"] is not None]
    # Per step, the closest pair of its ticks; the run's minimum may come after the last touchdown.
    assert min(legs) >= result["min_leg_terrain_distance_m"]
