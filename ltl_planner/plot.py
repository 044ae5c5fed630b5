"""Pictures: ``python -m ltl_planner.plot`` writes PNGs like Figs. 1, 7, 8 (plans) and 3, 4 (a primitive)."""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon as PolygonPatch  # noqa: E402

from ltl_planner.config_files import resolve  # noqa: E402
from ltl_planner.environment import Environment  # noqa: E402
from ltl_planner.planner import plan  # noqa: E402
from ltl_planner.primitives.keyframe import Keyframe  # noqa: E402
from ltl_planner.primitives.primitive import MotionPrimitive  # noqa: E402
from ltl_planner.tasks import load_tasks  # noqa: E402


def draw_environment(ax, env) -> None:
    """Terrain heights as an image, regions in their colours, obstacles in grey."""
    lo, hi = env.bounds.min_xy, env.bounds.max_xy
    xs = np.linspace(lo[0], hi[0], 300)
    ys = np.linspace(lo[1], hi[1], 200)
    gx, gy = np.meshgrid(xs, ys)
    image = ax.imshow(env.height_at(gx, gy), origin="lower", extent=(lo[0], hi[0], lo[1], hi[1]),
                      cmap="Greys", alpha=0.45, vmin=env.terrain.min_height_m() - 0.3)
    plt.colorbar(image, ax=ax, fraction=0.03, label="terrain height [m]")
    for region in env.regions:
        ax.add_patch(PolygonPatch(region.shape.outline(), closed=True, color=region.colour, alpha=0.45,
                                  label=region.prop))
    for obstacle in env.obstacles:
        ax.add_patch(PolygonPatch(obstacle.box.outline(), closed=True, color="dimgray"))
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def draw_plan(ax, result, colour_map="viridis", label="") -> None:
    """CoM path coloured by automaton state and the stance feet."""
    com = result.com
    states = result.com_automaton_states
    ax.scatter(com[:, 1], com[:, 2], c=states, cmap=colour_map, s=3, vmin=0,
               vmax=max(1, result.dfa.num_states - 1))
    feet = np.array([f[:2] for f in result.footsteps])
    ax.plot(feet[:, 0], feet[:, 1], "k.", markersize=3, label=f"feet {label}")


def plot_environment(env, tasks, scenario, out_dir: Path, timeout_s: float) -> Path:
    fig, ax = plt.subplots(figsize=(10, 7))
    draw_environment(ax, env)
    titles = []
    for (name, formula), cmap in zip(tasks.items(), ("cool", "autumn")):
        result = plan(env, formula, scenario=scenario, timeout_s=timeout_s)
        titles.append(f"{name}: {result.status}, cost {result.cost:.2f}")
        if result.status == "succeeded":
            draw_plan(ax, result, cmap, name)
    ax.set_title(f"{env.name} {scenario}: " + "; ".join(titles))
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys(), loc="upper left", fontsize=7)
    path = out_dir / f"{env.name}_{scenario}_plan.png"
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_primitive(out_dir: Path) -> Path:
    """Figs. 3 and 4: x-xdot phase portrait with both orbits and the switch, and sagittal x-z."""
    keyframe = Keyframe(0.0, 0.6, 0.4, 0.7, 0.68, (1, 2, 0, 2, 2))
    primitive = MotionPrimitive(0.6, 0.65, keyframe, 0.005)
    rise = 0.15
    t = np.linspace(0, primitive.duration_s, 400)
    x, xd, _, z, _, _ = primitive.state_at(t, rise)
    s = primitive.switch
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    xx = np.linspace(0, keyframe.step_length_m, 200)
    a.plot(xx, np.sqrt(primitive.v0_mps ** 2 + primitive.omega1 ** 2 * xx ** 2), "--", label="orbit about p_k")
    a.plot(xx, np.sqrt(keyframe.apex_velocity_mps ** 2 + primitive.omega2 ** 2 * (xx - keyframe.step_length_m) ** 2),
           "--", label="orbit about p_k+1")
    a.plot(x, xd, "k", label="primitive")
    a.plot(s.x_m, s.xdot_mps, "ro", label=f"switch zeta = {s.phase1_duration_s:.3f} s")
    a.set_xlabel("x [m]")
    a.set_ylabel("x_dot [m/s]")
    a.legend(fontsize=8)
    a.set_title("Fig. 3-like: phase portrait")
    b.plot(x, z, "k")
    b.plot([0, keyframe.step_length_m], [0, rise], "g^", markersize=10, label="feet")
    b.plot(s.x_m, float(primitive.state_at(np.array([s.phase1_duration_s]), rise)[3][0]), "ro", label="switch")
    b.set_xlabel("x [m]")
    b.set_ylabel("z [m]")
    b.legend(fontsize=8)
    b.set_title(f"Fig. 4-like: sagittal plane, step rise {rise} m")
    path = out_dir / "primitive_phase_sagittal.png"
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def main(argv=None) -> int:
    """Write the PNGs to --out (default bench/plots)."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="bench/plots")
    parser.add_argument("--envs", default="env1,env2,env3")
    parser.add_argument("--scenario", default="scn1")
    parser.add_argument("--timeout-s", type=float, default=120.0)
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(plot_primitive(out))
    tasks = load_tasks()
    for name in args.envs.split(","):
        env = Environment.from_yaml(resolve(name, "environments"))
        print(plot_environment(env, tasks, args.scenario, out, args.timeout_s))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
