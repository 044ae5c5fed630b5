"""Start node processes, relay their output with ``[name]`` prefixes, notice deaths, stop them in order.

The process side of ``ltl_launch``, kept free of ROS so it can be tested on its own. Mirrors the
behaviour of ``ros2 launch``: coloured ``[name-N]`` line prefixes, a required process that dies
brings the whole graph down, and shutdown escalates SIGINT -> SIGTERM -> SIGKILL. On Linux every
child asks, before it executes its program, for SIGTERM when the launcher dies, so that even a
SIGKILLed launcher leaves no node behind, also one that was still importing.
"""

import ctypes
import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field

# ANSI colours cycled over processes, as ros2 launch does, so interleaved logs stay readable.
_COLOURS = ("\033[32m", "\033[34m", "\033[35m", "\033[36m", "\033[33m", "\033[91m", "\033[94m")
_RESET = "\033[0m"
_PR_SET_PDEATHSIG = 1
try:
    # Resolved here, not in the child: between fork and exec the child may only call what needs no
    # lock another thread of ours could hold (the relay threads run while later nodes start).
    _PRCTL = ctypes.CDLL(None, use_errno=True).prctl
except (OSError, AttributeError):
    _PRCTL = None  # not Linux: the launcher's own shutdown path still stops its nodes


def _terminate_with_launcher() -> None:
    """Between fork and exec: SIGTERM when the launcher dies. The request survives exec (and the ROS
    wheels' re-exec) and covers the node's imports, before its own stop handlers exist
    (ltl_locomotion.stop_signals, which also handles a launcher that died before this)."""
    _PRCTL(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)


@dataclass(frozen=True)
class ProcessSpec:
    """One process of the graph.

    Attributes:
        name: node name, used in log prefixes and failure messages.
        argv: command line.
        required: when True, its death stops the whole graph.
        stop_last: stopped after every other process (the recorder, so it sees the others' last messages).
        environment: process environment (None inherits ours).
    """

    name: str
    argv: tuple
    required: bool = True
    stop_last: bool = False
    environment: dict | None = None


@dataclass(frozen=True)
class ProcessExit:
    """A process that ended: its name and exit code (negative: killed by that signal)."""

    name: str
    exit_code: int

    def describe(self) -> str:
        """Human-readable exit, naming the signal where there is one."""
        if self.exit_code < 0:
            try:
                signal_name = signal.Signals(-self.exit_code).name
            except ValueError:
                signal_name = f"signal {-self.exit_code}"
            return f"{self.name} died with exit code {self.exit_code} ({signal_name})"
        return f"{self.name} exited with exit code {self.exit_code}"


@dataclass
class _Running:
    spec: ProcessSpec
    index: int
    process: subprocess.Popen
    relay: threading.Thread
    reported: bool = False


@dataclass
class Supervisor:
    """Owns the child processes of one graph.

    Attributes:
        specs: processes to start, in start order.
        use_colour: colour the prefixes (default: when our stdout is a terminal).
        output: where relayed lines go.
    """

    specs: list
    use_colour: bool = field(default_factory=lambda: sys.stdout.isatty())
    output: object = field(default_factory=lambda: sys.stdout)
    _running: list = field(default_factory=list)
    _output_lock: threading.Lock = field(default_factory=threading.Lock)

    def start(self) -> None:
        """Start every process in its own session, so a terminal Ctrl-C reaches only us and we stop them in order."""
        for index, spec in enumerate(self.specs, start=1):
            process = subprocess.Popen(
                list(spec.argv),
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                env=spec.environment,
                start_new_session=True,
                bufsize=0,
                preexec_fn=_terminate_with_launcher if _PRCTL is not None else None,
            )
            self.log(f"[INFO] [launch]: process started with pid [{process.pid}]: {spec.name}")
            relay = threading.Thread(
                target=self._relay, args=(spec, index, process), name=f"relay-{spec.name}", daemon=True
            )
            relay.start()
            self._running.append(_Running(spec=spec, index=index, process=process, relay=relay))

    def log(self, line: str) -> None:
        """Write one launcher line."""
        with self._output_lock:
            self.output.write(line + "\n")
            self.output.flush()

    def _relay(self, spec: ProcessSpec, index: int, process: subprocess.Popen) -> None:
        prefix = f"[{spec.name}-{index}]"
        if self.use_colour:
            prefix = f"{_COLOURS[(index - 1) % len(_COLOURS)]}{prefix}{_RESET}"
        for raw_line in iter(process.stdout.readline, b""):
            text = raw_line.decode("utf-8", errors="replace").rstrip("\n")
            self.log(f"{prefix} {text}")
        process.stdout.close()

    def pids(self) -> dict:
        """Return {name: pid} of the started processes."""
        return {running.spec.name: running.process.pid for running in self._running}

    def poll_exits(self) -> list:
        """Return the processes that ended since the last call, as ProcessExit, logging each once."""
        exits = []
        for running in self._running:
            if running.reported:
                continue
            code = running.process.poll()
            if code is None:
                continue
            running.reported = True
            exit_record = ProcessExit(running.spec.name, code)
            level = "ERROR" if code != 0 else "INFO"
            self.log(
                f"[{level}] [launch]: process has finished [pid {running.process.pid}, "
                f"exit code {code}]: {exit_record.describe()}"
            )
            exits.append(exit_record)
        return exits

    def first_required_death(self, exits: list) -> ProcessExit | None:
        """Return the first exit in ``exits`` of a required process, or None."""
        required = {spec.name for spec in self.specs if spec.required}
        for exit_record in exits:
            if exit_record.name in required:
                return exit_record
        return None

    def stop(self, sigint_timeout_s: float = 5.0, sigterm_timeout_s: float = 3.0,
             last_sigint_timeout_s: float = 60.0) -> None:
        """Stop every process: SIGINT, wait, SIGTERM, wait, SIGKILL; the stop_last ones after the rest.

        The stop_last ones (the recorder) hold data only they can still write: they get
        ``last_sigint_timeout_s`` to drain and finish the bag, since a SIGTERM/SIGKILL while a busy
        machine slows the drain would cut the bag's tail. A healthy recorder finishes in well
        under a second, so the longer grace costs nothing unless it is needed.
        """
        first = [running for running in self._running if not running.spec.stop_last]
        last = [running for running in self._running if running.spec.stop_last]
        self._stop_group(first, sigint_timeout_s, sigterm_timeout_s)
        self._stop_group(last, max(sigint_timeout_s, last_sigint_timeout_s), sigterm_timeout_s)
        for running in self._running:
            running.relay.join(timeout=1.0)
        self.poll_exits()

    def _stop_group(self, group: list, sigint_timeout_s: float, sigterm_timeout_s: float) -> None:
        for stop_signal, timeout_s in (
            (signal.SIGINT, sigint_timeout_s),
            (signal.SIGTERM, sigterm_timeout_s),
            (signal.SIGKILL, 2.0),
        ):
            alive = [running for running in group if running.process.poll() is None]
            if not alive:
                return
            for running in alive:
                if stop_signal == signal.SIGINT:
                    # A stopped (SIGSTOP, debugger) process can only act on SIGINT once continued.
                    try:
                        os.killpg(running.process.pid, signal.SIGCONT)
                    except ProcessLookupError:
                        pass
                if stop_signal != signal.SIGINT:
                    self.log(f"[WARNING] [launch]: sending {stop_signal.name} to {running.spec.name}")
                try:
                    # Signal the whole session: a node's helper processes (planning worker) stop with it.
                    os.killpg(running.process.pid, stop_signal)
                except ProcessLookupError:
                    pass
            deadline = time.monotonic() + timeout_s
            for running in alive:
                remaining_s = max(0.0, deadline - time.monotonic())
                try:
                    running.process.wait(timeout=remaining_s)
                except subprocess.TimeoutExpired:
                    pass
