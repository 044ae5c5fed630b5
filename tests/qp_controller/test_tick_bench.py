"""bench.tick_bench: the stage split is consistent and the controller module is restored."""

import numpy as np
import pytest

from bench import tick_bench
from qp_controller import walking_controller as walking
from qp_controller.solve import SolverSettings

PATCHED = ("state_from_observation", "compute_model_terms", "build_qp", "solve_qp")


def test_instrumentation_is_undone_even_on_error():
    before = {name: getattr(walking, name) for name in PATCHED}
    with pytest.raises(RuntimeError, match="inside"):
        with tick_bench._instrumented(tick_bench.REFERENCE_PATH, {}):
            assert walking.build_qp is not before["build_qp"]
            raise RuntimeError("inside")
    assert {name: getattr(walking, name) for name in PATCHED} == before


def test_flat10_bench_splits_every_qp_tick_into_stages():
    result = tick_bench.run_bench("flat10", tick_bench.FAST_PATH, SolverSettings())
    # Only the stop state's ticks run no QP (whether the gait falls is tested elsewhere).
    assert result.qp_ticks > 1000
    assert 0 < result.ticks - result.qp_ticks <= walking.ControllerConfig().stop_ticks
    for samples in (result.wall_s, result.cpu_s):
        stages = ("model update", "QP build", "solve", "controller rest", "controller tick")
        assert {len(samples[stage]) for stage in stages} == {result.qp_ticks}
        assert len(samples["sim step"]) == result.ticks
        parts = samples["model update"] + samples["QP build"] + samples["solve"] + samples["controller rest"]
        np.testing.assert_allclose(parts, samples["controller tick"], rtol=0.0, atol=1e-12)
        assert np.all(samples["QP build"] > 0.0) and np.all(samples["solve"] > 0.0)
    assert sum(result.solver_statuses.values()) == result.qp_ticks
    assert result.max_iterations <= SolverSettings().max_total_iterations
    text = tick_bench.format_result(result)
    for stage in tick_bench.STAGES:
        assert stage in text
    assert "real-time factor" in text
