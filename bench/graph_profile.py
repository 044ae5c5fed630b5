"""Where a lockstep tick's wall time goes, across every process of the recorded graph.

    python -m bench.graph_profile [--env env1] [--task phi1] [--sim-seconds 8] [--json]

Runs the real graph (``ltl_launch --record --until-done``, the product's path) for a few simulated
seconds of walking and measures, for the ticks of the walking window:

* the critical path of one tick from the DDS source timestamps the recorder stores with every
  message: sim publishing (first to last of the state messages sim_node publishes on every tick:
  /sim/state alone today, six standard ones in bags of before 2026-12-17 10:00, which it reads
  too), sim -> controller (last
  state message published to the controller's command published, less the controller's own tick
  time from /controller/diagnostics: DDS latency + wake-up + take), the controller's tick, and
  controller -> sim (command published to the next tick's first state message: DDS latency +
  take + physics step);
* per process (sim_node, controller_node, recorder, task_monitor, planner_node, launcher): CPU
  time per tick (user/system, from /proc/PID/stat of all its threads) and context switches per
  tick (voluntary: it blocked; involuntary: it was preempted, i.e. CPU contention);
* the machine: CPU busy of all cores over the window (/proc/stat) and the load average.

Linux only (/proc). No node is changed or instrumented for it; the numbers hold for the code as it
ships. docs/graph.md quotes its output.
"""

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from ltl_locomotion.bag.reader import iter_raw_messages
from ltl_locomotion.ros_domain import lease_free_domain
from ltl_locomotion.walk_bench import launcher_command
from ltl_locomotion_msgs.msg import ControllerDiagnostics, SimState
from ltl_planner.tasks import load_tasks

# The messages sim_node may publish for a tick (those of a bag it publishes on every tick are the
# tick's state messages), with their types, and the controller's answer.
SIM_STATE_TYPES = {"/sim/state": SimState, "/clock": Clock, "/joint_states": JointState, "/sim/odom": Odometry,
                   "/sim/com": PointStamped, "/sim/contacts/left_foot": WrenchStamped,
                   "/sim/contacts/right_foot": WrenchStamped}
# A topic is published on every tick when it has a message for this share of the commanded ticks.
EVERY_TICK_SHARE = 0.9
COMMAND_TOPIC = "/controller/effort"
CONTROLLER_DIAGNOSTICS_TOPIC = "/controller/diagnostics"
CLOCK_TICKS_PER_S = os.sysconf("SC_CLK_TCK")
TICK_NS = 1_000_000
# Process roles by a word of their command line, first match wins.
ROLES = (("sim_node", "sim_node"), ("controller_node", "controller_node"), ("bag.record", "recorder"),
         ("task_monitor", "task_monitor"), ("planner_node", "planner_node"), ("ltl_launch", "launcher"))


@dataclass(frozen=True)
class ProcessCounters:
    """Cumulative counters of one process (all its threads) at one instant.

    Attributes:
        wall_s: time.time() of the reading [s since epoch].
        user_s / system_s: CPU time in user / kernel mode [s].
        voluntary / involuntary: context switches [-] (blocked / preempted).
    """

    wall_s: float
    user_s: float
    system_s: float
    voluntary: int
    involuntary: int


def read_process_counters(pid: int) -> ProcessCounters | None:
    """The counters of ``pid`` now, or None when it has exited."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as handle:
            # The command name (field 2) may hold spaces: split after its closing parenthesis.
            fields = handle.read().rsplit(")", 1)[1].split()
        voluntary = involuntary = 0
        for task in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{task}/status", encoding="ascii") as handle:
                for line in handle:
                    if line.startswith("voluntary_ctxt_switches:"):
                        voluntary += int(line.split()[1])
                    elif line.startswith("nonvoluntary_ctxt_switches:"):
                        involuntary += int(line.split()[1])
    except (FileNotFoundError, ProcessLookupError):
        return None
    # Fields 14 and 15 of stat (utime, stime) are 11 and 12 after the name.
    return ProcessCounters(time.time(), int(fields[11]) / CLOCK_TICKS_PER_S, int(fields[12]) / CLOCK_TICKS_PER_S,
                           voluntary, involuntary)


def descendants(pid: int) -> list[int]:
    """Every live descendant of ``pid`` (children of all its threads, recursively)."""
    found, frontier = [], [pid]
    while frontier:
        parent = frontier.pop()
        try:
            tasks = os.listdir(f"/proc/{parent}/task")
        except FileNotFoundError:
            continue
        for task in tasks:
            try:
                with open(f"/proc/{parent}/task/{task}/children", encoding="ascii") as handle:
                    children = [int(child) for child in handle.read().split()]
            except FileNotFoundError:
                continue
            found += children
            frontier += children
    return found


def role_of(pid: int) -> str | None:
    """The graph role of ``pid`` from its command line, or None for helpers (shells, compilers)."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as handle:
            command_line = handle.read().replace(b"\0", b" ").decode(errors="replace")
    except FileNotFoundError:
        return None
    for word, role in ROLES:
        if word in command_line:
            return role
    return None


def machine_busy_s() -> tuple[float, float]:
    """(busy, total) CPU seconds of all cores since boot, from /proc/stat."""
    with open("/proc/stat", encoding="ascii") as handle:
        values = [int(value) for value in handle.readline().split()[1:]]
    idle = values[3] + values[4]  # idle + iowait
    return (sum(values) - idle) / CLOCK_TICKS_PER_S, sum(values) / CLOCK_TICKS_PER_S


@dataclass
class Sampler:
    """Samples the counters of the launcher's process tree every ``period_s`` on a thread."""

    root_pid: int
    period_s: float = 0.25
    samples: dict = field(default_factory=dict)  # role -> [ProcessCounters]
    machine: list = field(default_factory=list)  # [(wall_s, busy_s, total_s)]
    _stop: threading.Event = field(default_factory=threading.Event)

    def run(self) -> None:
        """Sample until stop() (the thread's target)."""
        while not self._stop.is_set():
            roles = {self.root_pid: "launcher"}
            roles.update({pid: role_of(pid) for pid in descendants(self.root_pid)})
            for pid, role in roles.items():
                counters = read_process_counters(pid) if role else None
                if counters is not None:
                    self.samples.setdefault(role, []).append(counters)
            self.machine.append((time.time(), *machine_busy_s()))
            self._stop.wait(self.period_s)

    def stop(self) -> None:
        """Ask run() to return."""
        self._stop.set()


def counters_between(samples: list, start_wall_s: float, end_wall_s: float):
    """The first and last sample inside [start, end], or None when fewer than two fall in it."""
    inside = [sample for sample in samples if start_wall_s <= sample.wall_s <= end_wall_s]
    return (inside[0], inside[-1]) if len(inside) >= 2 else None


@dataclass
class TickPath:
    """Medians over the window's ticks of the lockstep's critical path [ms].

    Attributes:
        wall_per_tick_ms: first state message of tick k to that of tick k + 1.
        sim_publish_ms: first to last of the state messages of a tick (``state_topics``).
        sim_to_controller_ms: last state message to the command, less the controller's tick time.
        controller_tick_ms: the controller's tick (ControllerDiagnostics.tick_compute_time_s).
        qp_solve_ms: its QP solve (ControllerDiagnostics.qp_solve_time_s).
        controller_to_sim_ms: the command to the next tick's first state message.
        dds_to_recorder_ms: per topic, source timestamp to the recorder's receive time.
        mean_parts_ms: the means of sim_publish, sim_to_controller, controller_tick and
            controller_to_sim, which add up to wall_per_tick_mean_ms (the path has no gap).
        ticks: answered ticks in the window with a controller diagnostics message (every
            ``diagnostics_stride``-th tick), the sample the medians are taken over.
        simulated_ticks: ticks simulated from the window's first to its last, what the per-tick
            CPU figures divide by (``ticks`` when diagnostics come every tick).
        state_topics: the topics sim_node published on every tick.
        start_wall_s / end_wall_s: wall time of the window's first and last tick [s since epoch].
    """

    wall_per_tick_ms: float
    wall_per_tick_mean_ms: float
    sim_publish_ms: float
    sim_to_controller_ms: float
    controller_tick_ms: float
    qp_solve_ms: float
    controller_to_sim_ms: float
    dds_to_recorder_ms: dict
    mean_parts_ms: dict
    ticks: int
    simulated_ticks: int
    start_wall_s: float
    end_wall_s: float
    state_topics: tuple = ()


def _stamp_tick(message, topic: str) -> int:
    stamp = message.clock if topic == "/clock" else message.header.stamp
    return (stamp.sec * 1_000_000_000 + stamp.nanosec) // TICK_NS


def tick_path(bag: str, skip_s: float = 1.0) -> TickPath:
    """The critical path of the bag's ticks that have a command, after ``skip_s`` of walking.

    Raises:
        ValueError: the bag holds too few answered ticks (the robot never walked).
    """
    types = {**SIM_STATE_TYPES, COMMAND_TOPIC: JointState, CONTROLLER_DIAGNOSTICS_TOPIC: ControllerDiagnostics}
    published: dict = {topic: {} for topic in types}
    received: dict = {topic: {} for topic in types}
    compute: dict = {}
    for raw in iter_raw_messages(bag, list(types)):
        message = deserialize_message(raw.data, types[raw.topic])
        tick = _stamp_tick(message, raw.topic)
        published[raw.topic][tick] = raw.publish_time_ns
        received[raw.topic][tick] = raw.log_time_ns
        if raw.topic == CONTROLLER_DIAGNOSTICS_TOPIC:
            compute[tick] = (message.tick_compute_time_s * 1e3, message.qp_solve_time_s * 1e3)
    commanded = len(published[COMMAND_TOPIC])
    state_topics = tuple(topic for topic in SIM_STATE_TYPES
                         if commanded and len(published[topic]) >= EVERY_TICK_SHARE * commanded)
    if not state_topics:
        raise ValueError(f"bag {bag}: no state topic has a message for every commanded tick; fix: record the graph "
                         f"with its state topics ({', '.join(SIM_STATE_TYPES)})")
    answered = sorted(tick for tick in published[COMMAND_TOPIC]
                      if tick in compute
                      and all(tick in published[topic] and tick + 1 in published[topic] for topic in state_topics))
    if len(answered) < 100:
        raise ValueError(f"bag {bag}: only {len(answered)} ticks with a command; fix: walk longer (--sim-seconds)")
    first = answered[0] + int(skip_s * 1e9 / TICK_NS)
    window = [tick for tick in answered if tick >= first] or answered

    def first_state(tick):
        return min(published[topic][tick] for topic in state_topics)

    def last_state(tick):
        return max(published[topic][tick] for topic in state_topics)

    wall = [(first_state(t + 1) - first_state(t)) / 1e6 for t in window]
    parts = {
        "sim_publish": [(last_state(t) - first_state(t)) / 1e6 for t in window],
        "sim_to_controller": [(published[COMMAND_TOPIC][t] - last_state(t)) / 1e6 - compute[t][0] for t in window],
        "controller_tick": [compute[t][0] for t in window],
        "controller_to_sim": [(first_state(t + 1) - published[COMMAND_TOPIC][t]) / 1e6 for t in window],
    }
    return TickPath(
        wall_per_tick_ms=statistics.median(wall),
        wall_per_tick_mean_ms=statistics.fmean(wall),
        sim_publish_ms=statistics.median(parts["sim_publish"]),
        sim_to_controller_ms=statistics.median(parts["sim_to_controller"]),
        controller_tick_ms=statistics.median(parts["controller_tick"]),
        qp_solve_ms=statistics.median(compute[t][1] for t in window),
        controller_to_sim_ms=statistics.median(parts["controller_to_sim"]),
        dds_to_recorder_ms={topic: statistics.median((received[topic][t] - published[topic][t]) / 1e6
                                                     for t in window if t in received[topic])
                            for topic in (*state_topics, COMMAND_TOPIC)},
        mean_parts_ms={name: statistics.fmean(values) for name, values in parts.items()},
        ticks=len(window),
        simulated_ticks=max(window[-1] - window[0], 1),
        start_wall_s=first_state(window[0]) / 1e9,
        end_wall_s=first_state(window[-1]) / 1e9,
        state_topics=state_topics,
    )


@dataclass(frozen=True)
class ProcessCost:
    """One process over the window, per tick: CPU [ms] and context switches [-]."""

    role: str
    user_ms: float
    system_ms: float
    voluntary: float
    involuntary: float

    @property
    def cpu_ms(self) -> float:
        """User + system CPU per tick [ms]."""
        return self.user_ms + self.system_ms


def process_costs(sampler: Sampler, path: TickPath) -> list[ProcessCost]:
    """Per-tick cost of each sampled process over the window of ``path``."""
    costs = []
    for role, samples in sorted(sampler.samples.items()):
        pair = counters_between(samples, path.start_wall_s, path.end_wall_s)
        if pair is None:
            continue
        first, last = pair
        ticks = path.simulated_ticks * (last.wall_s - first.wall_s) / max(path.end_wall_s - path.start_wall_s, 1e-9)
        ticks = max(ticks, 1.0)
        costs.append(ProcessCost(role, (last.user_s - first.user_s) * 1e3 / ticks,
                                 (last.system_s - first.system_s) * 1e3 / ticks,
                                 (last.voluntary - first.voluntary) / ticks,
                                 (last.involuntary - first.involuntary) / ticks))
    return costs


def machine_share(sampler: Sampler, path: TickPath) -> float:
    """Busy fraction of all cores over the window [-] (1.0: every core busy)."""
    inside = [entry for entry in sampler.machine if path.start_wall_s <= entry[0] <= path.end_wall_s]
    if len(inside) < 2:
        return float("nan")
    busy = inside[-1][1] - inside[0][1]
    total = inside[-1][2] - inside[0][2]
    return busy / total if total > 0 else float("nan")


def format_report(path: TickPath, costs: list[ProcessCost], busy: float, load: str) -> str:
    """The printed breakdown."""
    lines = [
        f"window: {path.ticks} ticks; wall per tick {path.wall_per_tick_ms:.3f} ms median, "
        f"{path.wall_per_tick_mean_ms:.3f} mean -> real-time factor {1.0 / path.wall_per_tick_mean_ms:.2f}",
        "critical path of one tick (medians, ms):",
        f"  sim publishes {len(path.state_topics)} state message(s)     {path.sim_publish_ms:8.3f}   "
        f"({', '.join(path.state_topics)})",
        f"  sim -> controller (DDS, wake, take)  {path.sim_to_controller_ms:8.3f}",
        f"  controller tick                     {path.controller_tick_ms:8.3f}   (QP solve {path.qp_solve_ms:.3f})",
        f"  controller -> sim (DDS, take, step)  {path.controller_to_sim_ms:8.3f}",
        "  means: " + ", ".join(f"{name} {value:.3f}" for name, value in path.mean_parts_ms.items())
        + f" (sum {sum(path.mean_parts_ms.values()):.3f})",
        "DDS source -> recorder receive (medians, ms): "
        + ", ".join(f"{topic} {value:.3f}" for topic, value in path.dds_to_recorder_ms.items()),
        "per process, per tick: CPU user+system ms (user/system), context switches voluntary/involuntary:",
    ]
    for cost in sorted(costs, key=lambda item: -item.cpu_ms):
        lines.append(f"  {cost.role:16} {cost.cpu_ms:7.3f} ({cost.user_ms:.3f}/{cost.system_ms:.3f})   "
                     f"{cost.voluntary:6.2f} / {cost.involuntary:5.2f}")
    total = sum(cost.cpu_ms for cost in costs)
    cores = os.cpu_count() or 1
    lines.append(f"graph CPU per tick {total:.3f} ms over {path.wall_per_tick_mean_ms:.3f} ms of wall on {cores} cores "
                 f"({total / (cores * path.wall_per_tick_mean_ms):.0%} of the machine); machine busy {busy:.0%}; "
                 f"load {load}")
    return "\n".join(lines)


def parse_arguments(argv) -> argparse.Namespace:
    """Parse the command line."""
    parser = argparse.ArgumentParser(prog="python -m bench.graph_profile", description=__doc__.split("\n\n")[0])
    parser.add_argument("--env", default="env1", help="environment (default env1)")
    parser.add_argument("--task", default="phi1", help="task name of config/tasks.yaml (default phi1)")
    parser.add_argument("--formula", help="an LTL formula to send instead of --task's")
    parser.add_argument("--sim-seconds", type=float, default=8.0,
                        help="simulated seconds to run (ltl_launch --timeout; default 8)")
    parser.add_argument("--skip-seconds", type=float, default=1.0,
                        help="simulated seconds of walking left out at the start (default 1)")
    parser.add_argument("--launch-arg", action="append", default=[], help="extra ltl_launch argument, repeatable")
    parser.add_argument("--keep", metavar="DIR", help="keep the bag and the log in DIR")
    parser.add_argument("--json", action="store_true", help="print the numbers as one JSON object last")
    options = parser.parse_args(argv)
    if not options.sim_seconds > options.skip_seconds + 0.5:
        parser.error(f"--sim-seconds {options.sim_seconds:g}: must exceed --skip-seconds by 0.5 s at least")
    return options


def main(argv=None) -> int:
    """Run the graph once, print the breakdown; exit 1 when the bag holds no walking window."""
    options = parse_arguments(argv)
    tasks = load_tasks()
    if options.formula is None and options.task not in tasks:
        print(f"--task {options.task!r}: not in config/tasks.yaml ({', '.join(tasks)}); fix: use one of them "
              "or give --formula", file=sys.stderr)
        return 2
    formula = options.formula if options.formula is not None else tasks[options.task]
    out_dir = Path(options.keep) if options.keep else Path(tempfile.mkdtemp(prefix="graph_profile_"))
    out_dir.mkdir(parents=True, exist_ok=True)
    bag, log = out_dir / "profile.mcap", out_dir / "profile.log"
    bag.unlink(missing_ok=True)
    bin_dir = Path(sys.executable).parent
    command = launcher_command(bin_dir, options.env, formula, bag, options.sim_seconds,
                               options.launch_arg)
    lease = lease_free_domain()
    command += ["--domain-id", str(lease.domain_id), "--allow-shared-domain"]
    environment = dict(os.environ, ROS_DOMAIN_ID=str(lease.domain_id), OMP_NUM_THREADS="1")
    try:
        with open(log, "w", encoding="utf-8") as handle:
            process = subprocess.Popen(command, stdout=handle, stderr=subprocess.STDOUT, env=environment,
                                       start_new_session=True)
            sampler = Sampler(process.pid)
            thread = threading.Thread(target=sampler.run, daemon=True)
            thread.start()
            try:
                process.wait()
            except KeyboardInterrupt:
                process.send_signal(signal.SIGINT)
                process.wait()
            sampler.stop()
            thread.join()
    finally:
        lease.release()
    try:
        path = tick_path(str(bag), options.skip_seconds)
    except ValueError as error:
        print(f"{error}; launcher log: {log}", file=sys.stderr)
        return 1
    costs = process_costs(sampler, path)
    busy = machine_share(sampler, path)
    with open("/proc/loadavg", encoding="ascii") as handle:
        load = " ".join(handle.read().split()[:3])
    print(format_report(path, costs, busy, load))
    if options.keep:
        print(f"bag {bag}, log {log}")
    if options.json:
        print(json.dumps({"tick_path": asdict(path), "processes": [asdict(cost) for cost in costs],
                          "machine_busy": busy, "load": load}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
