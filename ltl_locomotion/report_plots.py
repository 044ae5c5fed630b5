"""PNG plots of a recorded run (matplotlib, Agg backend: no display needed)."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (the backend must be chosen first)
import numpy as np  # noqa: E402


def _stamp_s(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


def write_plots(record, offline_states: list, out_dir: Path) -> list:
    """Write top_view.png, tracking_errors.png, automaton_state.png into ``out_dir``; return their paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []

    figure, axes = plt.subplots(figsize=(7, 6))
    if record.com_plan is not None and record.com_plan.samples:
        planned = np.array([(s.position.x, s.position.y) for s in record.com_plan.samples])
        axes.plot(planned[:, 0], planned[:, 1], "--", color="tab:blue", label="planned CoM")
    if record.footsteps is not None:
        feet = np.array([(f.position.x, f.position.y) for f in record.footsteps.footsteps])
        if len(feet):
            axes.plot(feet[:, 0], feet[:, 1], "s", color="tab:gray", markersize=4, label="planned footsteps p_k")
    if record.com_position_in_world:
        actual = np.array(record.com_position_in_world)
        axes.plot(actual[:, 0], actual[:, 1], color="tab:red", label="measured CoM (/sim/com)")
    axes.set_xlabel("x in world [m]")
    axes.set_ylabel("y in world [m]")
    axes.set_aspect("equal", adjustable="datalim")
    axes.set_title("top view: plan vs actual CoM")
    axes.legend(loc="best")
    paths.append(out_dir / "top_view.png")
    figure.savefig(paths[-1], dpi=110)
    plt.close(figure)

    figure, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    if record.controller:
        times = np.array([_stamp_s(m.header) for m in record.controller])
        com_error = np.array([np.linalg.norm([m.com_position_error.x, m.com_position_error.y, m.com_position_error.z])
                              for m in record.controller])
        swing_error = np.array([m.swing_foot_error_m for m in record.controller])
        axes[0].plot(times, com_error * 1e3, color="tab:red")
        axes[1].plot(times, swing_error * 1e3, color="tab:purple")
    axes[0].set_ylabel("|CoM position error| [mm]")
    axes[1].set_ylabel("swing foot error [mm]")
    axes[1].set_xlabel("simulation time [s]")
    axes[0].set_title("tracking errors (planned minus measured)")
    paths.append(out_dir / "tracking_errors.png")
    figure.savefig(paths[-1], dpi=110)
    plt.close(figure)

    figure, axes = plt.subplots(figsize=(8, 3.5))
    if record.progress:
        times = np.array([_stamp_s(m.header) for m in record.progress])
        axes.step(times, [m.automaton_state for m in record.progress], where="post", label="live task monitor")
    if offline_states:
        axes.step(record.com_time_s, offline_states, where="post", linestyle="--", label="offline, recorded CoM")
    if record.com_plan is not None and record.com_plan.samples:
        from ltl_locomotion.plan_conversion import ConversionSettings

        # Plan time 0 is the end of the initial double support the controller adds before step 0.
        start_s = (_stamp_s(record.controller[0].header) if record.controller else 0.0) + \
            ConversionSettings().initial_double_support_s
        axes.step([start_s + s.time_s for s in record.com_plan.samples],
                  [s.automaton_state for s in record.com_plan.samples], where="post", alpha=0.6, label="plan")
    axes.set_xlabel("simulation time [s]")
    axes.set_ylabel("automaton state q [-]")
    axes.set_title("automaton state over time")
    axes.legend(loc="best")
    paths.append(out_dir / "automaton_state.png")
    figure.savefig(paths[-1], dpi=110)
    plt.close(figure)
    return paths
