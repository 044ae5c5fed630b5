"""Planning in a child process, so the planner node's executor never waits on A*.

Why a process and not a thread: the A* search is pure Python and would hold the GIL, starving the
node's executor; a process can be killed at once when a new task preempts the running one or the
timeout passes; and a hostile task that exhausts memory or the stack kills only the worker
(resident memory of the worker is capped by ``memory_limit_mb``), never the node.

Protocol: the parent writes pickled PlanningJob objects to the child's stdin; the child writes
pickled PlanOutcome objects to a private copy of its stdout (fd 1 is pointed at stderr so stray
prints of library code cannot corrupt the stream). One job at a time per process.

Run as ``python -m ltl_planner.planning_worker ENVIRONMENT_PATH SCENARIO HEURISTIC MEMORY_LIMIT_MB``.
"""

import os
import pickle
import signal
import struct
import subprocess
import sys
import threading
import time
from dataclasses import dataclass

from ltl_planner.plan_outcome import FAILED, PREEMPTED, PlanOutcome

_LENGTH = struct.Struct("<Q")


@dataclass(frozen=True)
class PlanningJob:
    """One task to plan.

    Attributes:
        job_id: increasing request number, echoed in the outcome.
        task: the LTL formula as received on /task.
    """

    job_id: int
    task: str


@dataclass(frozen=True)
class WorkerConfig:
    """What every job of a worker shares.

    Attributes:
        environment_path: environment YAML file.
        scenario: keyframe selection scenario name (paper Sec. VI, scn. 1/2).
        heuristic: A* heuristic name.
        memory_limit_mb: address-space cap of the worker process [MiB]; 0 for none.
    """

    environment_path: str
    scenario: str
    heuristic: str
    memory_limit_mb: int


def _write_frame(stream, payload: object) -> None:
    data = pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL)
    # Raw (unbuffered) writes may be partial on a pipe: loop until all is written.
    view = memoryview(_LENGTH.pack(len(data)) + data)
    while view:
        written = stream.write(view)
        view = view[written:]


def _read_exact(stream, size: int) -> bytes:
    # Unbuffered pipes return what is there (at most the pipe's 64 KiB): loop until complete.
    chunks = []
    remaining = size
    while remaining > 0:
        chunk = stream.read(remaining)
        if not chunk:
            raise EOFError(f"planning worker stream closed with {remaining} of {size} bytes missing")
        chunks.append(chunk)
        remaining -= len(chunk)
    return b"".join(chunks)


def _read_frame(stream) -> object:
    (length,) = _LENGTH.unpack(_read_exact(stream, _LENGTH.size))
    return pickle.loads(_read_exact(stream, length))


class PlanningProcess:
    """One worker process; ``submit`` a job, get its PlanOutcome through ``on_outcome``."""

    def __init__(self, config: WorkerConfig, on_outcome, on_exit):
        """Start the child. ``on_outcome(outcome)`` and ``on_exit(process, exit_code)`` run in a reader thread."""
        self.config = config
        self._on_outcome = on_outcome
        self._on_exit = on_exit
        self.current_job = None
        self.killed = False
        self._process = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "ltl_planner.planning_worker",
                config.environment_path,
                config.scenario,
                config.heuristic,
                str(config.memory_limit_mb),
            ],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=None,
            bufsize=0,
            # Own session: a Ctrl-C or launcher SIGINT to the node's group must not reach a worker
            # still importing; the node kills it, and it exits on EOF if the node dies.
            start_new_session=True,
        )
        self._reader = threading.Thread(target=self._read_outcomes, name="planning-worker-reader", daemon=True)
        self._reader.start()

    @property
    def pid(self) -> int:
        """Process id of the worker."""
        return self._process.pid

    def submit(self, job: PlanningJob) -> None:
        """Send a job; the process must be idle."""
        self.current_job = job
        _write_frame(self._process.stdin, job)

    def kill(self) -> None:
        """Stop the worker now (preemption, timeout, shutdown); the job in flight gets no outcome."""
        self.killed = True
        if self._process.poll() is None:
            self._process.kill()
        self._process.wait()

    def _read_outcomes(self) -> None:
        while True:
            try:
                outcome = _read_frame(self._process.stdout)
            except (EOFError, OSError, pickle.UnpicklingError):
                break
            self.current_job = None
            self._on_outcome(outcome)
        exit_code = self._process.wait()
        self._on_exit(self, exit_code)


class PlanningWorker:
    """Runs one job at a time in a PlanningProcess, with a warm standby so preemption costs no start-up."""

    def __init__(self, config: WorkerConfig, on_outcome):
        """``on_outcome(outcome)`` is called (from a reader thread) once per job: its result,
        ``preempted`` when a newer job replaced it, or ``failed`` when the worker died or timed out."""
        self._config = config
        self._on_outcome = on_outcome
        self._lock = threading.Lock()
        self._active = self._start_process()
        self._standby = self._start_process()
        self._deadline = None
        self._closed = False

    def _start_process(self) -> PlanningProcess:
        return PlanningProcess(self._config, self._deliver, self._process_exited)

    def _deliver(self, outcome: PlanOutcome) -> None:
        with self._lock:
            self._deadline = None
        self._on_outcome(outcome)

    def _process_exited(self, process: PlanningProcess, exit_code: int) -> None:
        job = process.current_job
        with self._lock:
            if process.killed or self._closed:
                return
            # The child died on its own (memory cap, crash): answer its job and replace it.
            if process is self._active:
                self._active = self._standby
                self._standby = self._start_process()
        if job is not None:
            self._on_outcome(
                PlanOutcome(
                    job.job_id,
                    job.task,
                    FAILED,
                    f"planning worker exited with code {exit_code} while planning (memory limit "
                    f"{self._config.memory_limit_mb} MiB or a crash); the planner takes the next task",
                )
            )

    def busy_job(self) -> PlanningJob | None:
        """The job in flight, or None."""
        with self._lock:
            return self._active.current_job

    def submit(self, job: PlanningJob, timeout_s: float) -> PlanningJob | None:
        """Plan ``job``, preempting the job in flight; return the preempted job, if any.

        The preempted job's outcome (state ``preempted``) is delivered before this returns.
        """
        preempted = self.preempt(job.task)
        with self._lock:
            self._deadline = time.monotonic() + timeout_s if timeout_s > 0.0 else None
            self._active.submit(job)
        return preempted

    def preempt(self, newer_task: str) -> PlanningJob | None:
        """Kill the job in flight, if any, answering it ``preempted``; return it."""
        with self._lock:
            preempted = self._active.current_job
            if preempted is not None:
                self._active.kill()
                self._active = self._standby
                self._standby = self._start_process()
                self._deadline = None
        if preempted is not None:
            self._on_outcome(
                PlanOutcome(preempted.job_id, preempted.task, PREEMPTED, f"preempted by the newer task {newer_task!r}")
            )
        return preempted

    def check_timeout(self) -> None:
        """Kill the job in flight once it has run past its timeout, answering it ``failed``."""
        with self._lock:
            job = self._active.current_job
            if job is None or self._deadline is None or time.monotonic() < self._deadline:
                return
            self._deadline = None
            self._active.kill()
            self._active = self._standby
            self._standby = self._start_process()
        self._on_outcome(
            PlanOutcome(job.job_id, job.task, FAILED, "planning ran past timeout_s; raise the timeout_s parameter")
        )

    def close(self) -> None:
        """Kill both processes."""
        with self._lock:
            self._closed = True
            self._active.kill()
            self._standby.kill()


def _die_with_parent(parent_pid: int) -> None:
    # Mid-search we do not read stdin, so EOF alone would let a worker outlive a SIGKILLed node.
    import ctypes

    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() != parent_pid:
        os._exit(0)


def _limit_memory(memory_limit_mb: int) -> None:
    if memory_limit_mb <= 0:
        return
    import resource

    limit_bytes = memory_limit_mb * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))


def worker_main(argv: list) -> int:
    """Child side: load the environment once, then answer jobs until stdin closes."""
    environment_path, scenario, heuristic, memory_limit_mb = argv[0], argv[1], argv[2], int(argv[3])
    # Keep a private stdout for frames; library prints go to stderr.
    frames_out = os.fdopen(os.dup(1), "wb", buffering=0)
    os.dup2(2, 1)
    frames_in = os.fdopen(0, "rb", buffering=0)
    # The parent stops us (kill, or EOF on stdin when it dies); a terminal Ctrl-C is its business.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent(parent_pid=os.getppid())
    _limit_memory(memory_limit_mb)

    from ltl_planner.task_solver import TaskSolver

    solver = TaskSolver(environment_path=environment_path, scenario=scenario, heuristic=heuristic)
    while True:
        try:
            job = _read_frame(frames_in)
        except EOFError:
            return 0
        try:
            outcome = solver.solve(job.job_id, job.task)
        except MemoryError:
            outcome = PlanOutcome(
                job.job_id, job.task, FAILED,
                f"planning exceeded the worker memory limit of {memory_limit_mb} MiB; "
                "raise worker_memory_limit_mb or simplify the task",
            )
        except RecursionError:
            outcome = PlanOutcome(job.job_id, job.task, FAILED, "planning hit Python's recursion limit")
        _write_frame(frames_out, outcome)


if __name__ == "__main__":
    sys.exit(worker_main(sys.argv[1:]))
