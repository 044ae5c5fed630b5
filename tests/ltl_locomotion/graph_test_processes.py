"""Helpers shared by the node-graph tests: real processes on a private ROS domain, log scraping."""

import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from ltl_locomotion.ros_domain import lease_free_domain
from ltl_locomotion_msgs.msg import PlannerStatus

REPOSITORY = Path(__file__).resolve().parents[2]
TEST_WORLD = "test_small"


# Leases held by this test process, one per graph (key: the caller's number); released at exit.
_LEASES = {}


def private_domain_id(key: int) -> int:
    """A ROS_DOMAIN_ID that no other graph on this machine uses while this test process lives.

    Leased (ltl_locomotion.ros_domain): another suite running beside this one, a user's `make run`
    (domain 0) or an `ltl_launch --domain-id N` never shares it, so /task, /plan/* and /clock
    cannot cross between them. The same key gives the same domain within one process.
    """
    if key not in _LEASES:
        _LEASES[key] = lease_free_domain(exclude=[lease.domain_id for lease in _LEASES.values()])
    return _LEASES[key].domain_id


def process_running(pid: int) -> bool:
    """Whether ``pid`` is alive (a zombie, dead but not yet reaped, counts as gone)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def ros_environment(domain_id: int) -> dict:
    """The test process environment with its own domain and unbuffered children."""
    environment = dict(os.environ)
    environment["ROS_DOMAIN_ID"] = str(domain_id)
    environment["PYTHONUNBUFFERED"] = "1"
    # Localhost only: no traffic leaves the machine, discovery is quick.
    environment["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    return environment


class LoggedProcess:
    """A child process whose merged output is collected line by line in a thread."""

    def __init__(self, argv: list, environment: dict):
        self.process = subprocess.Popen(
            argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=environment, cwd=REPOSITORY,
            start_new_session=True,
        )
        self.lines = []
        self._condition = threading.Condition()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for raw in iter(self.process.stdout.readline, b""):
            with self._condition:
                self.lines.append(raw.decode("utf-8", errors="replace").rstrip("\n"))
                self._condition.notify_all()
        with self._condition:
            self._condition.notify_all()

    def text(self) -> str:
        """Everything printed so far."""
        with self._condition:
            return "\n".join(self.lines)

    def wait_for_line(self, pattern: str, timeout_s: float) -> re.Match:
        """Wait until a line matches ``pattern``; raise AssertionError with the log on timeout."""
        regex = re.compile(pattern)
        deadline = time.monotonic() + timeout_s
        seen = 0
        with self._condition:
            while True:
                for line in self.lines[seen:]:
                    match = regex.search(line)
                    if match:
                        return match
                seen = len(self.lines)
                remaining = deadline - time.monotonic()
                if remaining <= 0 or (self.process.poll() is not None and not self._reader.is_alive()):
                    raise AssertionError(f"no line matching {pattern!r} within {timeout_s} s; output:\n"
                                         + "\n".join(self.lines))
                self._condition.wait(min(remaining, 0.2))

    def wait(self, timeout_s: float) -> int:
        """Exit code, waiting up to ``timeout_s``."""
        code = self.process.wait(timeout=timeout_s)
        self._reader.join(timeout=2.0)
        return code

    def kill_tree(self) -> None:
        """Stop the launcher with SIGINT (it stops its nodes), SIGKILL its group if it hangs.

        The wait covers the launcher's own escalation (5 s + 3 s for the nodes, then up to 60 s
        for the recorder to finish its bag): a SIGKILL before that would cut the bag's tail.
        """
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=90)
                return
            except subprocess.TimeoutExpired:
                pass
            try:
                os.killpg(self.process.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.process.wait()


def launcher(args: list, domain_id: int) -> LoggedProcess:
    """Start ``ltl_launch`` with ``args`` on ``domain_id``, which this test process leased: the
    launcher joins it on purpose, since the test's own clients are part of that graph."""
    return LoggedProcess([sys.executable, "-m", "ltl_locomotion.launch", *args, "--domain-id", str(domain_id),
                          "--allow-shared-domain"], ros_environment(domain_id))


def send_task(formula: str, domain_id: int, timeout_s: float = 30.0) -> subprocess.CompletedProcess:
    """Run ``ltl_send_task`` to completion."""
    return subprocess.run(
        [sys.executable, "-m", "ltl_locomotion.send_task", formula, "--timeout", str(timeout_s)],
        env=ros_environment(domain_id), cwd=REPOSITORY, capture_output=True, text=True, timeout=timeout_s + 30,
    )


class TaskClient:
    """In-process rclpy participant on ``domain_id``: publishes /task, records /planner/status."""

    def __init__(self, domain_id: int, status_depth: int = 100):
        self._String = String
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node("graph_test_client", context=self.context)
        self.statuses = []
        self._lock = threading.Lock()
        # Keep every status until the spin thread takes it (``status_depth`` is the writer's
        # transient-local depth this client asks to be given on joining).
        status_qos = QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=status_depth,
                                reliability=ReliabilityPolicy.RELIABLE,
                                durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.status_subscription = self.node.create_subscription(
            PlannerStatus, "/planner/status", self._on_status, status_qos
        )
        # KEEP_ALL on both ends of /task: with KEEP_LAST 10, a burst of 100 tasks/s on a busy
        # machine overwrote tasks the planner had not acknowledged yet (12 of 1,000 lost).
        self.publisher = self.node.create_publisher(
            String, "/task", QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=1,
                                        reliability=ReliabilityPolicy.RELIABLE))
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._executor.spin, daemon=True)
        self._thread.start()

    def _on_status(self, message) -> None:
        with self._lock:
            self.statuses.append((time.monotonic(), message))

    def wait_for_planner(self, timeout_s: float) -> None:
        """Wait until the planner's /task subscription and its /planner/status publisher have matched ours."""
        deadline = time.monotonic() + timeout_s
        while self.publisher.get_subscription_count() == 0 or self.status_subscription.get_publisher_count() == 0:
            if time.monotonic() > deadline:
                raise AssertionError(f"planner did not subscribe to /task within {timeout_s} s")
            time.sleep(0.05)
        # Our side sees the match first; until the planner's side has matched us too, a burst
        # larger than the writer's history (10) would lose its first tasks.
        time.sleep(0.5)

    def send(self, formula: str) -> float:
        """Publish a task; return the monotonic send time."""
        sent = time.monotonic()
        self.publisher.publish(self._String(data=formula))
        return sent

    def wait_for_state(self, task: str, states: tuple, timeout_s: float, after_s: float = 0.0):
        """(receive time, PlannerStatus) of the first status about ``task`` in ``states`` received after ``after_s``."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self._lock:
                for received, message in self.statuses:
                    if received >= after_s and message.task == task and message.state in states:
                        return received, message
            time.sleep(0.01)
        with self._lock:
            seen = [(m.task[:60], m.state, m.detail[:80]) for _, m in self.statuses]
        raise AssertionError(f"no {states} status for {task!r} within {timeout_s} s; saw {seen}")

    def close(self) -> None:
        """Stop spinning and shut the context down."""

        self._executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
