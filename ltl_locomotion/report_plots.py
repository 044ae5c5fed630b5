"""PNG plots of a recorded run (matplotlib, Agg backend: no display needed)."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (the backend must be chosen first)
import numpy as np  # noqa: E402

from ltl_planner.plot import draw_environment  # noqa: E402 (the same world drawing as ltl_plan_plot)
from qp_controller.gait.conversion import ConversionSettings  # noqa: E402


def _stamp_s(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


_END_STYLE = {"fell": ("X", "black", "FELL"), "violated": ("X", "tab:red", "VIOLATED"),
              "satisfied": ("*", "tab:green", "SATISFIED"), "ended": ("o", "tab:orange", "ENDED")}


def _draw_top_view(axes, record, environment, steps: list, end: dict | None) -> None:
    """The world (as ltl_plan_plot draws it) under the planned and measured paths and footholds,
    and a mark where the run ended."""
    if environment is not None:
        draw_environment(axes, environment)
    if record.com_plan is not None and record.com_plan.samples:
        planned = np.array([(s.position.x, s.position.y) for s in record.com_plan.samples])
        axes.plot(planned[:, 0], planned[:, 1], "--", color="tab:blue", linewidth=1, label="planned CoM")
    if record.footsteps is not None:
        feet = np.array([(f.position.x, f.position.y) for f in record.footsteps.footsteps])
        if len(feet):
            axes.plot(feet[:, 0], feet[:, 1], "s", color="tab:gray", markersize=3, label="planner contacts p_k")
    if record.com_position_in_world:
        actual = np.array(record.com_position_in_world)
        axes.plot(actual[:, 0], actual[:, 1], color="tab:red", linewidth=1.2, label="measured CoM (/sim/com)")
    if steps:
        planned = np.array([s["planned_foothold_in_world"][:2] for s in steps])
        landed = np.array([s["landed_foothold_in_world"][:2] for s in steps])
        axes.plot(planned[:, 0], planned[:, 1], "+", color="tab:purple", markersize=5, label="robot foothold, planned")
        for foot, colour in (("left_foot", "tab:green"), ("right_foot", "tab:brown")):
            mine = np.array([s["foot"] == foot for s in steps])
            axes.plot(landed[mine, 0], landed[mine, 1], "o", markerfacecolor="none", color=colour, markersize=4,
                      label=f"{foot.split('_')[0]} foot landed")
    if end is not None and end.get("com_in_world") is not None:
        marker, colour, word = _END_STYLE.get(end["how"], ("o", "black", end["how"].upper()))
        x, y = end["com_in_world"][:2]
        axes.plot([x], [y], marker, color=colour, markersize=14, markeredgecolor="white", label=f"end: {word}")
        # The label goes towards the middle of the plot so that it stays inside the axes.
        x_low, x_high = axes.get_xlim()
        right_half = x > 0.5 * (x_low + x_high)
        axes.annotate(f"{word} t={end['time_s']:.2f} s\n{end['detail'][:70]}", (x, y),
                      xytext=(-10 if right_half else 10, 10), ha="right" if right_half else "left",
                      textcoords="offset points", fontsize=7, color=colour,
                      bbox={"boxstyle": "round", "facecolor": "white", "alpha": 0.8})
    axes.set_xlabel("x in world [m]")
    axes.set_ylabel("y in world [m]")
    axes.set_aspect("equal", adjustable="box" if environment is not None else "datalim")
    name = environment.name if environment is not None else "no environment"
    axes.set_title(f"top view ({name}): plan vs actual")
    handles, labels = axes.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    axes.legend(unique.values(), unique.keys(), loc="best", fontsize=6)


def _values(steps: list, key: str, scale: float = 1e3) -> np.ndarray:
    return np.array([np.nan if s[key] is None else s[key] * scale for s in steps], dtype=float)


def _draw_step_evidence(figure, steps: list, end: dict | None) -> None:
    """Per-step evidence against the touchdown index (millimetres), the danger line at 0."""
    axes = figure.subplots(4, 1, sharex=True)
    index = np.array([s["touchdown_index"] for s in steps])
    axes[0].plot(index, _values(steps, "foothold_error_horizontal_m"), ".-", label="horizontal")
    axes[0].plot(index, _values(steps, "foothold_error_vertical_m"), ".-", label="vertical (landed - planned)")
    axes[0].set_ylabel("foothold\nerror [mm]")
    radius_mm = (steps[0]["edge_search_radius_m"] or 0.5) * 1e3 if steps else 500.0
    axes[1].plot(index, _values(steps, "landed_edge_distance_m"), ".-", label="landed foot")
    axes[1].plot(index, _values(steps, "stance_edge_distance_m"), ".", alpha=0.6, label="stance foot")
    axes[1].set_ylim(0, radius_mm * 1.05)
    axes[1].set_ylabel(f"to edge [mm]\n(cap {radius_mm:.0f})")
    clearance = _values(steps, "swing_min_clearance_m")
    axes[2].plot(index, clearance, ".-", color="tab:purple",
                 label="swing min clearance (terrain above the lower level)")
    axes[2].plot(index, _values(steps, "leg_terrain_distance_m"), ".-", color="tab:red",
                 label="closest thigh/shank-terrain (PyBullet; gap: none within 0.1 m)")
    axes[2].axhline(0.0, color="black", linewidth=0.8)
    axes[2].set_ylabel("clearance [mm]")
    axes[3].plot(index, _values(steps, "dcm_error_m"), ".-", color="tab:orange")
    axes[3].set_ylabel("DCM error at\ntouchdown [mm]")
    axes[3].set_xlabel("touchdown")
    for ax in axes[:3]:
        ax.legend(loc="best", fontsize=6)
    for ax in axes:
        ax.grid(alpha=0.3)
    unplanned = [s["touchdown_index"] for s in steps if not s["planned_step"]]
    if unplanned:
        for ax in axes:
            ax.axvspan(min(unplanned) - 0.5, max(unplanned) + 0.5, color="grey", alpha=0.15)
    title = "per-step evidence (/controller/step_report)"
    if end is not None:
        title += f"; run {end['how']} at t = {end['time_s']:.2f} s"
    axes[0].set_title(title, fontsize=9)


def write_plots(record, offline_states: list, out_dir: Path, environment=None, steps: list | None = None,
                end: dict | None = None) -> list:
    """Write top_view.png, step_evidence.png (when the bag has step reports), tracking_errors.png and
    automaton_state.png into ``out_dir``; return their paths. ``environment``: the ltl_planner
    Environment drawn under the top view (None: bare axes); ``steps``, ``end``: as
    ltl_locomotion.report's step_evidence and run_end."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    steps = steps or []

    figure, axes = plt.subplots(figsize=(10, 8) if environment is not None else (7, 6))
    _draw_top_view(axes, record, environment, steps, end)
    paths.append(out_dir / "top_view.png")
    figure.savefig(paths[-1], dpi=120, bbox_inches="tight")
    plt.close(figure)

    if steps:
        figure = plt.figure(figsize=(10, 9))
        _draw_step_evidence(figure, steps, end)
        paths.append(out_dir / "step_evidence.png")
        figure.savefig(paths[-1], dpi=110, bbox_inches="tight")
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
