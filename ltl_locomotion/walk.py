"""``ltl_walk SCENARIO [--json] [--gui] [--actuation-delay-ticks D]``: closed-loop walking scenarios in
PyBullet, no ROS.

Scenarios: flat10 (paper Fig. 9), stairs4 (Fig. 10), turns30 (30 steps, ±0.3 rad heading
changes and a level change), env1 (the planner's env1 plan for φ1, ltl_locomotion.walk_env1), and
ENV:TASK such as env3:phi1 (the planner's robot-paced plan of a task of config/tasks.yaml on an
environment of config/environments, walked the same way as env1).
With --json the last output line is a JSON object with steps_completed (planned steps),
balance_steps (steps in place after the plan), fell, fall_detail, com_rms_m, foot_error_m,
qp_p50_ms, qp_p99_ms, tick_p50_ms, tick_p99_ms, safe_command_ticks, sim_time_s, wall_time_s,
min_leg_terrain_distance_m (thighs and shanks, PyBullet; null: none came within 0.1 m), the leg
query's count and cost, and ``steps``: one qp_controller.step_report.StepReport per touchdown
(planned vs landed foothold, both feet's edge distances, the swing's minimum clearance, the DCM
error at touchdown, the closest leg–terrain distance during the step).
The command computed from tick k's state is applied at tick k + D (D = 0 by default, as sim_node's
``actuation_delay_ticks``: ltl_locomotion.lockstep), so this loop walks what the graph walks.
"""

import argparse
import json
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from ltl_locomotion.lockstep import ACTUATION_DELAY_TICKS, ActuationDelayLine
from ltl_locomotion.scenario import Scenario
from ltl_planner.tasks import load_tasks
from ltl_share.paths import config_directory
from qp_controller.lip_plan import lip_walking_plan
from qp_controller.robot_model import load_robot_model, standing_posture
from qp_controller.step_report import StepEvidence, StepReport, TerrainGeometry, swing_foot_of_phase
from qp_controller.walking_controller import ControllerConfig, WalkingController
from sim_bridge.fall_detection import detect_fall
from sim_bridge.leg_clearance import LegClearanceMonitor, distance_or_nan
from sim_bridge.pybullet_backend import PyBulletBackend
from sim_bridge.terrain import TerrainBox, TerrainDescription, stairs

SCENARIOS = ("flat10", "stairs4", "turns30", "env1")


@dataclass(frozen=True)
class WalkResult:
    """Numbers of one closed-loop run (units in the names)."""

    scenario: str
    steps_planned: int
    steps_completed: int
    balance_steps: int
    fell: bool
    fall_detail: str
    com_rms_m: float
    foot_error_m: float
    foot_error_max_m: float
    qp_p50_ms: float
    qp_p99_ms: float
    tick_p50_ms: float
    tick_p99_ms: float
    safe_command_ticks: int
    sim_time_s: float
    wall_time_s: float
    # Closest thigh/shank–terrain distance of the run (NaN: none within the monitor's 0.1 m) [m].
    min_leg_terrain_distance_m: float = float("nan")
    min_leg_terrain_link: str = ""
    leg_queries: int = 0
    leg_query_mean_us: float = float("nan")
    steps: list = field(default_factory=list)

    def as_json(self) -> dict:
        """JSON-safe dict (NaN becomes null; steps as StepReport.as_json)."""
        out = asdict(self)
        out["steps"] = [step.as_json() for step in self.steps]
        for key, value in out.items():
            if isinstance(value, float) and not np.isfinite(value):
                out[key] = None
        return out


def flat_scenario(steps: int = 10) -> Scenario:
    """Flat ground, constant heading, ``steps`` steps (the last is a capture step)."""
    lengths = [0.2] + [0.3] * (steps - 2) + [0.15]
    return Scenario("flat10", TerrainDescription(), lip_walking_plan(lengths, [0.0] * steps))


def stairs_scenario() -> Scenario:
    """Two flat steps then four stairs of 0.08 m rise and 0.4 m run, then a capture step on the landing."""
    terrain = TerrainDescription(boxes=stairs(first_step_x_m=0.6, rise_m=0.08, run_m=0.4, count=4))
    lengths = [0.2, 0.3, 0.3, 0.4, 0.4, 0.4, 0.4, 0.2]
    plan = lip_walking_plan(lengths, [0.0] * len(lengths), terrain.height_at, step_duration_s=0.45)
    return Scenario("stairs4", terrain, plan)


def turns_scenario() -> Scenario:
    """30 steps with heading changes of ±0.3 rad and a 0.05 m level change (a raised platform)."""
    turns = [0.0, 0.0, 0.3, 0.3, 0.0, -0.3, -0.3, 0.0, 0.0, -0.3, 0.0, 0.3, 0.0, 0.0, 0.3,
             0.3, 0.0, -0.3, -0.3, 0.0, 0.0, 0.3, -0.3, 0.0, 0.0, -0.3, 0.3, 0.0, 0.0, 0.0]
    lengths = [0.2] + [0.3] * 28 + [0.15]
    # The platform is placed where the plan passes after ~12 steps (computed on flat first).
    flat = lip_walking_plan(lengths, turns)
    start = flat.footsteps[14].position_in_world
    platform = TerrainBox(centre_in_world=(start[0] + 2.5, start[1], 0.025), half_extents_m=(2.3, 3.0, 0.025))
    terrain = TerrainDescription(boxes=(platform,))
    return Scenario("turns30", terrain, lip_walking_plan(lengths, turns, terrain.height_at))


def terrain_geometry(terrain: TerrainDescription) -> TerrainGeometry:
    """The per-step evidence's view of a scenario's terrain: its walking-surface height, and, when
    that height is the planner's (which leaves obstacles out), the boxes standing above it blocked."""
    height = np.vectorize(lambda x, y: terrain.height_at(float(x), float(y)), otypes=[float])
    if terrain.height_function is None:
        return TerrainGeometry(height_at=height)
    # Obstacles: boxes whose top stands clearly above the planner's surface at their centre.
    raised = [box for box in terrain.boxes if box.yaw_rad == 0.0 and box.pitch_rad == 0.0
              and box.top_z_m > terrain.height_at(box.centre_in_world[0], box.centre_in_world[1]) + 0.05]

    def blocked(x, y):
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        hit = np.zeros(np.broadcast(x, y).shape, dtype=bool)
        for box in raised:
            (cx, cy, _), (hx, hy, _) = box.centre_in_world, box.half_extents_m
            hit |= (np.abs(x - cx) <= hx) & (np.abs(y - cy) <= hy)
        return hit

    return TerrainGeometry(height_at=height, blocked=blocked if raised else None)


def run_scenario(scenario: Scenario, gui: bool = False, extra_time_s: float = 0.6,
                 on_tick: Callable[[object, object], None] | None = None,
                 config: ControllerConfig | None = None, evidence: bool = True,
                 actuation_delay_ticks: int = ACTUATION_DELAY_TICKS) -> WalkResult:
    """Run ``scenario`` closed loop until the plan ends (+ ``extra_time_s``) or a fall.

    ``evidence``: record a StepReport per touchdown and the closest leg–terrain distance (the
    leg query costs PyBullet time, sim_bridge.leg_clearance). ``actuation_delay_ticks``: ticks
    from the state a command answers to the tick that applies it, as sim_node's parameter."""
    robot = load_robot_model()
    if config is None:
        config = scenario.config if scenario.config is not None else ControllerConfig()
    # The controller compensates the delay the loop applies (qp_controller/delay_compensation.py).
    config = replace(config, actuation_delay_ticks=actuation_delay_ticks)
    controller = WalkingController(robot, config)
    backend = PyBulletBackend(scenario.terrain, gui=gui)
    plan = scenario.plan
    wall_start = time.perf_counter()
    com_errors, solve_ms, tick_ms = [], [], []
    fell, detail = False, ""
    steps = StepEvidence(terrain_geometry(scenario.terrain)) if evidence else None
    reports: list[StepReport] = []
    legs = None
    leg_query_s = 0.0
    last_landed = None
    delay_line = ActuationDelayLine(actuation_delay_ticks)
    with backend:
        observation = backend.reset(standing_posture(robot, plan))
        controller.reset(plan, observation)
        legs = LegClearanceMonitor(backend) if evidence else None
        end_s = plan.end_time_s + extra_time_s + controller.config.stop_ticks * backend.time_step_s
        safe_ticks = 0
        while observation.time_s < end_s:
            torques, diagnostics = controller.compute(observation)
            if steps is not None:
                for record in controller.touchdown_records_since(len(reports)):
                    leg = legs.window_minimum()
                    reports.append(replace(steps.on_touchdown(record), leg_terrain_distance_m=distance_or_nan(leg)))
                    last_landed = record.foot
                swing = swing_foot_of_phase(diagnostics.phase, last_landed)
                if swing is not None:
                    steps.add_swing_sample(observation.time_s, swing,
                                           observation.foot_contacts[swing].position_in_world)
            if diagnostics.solver_status != "not_run":
                solve_ms.append(diagnostics.qp_solve_time_s * 1e3)
                tick_ms.append(diagnostics.tick_compute_time_s * 1e3)
                com_errors.append(np.linalg.norm(diagnostics.com_position_error))
            safe_ticks += int(diagnostics.safe_command_active and diagnostics.phase != "stop")
            observation = backend.step(delay_line.apply(torques))
            if legs is not None:
                query_start = time.perf_counter()
                legs.update(observation.time_s)
                leg_query_s += time.perf_counter() - query_start
            if on_tick is not None:
                on_tick(observation, diagnostics)
            verdict = detect_fall(observation)
            if verdict.fell:
                fell, detail = True, f"t={observation.time_s:.3f} s: {verdict.detail}"
                controller.mark_fallen()
                break
    planned = [f.position_in_world for f in plan.footsteps[2:]]
    landed = controller.touchdown_positions_in_world
    foot_errors = [float(np.linalg.norm(a - b)) for a, b in zip(landed, planned)]
    return WalkResult(
        scenario=scenario.name,
        steps_planned=plan.step_count,
        steps_completed=controller.steps_completed,
        balance_steps=controller.balance_steps_taken,
        fell=fell,
        fall_detail=detail,
        com_rms_m=float(np.sqrt(np.mean(np.square(com_errors)))) if com_errors else float("nan"),
        foot_error_m=float(np.mean(foot_errors)) if foot_errors else float("nan"),
        foot_error_max_m=float(np.max(foot_errors)) if foot_errors else float("nan"),
        qp_p50_ms=float(np.percentile(solve_ms, 50)) if solve_ms else float("nan"),
        qp_p99_ms=float(np.percentile(solve_ms, 99)) if solve_ms else float("nan"),
        tick_p50_ms=float(np.percentile(tick_ms, 50)) if tick_ms else float("nan"),
        tick_p99_ms=float(np.percentile(tick_ms, 99)) if tick_ms else float("nan"),
        safe_command_ticks=safe_ticks,
        sim_time_s=observation.time_s,
        wall_time_s=time.perf_counter() - wall_start,
        min_leg_terrain_distance_m=distance_or_nan(legs.overall_minimum if legs is not None else None),
        min_leg_terrain_link=legs.overall_minimum.link if legs is not None and legs.overall_minimum else "",
        leg_queries=legs.queries if legs is not None else 0,
        leg_query_mean_us=leg_query_s / legs.ticks * 1e6 if legs is not None and legs.ticks else float("nan"),
        steps=reports,
    )


def parse_scenario_name(name: str) -> str | tuple[str, str]:
    """``name`` if it is one of SCENARIOS, else its (environment, task) pair for ``ENV:TASK``.

    Raises:
        argparse.ArgumentTypeError: neither, or an environment or task the config does not have.
    """
    if name in SCENARIOS:
        return name
    environment, _, task = name.partition(":")
    if not task:
        raise argparse.ArgumentTypeError(
            f"{name!r}: expected one of {', '.join(SCENARIOS)} or ENV:TASK such as env3:phi1")
    environments = sorted(p.stem for p in (config_directory() / "environments").glob("*.yaml"))
    if environment not in environments:
        raise argparse.ArgumentTypeError(
            f"{name!r}: environment {environment!r} is not in config/environments "
            f"({', '.join(environments)}); fix: use one of them")
    tasks = load_tasks()
    if task not in tasks:
        raise argparse.ArgumentTypeError(
            f"{name!r}: task {task!r} is not in config/tasks.yaml ({', '.join(tasks)}); fix: use one of them")
    return environment, task


def build_scenario(name: str) -> Scenario:
    """The Scenario called ``name`` (one of SCENARIOS, or ENV:TASK: parse_scenario_name)."""
    parsed = parse_scenario_name(name)
    if isinstance(parsed, tuple):
        from ltl_locomotion.walk_env1 import task_scenario  # noqa: PLC0415 (start-up: the planner and scipy take ~2 s)

        return task_scenario(*parsed)
    if name == "flat10":
        return flat_scenario()
    if name == "stairs4":
        return stairs_scenario()
    if name == "turns30":
        return turns_scenario()
    from ltl_locomotion.walk_env1 import env1_scenario  # noqa: PLC0415 (start-up: the planner and scipy take ~2 s)

    return env1_scenario()


def _mm(value: float) -> str:
    if np.isnan(value):
        return "-"
    return "inf" if np.isinf(value) else f"{value * 1e3:.0f}"


def format_step_table(reports: list[StepReport]) -> str:
    """One line per step: index, foot, foothold error, edge distances, swing clearance, DCM error,
    leg–terrain distance (millimetres; '-' where not measured or no leg within 0.1 m; a swing
    clearance 'inf' where no terrain above the lower level came near the swing)."""
    lines = ["step foot  t[s]   err_xy err_z edge_land edge_stance swing_clr dcm_err leg_terrain  [mm]"]
    for r in reports:
        lines.append(
            f"{r.touchdown_index:4d} {r.foot[0].upper()}{'' if r.planned_step else '*'}{' ' if r.planned_step else ''}"
            f"  {r.time_s:6.2f} {_mm(r.foothold_error_horizontal_m):>6} {_mm(r.foothold_error_vertical_m):>5} "
            f"{_mm(r.landed_edge_distance_m):>9} {_mm(r.stance_edge_distance_m):>11} {_mm(r.swing_min_clearance_m):>9} "
            f"{_mm(r.dcm_error_m):>7} {_mm(r.leg_terrain_distance_m):>11}"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``ltl_walk``; returns 0 when the robot did not fall."""
    parser = argparse.ArgumentParser(prog="ltl_walk", description=__doc__.splitlines()[0])
    parser.add_argument("scenario", type=lambda text: (parse_scenario_name(text), text)[1],
                        help=f"one of {', '.join(SCENARIOS)}, or ENV:TASK such as env3:phi1")
    parser.add_argument("--json", action="store_true", help="print a JSON summary as the last line")
    parser.add_argument("--gui", action="store_true", help="open the PyBullet viewer")
    parser.add_argument("--actuation-delay-ticks", type=int, choices=(0, 1), default=ACTUATION_DELAY_TICKS,
                        help=f"ticks from a state to the tick that applies its command (default "
                             f"{ACTUATION_DELAY_TICKS}, as sim_node)")
    args = parser.parse_args(argv)
    result = run_scenario(build_scenario(args.scenario), gui=args.gui,
                          actuation_delay_ticks=args.actuation_delay_ticks)
    for key, value in asdict(result).items():
        if key != "steps":
            print(f"{key}: {value}")
    print(format_step_table(result.steps))
    if args.json:
        print(json.dumps(result.as_json()))
    return 1 if result.fell else 0


if __name__ == "__main__":
    sys.exit(main())
