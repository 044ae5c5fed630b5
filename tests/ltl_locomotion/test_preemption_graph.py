"""A task preempted mid-walk through the real graph (docs/preemption.md).

Real processes (ltl_launch: planner_node, sim_node on PyBullet DIRECT, controller_node, task_monitor,
recorder), real DDS on a private domain. Task 1 walks straight at red and on to yellow; after its
second touchdown the test sends task 2, which heads for the green strip on the left. The planner
plans task 2 from the controller's latched /controller/step_boundary, the controller switches at
that touchdown, and the robot walks the new plan. Everything checked is read back from the bag:
statuses, plans, controller diagnostics (1 kHz), the simulator's contact wrenches and the measured
joint states and base pose (feet by forward kinematics, independent of the controller's books).
"""

import re
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from ltl_locomotion.bag.reader import iter_messages
from ltl_locomotion_msgs.msg import StepBoundary
from qp_controller.gait.conversion import ConversionSettings, initial_stance_position
from qp_controller.model_terms import compute_model_terms, state_from_observation
from qp_controller.robot_model import load_robot_model
from sim_bridge.observation_messages import observation_from_state

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import TEST_WORLD, TaskClient, launcher, private_domain_id  # noqa: E402

TASK_1 = "F red & F G yellow & G !obs"
# A different target: the green strip to the left of task 1's straight line (a turning plan).
TASK_2 = "F obs"
# Task 2 is sent once the controller publishes this boundary as the next touchdown (after the one
# before it), so the planner starts from the current swing's target [-].
SEND_AT_BOUNDARY = 3
# Touchdowns walked after the switch before the run is stopped (the new plan's steps and some
# steps in place after it) [-].
STEPS_AFTER_SWITCH = 8
# Hard bound on simulated time (sim_node max_ticks) [ms].
MAX_TICKS = 14000
# The conversion of task 1, received while standing (controller_node's and sim_node's gait) [-].
GAIT = "as_planned"
FINAL = ("succeeded", "infeasible", "rejected", "failed", "preempted")
SWITCH_LINE = (r"switched to the plan for '(?P<task>[^']*)' at touchdown (?P<index>\d+) \(t = (?P<time>[0-9.]+) s\)"
               r" after (?P<old_steps>\d+) steps of the old plan; its initial contacts are (?P<stance>[0-9.]+) m "
               r"\(stance foot\) and (?P<other>[0-9.]+) m \(other foot\) from the measured feet")


def _stamp_s(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


class _Boundaries:
    """Records /controller/step_boundary on the TaskClient's node."""

    def __init__(self, client: TaskClient):
        self.messages = []
        self._lock = threading.Lock()
        qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.subscription = client.node.create_subscription(StepBoundary, "/controller/step_boundary", self._on, qos)

    def _on(self, message) -> None:
        with self._lock:
            self.messages.append(message)

    def wait_for_index(self, index: int, timeout_s: float, process, next_touchdown: bool = False) -> None:
        """Wait for a boundary numbered ``index`` or later; with ``next_touchdown``, for boundary
        ``index`` published after the touchdown before it (the robot swinging to it).

        ``timeout_s`` bounds the wait for the next boundary message, not the whole walk: on a busy
        machine the lockstep walks slower, and only a graph that stopped publishing is a failure.
        """
        deadline = time.monotonic() + timeout_s
        seen = 0
        while time.monotonic() < deadline:
            with self._lock:
                if len(self.messages) > seen:
                    seen = len(self.messages)
                    deadline = time.monotonic() + timeout_s
                if not next_touchdown and any(m.touchdown_index >= index for m in self.messages):
                    return
                before = [m.touchdown_time_s for m in self.messages if m.touchdown_index == index - 1]
                if next_touchdown and before and any(
                        m.touchdown_index == index and _stamp_s(m.header) > before[-1] for m in self.messages):
                    return
            if process.process.poll() is not None:
                break
            time.sleep(0.02)
        raise AssertionError(f"no step boundary {index} within {timeout_s} s; output:\n{process.text()[-3000:]}")


@pytest.fixture(scope="module")
def preempted_run(tmp_path_factory):
    bag = tmp_path_factory.mktemp("preemption") / "run.mcap"
    domain_id = private_domain_id(90)
    # Task 1 is walked as planned (the gait this test's boundaries and switch were measured with);
    # the replacement is converted in the walk's gait too (qp_controller.gait.conversion).
    process = launcher(["--env", TEST_WORLD, "--record", str(bag), "--param", f"sim_node.max_ticks:={MAX_TICKS}",
                        "--param", f"sim_node.gait:={GAIT}", "--param", f"controller_node.gait:={GAIT}"],
                       domain_id)
    client = TaskClient(domain_id)
    try:
        boundaries = _Boundaries(client)
        client.wait_for_planner(timeout_s=60)
        client.send(TASK_1)
        client.wait_for_state(TASK_1, FINAL, timeout_s=30)
        boundaries.wait_for_index(SEND_AT_BOUNDARY, timeout_s=60, process=process, next_touchdown=True)
        client.send(TASK_2)
        client.wait_for_state(TASK_2, FINAL, timeout_s=30)
        switch = process.wait_for_line(SWITCH_LINE, timeout_s=180)
        # Boundary n + 2 is published once touchdown n + 1 is less than the lead ahead: touchdown n is done.
        boundaries.wait_for_index(int(switch.group("index")) + STEPS_AFTER_SWITCH + 2, timeout_s=60, process=process)
    finally:
        client.close()
        process.kill_tree()
    return process.text(), bag, switch


def _read(bag: Path) -> dict:
    topics = ["/planner/status", "/plan/footsteps", "/plan/com_trajectory", "/controller/step_boundary",
              "/controller/diagnostics", "/sim/diagnostics", "/sim/state"]
    by_topic = {topic: [] for topic in topics}
    for topic, _type, _log_time, message in iter_messages(str(bag), topics=topics):
        by_topic[topic].append(message)
    return by_topic


def _feet_at(messages: dict, stamp_s: float) -> dict:
    """Foot sphere centres [m] by forward kinematics of the measured joints and base at ``stamp_s``."""

    def at(topic):
        found = [m for m in messages[topic] if abs(_stamp_s(m.header) - stamp_s) < 5e-4]
        if not found:
            stamps = [_stamp_s(m.header) for m in messages[topic]]
            near = [s for s in stamps if abs(s - stamp_s) < 0.01]
            raise AssertionError(f"{topic} has no message at t = {stamp_s:.3f} s: {len(stamps)} messages in the bag, "
                                 f"from t = {min(stamps, default=0):.3f} to {max(stamps, default=0):.3f} s; within "
                                 f"10 ms: {near}")
        return found[0]

    observation = observation_from_state(at("/sim/state"))
    robot = load_robot_model()
    terms = compute_model_terms(robot, robot.model.createData(), state_from_observation(robot, observation))
    return {foot: np.asarray(p, dtype=float) for foot, p in terms.foot_positions_in_world.items()}


def _feet_of_plan_y(footstep_plan) -> list:
    """y [m] of the feet the conversion places for every footstep of ``footstep_plan``."""

    half_width_m = 0.5 * ConversionSettings().step_width_m
    return [f.position.y + (half_width_m if f.foot == 0 else -half_width_m) * np.cos(f.heading_rad)
            for f in footstep_plan.footsteps]


@pytest.mark.timeout(900)
def test_task_2_mid_walk_is_walked_from_the_next_step_boundary_without_a_fall(preempted_run):
    text, bag, switch_line = preempted_run
    messages = _read(bag)

    # ---- planner: each task planned once and succeeded; task 2 from a step boundary of the walk.
    statuses = [(m.task, m.state) for m in messages["/planner/status"]]
    assert statuses == [(TASK_1, "planning"), (TASK_1, "succeeded"), (TASK_2, "planning"), (TASK_2,
                                                                                            "succeeded")], statuses
    status_2 = [m for m in messages["/planner/status"] if m.task == TASK_2]
    assert "from step boundary" in status_2[0].detail and "from step boundary" in status_2[1].detail, status_2[1].detail
    plans = {m.task: m for m in messages["/plan/footsteps"]}
    assert set(plans) == {TASK_1, TASK_2}
    boundary_index = int(re.search(r"from step boundary (\d+) of the walk", status_2[1].detail).group(1))
    # The plan starts on the boundary's foot, at the boundary's foothold: of the version the planner
    # names (the controller republishes a boundary as the swing target moves). Which version that is
    # cannot be told from the stamps: the planner's clock and the boundaries come by different writers.
    foot, p0_position = initial_stance_position(plans[TASK_2])
    version_ms = round(1000 * float(re.search(r"version published at t = ([0-9.]+) s", status_2[0].detail).group(1)))
    versions = [m for m in messages["/controller/step_boundary"]
                if m.touchdown_index == boundary_index and round(1000 * _stamp_s(m.header)) == version_ms]
    assert len(versions) == 1, (version_ms, [(m.touchdown_index, _stamp_s(m.header))
                                             for m in messages["/controller/step_boundary"]])
    boundary = versions[0]
    assert foot == ("left_foot", "right_foot")[boundary.stance_foot]
    stance = np.array([boundary.stance_position.x, boundary.stance_position.y])
    assert np.linalg.norm(p0_position[:2] - stance) < 1e-6, (p0_position, stance)

    # ---- controller: switched at that touchdown, the tick after it (diagnostics at 1 kHz).
    assert int(switch_line.group("index")) == boundary_index
    assert switch_line.group("task") == TASK_2
    diagnostics = messages["/controller/diagnostics"]
    drops = [i for i in range(1, len(diagnostics)) if diagnostics[i].step_index < diagnostics[i - 1].step_index]
    assert len(drops) == 1, [(i, diagnostics[i].step_index) for i in drops]
    switch_tick = drops[0]
    touchdown = diagnostics[switch_tick - 1]
    before = diagnostics[switch_tick - 2]
    # The tick before the switch is a touchdown: the old plan's step index went up by one on it.
    assert touchdown.step_index == before.step_index + 1, (before.step_index, touchdown.step_index)
    assert diagnostics[switch_tick].step_index == 2
    touchdown_s = _stamp_s(touchdown.header)
    assert touchdown_s == pytest.approx(float(switch_line.group("time")), abs=1.5e-3)
    # The simulator saw the new stance foot land: in contact at the touchdown, in the air 50 ms before.
    wrenches = {m.header.stamp.sec * 1000 + m.header.stamp.nanosec // 1_000_000: getattr(m, f"{foot}_force_in_world").z
                for m in messages["/sim/state"]}
    touchdown_ms = round(touchdown_s * 1000)
    assert wrenches[touchdown_ms] > 1e-6 and wrenches[touchdown_ms - 50] <= 1e-6, (wrenches[touchdown_ms],
                                                                                   wrenches[touchdown_ms - 50])

    # ---- where the robot was: the new plan's initial footholds against the measured feet.
    feet = _feet_at(messages, touchdown_s)
    other_foot = "right_foot" if foot == "left_foot" else "left_foot"
    other = np.array([boundary.other_position.x, boundary.other_position.y])
    stance_error_m = float(np.linalg.norm(p0_position[:2] - feet[foot][:2]))
    other_error_m = float(np.linalg.norm(other - feet[other_foot][:2]))
    # Measured: 0.07 m (the swing target predicted right after the touchdown before) and 0.006 m.
    assert stance_error_m < 0.12 and other_error_m < 0.05, (stance_error_m, other_error_m)

    # ---- after the switch: the new plan's footholds, no fall, the steps counted.
    touchdown_ticks = [i for i in range(switch_tick + 1, len(diagnostics))
                       if diagnostics[i].step_index == diagnostics[i - 1].step_index + 1]
    fell = [m for m in messages["/sim/diagnostics"] if m.fell]
    assert not fell, fell[0].detail
    assert "robot fell" not in text
    assert len(touchdown_ticks) >= STEPS_AFTER_SWITCH, len(touchdown_ticks)
    # The feet follow the new plan, which turns left towards the strip, not the old straight line.
    landed = [_feet_at(messages, _stamp_s(diagnostics[i].header)) for i in touchdown_ticks]
    leftmost_m = max(float(f["left_foot"][1]) for f in landed)
    old_line_m = max(_feet_of_plan_y(plans[TASK_1]))
    # Measured: 2.77 m against 1.60 m on the old plan's line.
    assert leftmost_m > old_line_m + 0.5, (leftmost_m, old_line_m)

    # Latency on the simulation clock: task received (planning status) -> plan published -> switch.
    received_s, published_s = (_stamp_s(m.header) for m in status_2)
    print(f"\npreemption: task 2 received t = {received_s:.3f} s, plan published t = {published_s:.3f} s, "
          f"switch touchdown t = {touchdown_s:.3f} s (boundary {boundary_index}, expected t = "
          f"{boundary.touchdown_time_s:.3f} s); initial footholds vs measured feet: stance {stance_error_m:.3f} m, "
          f"other {other_error_m:.3f} m; controller's own: {switch_line.group('stance')} m, "
          f"{switch_line.group('other')} m; touchdowns after the switch {len(touchdown_ticks)}, leftmost foot "
          f"y = {leftmost_m:.2f} m (old plan <= {old_line_m:.2f} m), fell: {bool(fell)}")
    assert received_s <= published_s <= touchdown_s
