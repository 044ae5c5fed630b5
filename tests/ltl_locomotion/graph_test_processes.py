"""Helpers shared by the node-graph tests: real processes on a private ROS domain, log scraping."""

import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[2]
TEST_WORLD = "test_small"


def private_domain_id(offset: int) -> int:
    """A ROS_DOMAIN_ID for one test, so parallel test runs do not hear each other (0..232 are valid)."""
    return (os.getpid() + 7 * offset) % 200 + 20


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
                    raise AssertionError(f"no line matching {pattern!r} within {timeout_s} s; output:\n" + "\n".join(self.lines))
                self._condition.wait(min(remaining, 0.2))

    def wait(self, timeout_s: float) -> int:
        """Exit code, waiting up to ``timeout_s``."""
        code = self.process.wait(timeout=timeout_s)
        self._reader.join(timeout=2.0)
        return code

    def kill_tree(self) -> None:
        """SIGKILL the process group (clean-up after a failed test)."""
        if self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.process.wait()


def launcher(args: list, domain_id: int) -> LoggedProcess:
    """Start ``ltl_launch`` with ``args`` on ``domain_id``."""
    return LoggedProcess([sys.executable, "-m", "ltl_locomotion.launch", *args], ros_environment(domain_id))


def send_task(formula: str, domain_id: int, timeout_s: float = 30.0) -> subprocess.CompletedProcess:
    """Run ``ltl_send_task`` to completion."""
    return subprocess.run(
        [sys.executable, "-m", "ltl_locomotion.send_task", formula, "--timeout", str(timeout_s)],
        env=ros_environment(domain_id), cwd=REPOSITORY, capture_output=True, text=True, timeout=timeout_s + 30,
    )
