"""Tick-time benchmark: ``python -m qp_controller.bench_tick [SCENARIO]``.

Runs a whole ltl_walk scenario closed loop and prints p50/p99 of the controller compute per 1 ms
tick (model update + QP build + ProxSuite solve), of the solve alone, and the real-time factor of
simulation + control together (sim time / wall time; >= 1 means at least real time).
"""

import sys

from ltl_locomotion.walk import build_scenario, run_scenario


def main(argv: list[str] | None = None) -> int:
    """Print the benchmark numbers; returns 0."""
    args = sys.argv[1:] if argv is None else argv
    name = args[0] if args else "flat10"
    result = run_scenario(build_scenario(name))
    print(f"scenario: {name} (fell: {result.fell}, steps: {result.steps_completed}/{result.steps_planned})")
    print(f"tick compute p50: {result.tick_p50_ms:.3f} ms, p99: {result.tick_p99_ms:.3f} ms (target p99 < 1 ms)")
    print(f"qp solve p50: {result.qp_p50_ms:.3f} ms, p99: {result.qp_p99_ms:.3f} ms")
    print(f"real-time factor (sim {result.sim_time_s:.2f} s / wall {result.wall_time_s:.2f} s): "
          f"{result.sim_time_s / result.wall_time_s:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
