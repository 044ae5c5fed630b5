"""Planning in a child process, so the planner node's executor never waits on A*.

Why a process and not a thread: the A* search is pure Python and would hold the GIL, starving the
node's executor; a process can be killed at once when a new task preempts the running one or the
timeout passes; and a hostile task that exhausts memory or the stack kills only the worker
(resident memory of the worker is capped by ``memory_limit_mb``), never the node.

Protocol: the parent writes pickled PlanningJob and CancelJob frames to the child's stdin; the
child writes one pickled PlanOutcome per job to a private copy of its stdout (fd 1 is pointed at
stderr so stray prints of library code cannot corrupt the stream). Jobs run one at a time, in
order. Preemption is cooperative first: a CancelJob makes the running A* stop at its next
``should_stop`` poll, so a burst of tasks costs no process churn; a worker that does not finish the
cancelled job within ``CANCEL_GRACE_S`` is killed and its queued jobs go to the warm standby.

Run as::

    python -m ltl_planner.planning_worker ENVIRONMENT_PATH SCENARIO HEURISTIC MEMORY_LIMIT_MB
        [BODY_CLEARANCE_M [FOOTHOLDS_JSON]]
"""

import ctypes
import json
import os
import pickle
import queue
import resource
import signal
import struct
import subprocess
import sys
import threading
import time
from dataclasses import asdict, dataclass, replace

from ltl_planner.environment.foothold_model import foothold_model_from_mapping
from ltl_planner.environment.parts import StartPose
from ltl_planner.plan_outcome import FAILED, PREEMPTED, SUCCEEDED, PlanOutcome, with_first_foot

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
    start: "ReplanStart | None" = None


@dataclass(frozen=True)
class ReplanStart:
    """Plan from here instead of the environment's start pose: a step boundary of the walk in
    progress (controller_node's /controller/step_boundary, docs/preemption.md).

    Attributes:
        position_xy: the planner's contact point p_0 (x, y) on the CoM line [m].
        heading_rad: heading psi_0 [rad].
        com_height_m: CoM height above p_0 [m].
        com_speed_mps: CoM speed along the heading over p_0 [m/s].
        first_foot: the foot of p_0 (plan_outcome.LEFT or RIGHT); the plan's feet are relabelled to it.
        touchdown_index: the boundary's touchdown number in the walk [-] (for the status text).
    """

    position_xy: tuple
    heading_rad: float
    com_height_m: float
    com_speed_mps: float
    first_foot: int
    touchdown_index: int

    def start_pose(self):
        """The environment StartPose of this start."""

        return StartPose(tuple(self.position_xy), float(self.heading_rad), float(self.com_height_m),
                         float(self.com_speed_mps))


@dataclass(frozen=True)
class CancelJob:
    """Stop job ``job_id`` if it is running (its outcome is then discarded by the parent)."""

    job_id: int


# A cancelled job must end this soon (A* polls should_stop often; translation is bounded by the
# automaton's limits), else its worker is killed [s].
CANCEL_GRACE_S = 1.0


@dataclass(frozen=True)
class WorkerConfig:
    """What every job of a worker shares.

    Attributes:
        environment_path: environment YAML file.
        scenario: keyframe selection scenario name (paper Sec. VI, scn. 1/2).
        heuristic: A* heuristic name.
        memory_limit_mb: address-space cap of the worker process [MiB]; 0 for none.
        body_clearance_m: plan with the environment's robot.clearance_m raised to at least this [m]
            (Environment.with_body_clearance); 0 keeps the file's value. The graph leaves it at 0:
            the robot's footholds check the body.
        footholds: the robot's FootholdModel (ltl_planner.environment.footholds) the plans check
            both feet with; None: the paper's contact-point check.
    """

    environment_path: str
    scenario: str
    heuristic: str
    memory_limit_mb: int
    body_clearance_m: float = 0.0
    footholds: object = None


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
    """One worker process; jobs submitted are answered in order through ``on_outcome``."""

    def __init__(self, config: WorkerConfig, on_outcome, on_exit):
        """Start the child. ``on_outcome(process, outcome)`` and ``on_exit(process, exit_code)`` run in a
        reader thread."""
        self.config = config
        self._on_outcome = on_outcome
        self._on_exit = on_exit
        # Jobs sent and not yet answered, oldest first.
        self.pending = []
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
                repr(float(config.body_clearance_m)),
                "none" if config.footholds is None else json.dumps(asdict(config.footholds)),
            ],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=None,
            bufsize=0,
            # Own session: a Ctrl-C or launcher SIGINT to the node's group must not reach a worker
            # still importing; the node kills it, and it dies with the node (PR_SET_PDEATHSIG).
            start_new_session=True,
        )
        self._reader = threading.Thread(target=self._read_outcomes, name="planning-worker-reader", daemon=True)
        self._reader.start()
        # Frames go through a queue and a writer thread: a worker still importing (or a full
        # pipe) must never block the caller, which is the node's executor.
        self._outbox = queue.SimpleQueue()
        self._writer = threading.Thread(target=self._write_frames, name="planning-worker-writer", daemon=True)
        self._writer.start()

    @property
    def pid(self) -> int:
        """Process id of the worker."""
        return self._process.pid

    def send(self, frame) -> None:
        """Queue a PlanningJob or CancelJob for the worker; returns at once."""
        if isinstance(frame, PlanningJob):
            self.pending.append(frame)
        self._outbox.put(frame)

    def _write_frames(self) -> None:
        while True:
            frame = self._outbox.get()
            if frame is None:
                return
            try:
                _write_frame(self._process.stdin, frame)
            except (BrokenPipeError, OSError):
                return  # the worker died; on_exit reports it

    def kill(self) -> None:
        """Stop the worker now (SIGKILL, not waited for: the reader thread reaps it)."""
        self.killed = True
        self._outbox.put(None)
        if self._process.poll() is None:
            self._process.kill()

    def wait(self, timeout_s: float) -> None:
        """Reap the process (after kill)."""
        try:
            self._process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            pass

    def _read_outcomes(self) -> None:
        while True:
            try:
                outcome = _read_frame(self._process.stdout)
            except (EOFError, OSError, pickle.UnpicklingError):
                break
            if self.pending and self.pending[0].job_id == outcome.job_id:
                self.pending.pop(0)
            self._on_outcome(self, outcome)
        exit_code = self._process.wait()
        self._on_exit(self, exit_code)


class PlanningWorker:
    """Runs jobs in a PlanningProcess, with a warm standby for when a worker has to be killed."""

    def __init__(self, config: WorkerConfig, on_outcome):
        """``on_outcome(outcome)`` is called once per job: its result, ``preempted`` when a newer job
        replaced it, or ``failed`` when the worker died or the job timed out. It runs in a reader
        thread or the caller's thread; the caller filters answers to jobs it has moved past."""
        self._config = config
        self._on_outcome = on_outcome
        self._lock = threading.Lock()
        self._closed = False
        self._active = self._start_process()
        self._standby = self._start_process()
        # Job in flight (sent, not answered, not cancelled), its deadline, and cancelled jobs' grace.
        self._current = None
        self._deadline = None
        self._cancel_deadline = None

    def _start_process(self) -> PlanningProcess:
        return PlanningProcess(self._config, self._deliver, self._process_exited)

    def _deliver(self, process: PlanningProcess, outcome: PlanOutcome) -> None:
        with self._lock:
            if process is not self._active:
                return
            if not process.pending:
                self._cancel_deadline = None
            if self._current is None or outcome.job_id != self._current.job_id:
                return  # a cancelled job's late answer: its `preempted` went out already
            self._current = None
            self._deadline = None
        self._on_outcome(outcome)

    def _process_exited(self, process: PlanningProcess, exit_code: int) -> None:
        with self._lock:
            if process.killed or self._closed or process is not self._active:
                return
            # The child died on its own (memory cap, crash): answer its job, replace it.
            job = self._current
            self._current = None
            self._deadline = None
            self._replace_active()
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

    def _replace_active(self) -> None:
        # Caller holds the lock. The standby is warm; a new standby starts in the background.
        self._active = self._standby
        self._cancel_deadline = None
        self._standby = self._start_process()

    def submit(self, job: PlanningJob, timeout_s: float) -> PlanningJob | None:
        """Plan ``job``, preempting the job in flight; return the preempted job, if any.

        The preempted job's outcome (state ``preempted``) is delivered before this returns.
        Bounded work only (pipe writes), so it can run in an executor callback.
        """
        preempted = self.preempt(job.task)
        with self._lock:
            self._current = job
            self._deadline = time.monotonic() + timeout_s if timeout_s > 0.0 else None
            self._active.send(job)
        return preempted

    def preempt(self, newer_task: str) -> PlanningJob | None:
        """Cancel the job in flight, if any, answering it ``preempted``; return it."""
        with self._lock:
            preempted = self._current
            if preempted is not None:
                self._current = None
                self._deadline = None
                self._active.send(CancelJob(preempted.job_id))
                if self._cancel_deadline is None:
                    self._cancel_deadline = time.monotonic() + CANCEL_GRACE_S
        if preempted is not None:
            self._on_outcome(
                PlanOutcome(preempted.job_id, preempted.task, PREEMPTED, f"preempted by the newer task {newer_task!r}")
            )
        return preempted

    def check_timeout(self) -> None:
        """Call periodically: fail the job past its timeout; kill a worker that ignores a cancel."""
        timed_out = None
        with self._lock:
            now = time.monotonic()
            if self._current is not None and self._deadline is not None and now >= self._deadline:
                timed_out = self._current
                self._current = None
                self._deadline = None
                self._kill_active()
            elif self._cancel_deadline is not None and now >= self._cancel_deadline:
                # Still busy with a cancelled job: move the job in flight to the standby.
                job = self._current
                self._kill_active()
                if job is not None:
                    self._active.send(job)
        if timed_out is not None:
            self._on_outcome(
                PlanOutcome(timed_out.job_id, timed_out.task, FAILED,
                            "planning ran past timeout_s; raise the timeout_s parameter")
            )

    def _kill_active(self) -> None:
        # Caller holds the lock.
        self._active.kill()
        self._replace_active()

    def close(self) -> None:
        """Kill both processes and reap them."""
        with self._lock:
            self._closed = True
            processes = (self._active, self._standby)
        for process in processes:
            process.kill()
        for process in processes:
            process.wait(timeout_s=2.0)


def _die_with_parent(parent_pid: int) -> None:
    # Mid-search we do not read stdin, so EOF alone would let a worker outlive a SIGKILLed node.
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() != parent_pid:
        os._exit(0)


def _limit_memory(memory_limit_mb: int) -> None:
    if memory_limit_mb <= 0:
        return

    limit_bytes = memory_limit_mb * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))


def worker_main(argv: list) -> int:
    """Child side: load the environment once, then answer jobs in order until stdin closes."""
    environment_path, scenario, heuristic, memory_limit_mb = argv[0], argv[1], argv[2], int(argv[3])
    body_clearance_m = float(argv[4]) if len(argv) > 4 else 0.0
    footholds_json = argv[5] if len(argv) > 5 else "none"
    # Keep a private stdout for frames; library prints go to stderr.
    frames_out = os.fdopen(os.dup(1), "wb", buffering=0)
    os.dup2(2, 1)
    frames_in = os.fdopen(0, "rb", buffering=0)
    # The parent stops us (kill, or EOF on stdin when it dies); a terminal Ctrl-C is its business.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent(parent_pid=os.getppid())
    _limit_memory(memory_limit_mb)

    jobs = queue.Queue()
    cancelled = set()
    cancelled_lock = threading.Lock()

    def read_frames() -> None:
        # Cancels must be seen while the main thread searches, hence a reader thread.
        while True:
            try:
                frame = _read_frame(frames_in)
            except EOFError:
                jobs.put(None)
                return
            if isinstance(frame, CancelJob):
                with cancelled_lock:
                    cancelled.add(frame.job_id)
            else:
                jobs.put(frame)

    threading.Thread(target=read_frames, name="planning-worker-frames", daemon=True).start()
    # The planner (scipy) loads for ~2 s: in the worker only, once its frame reader runs, and never in
    # the node that imports this module to spawn workers.
    from ltl_planner.task_solver import TaskSolver  # noqa: PLC0415 (start-up: the worker's, after its reader)

    footholds = None if footholds_json == "none" else foothold_model_from_mapping(
        json.loads(footholds_json), "<planner_node parameters>")
    solver = TaskSolver(environment_path=environment_path, scenario=scenario, heuristic=heuristic,
                        footholds=footholds)
    if body_clearance_m > 0.0:
        solver.environment = solver.environment.with_body_clearance(body_clearance_m)
    environment = solver.environment
    while True:
        job = jobs.get()
        if job is None:
            return 0

        def should_stop(job_id=job.job_id) -> bool:
            with cancelled_lock:
                return job_id in cancelled

        if should_stop():
            outcome = PlanOutcome(job.job_id, job.task, PREEMPTED, "cancelled before it started")
        else:
            # A job from a step boundary plans from there (TaskSolver plans from its environment's start).
            solver.environment = environment if job.start is None else replace(environment,
                                                                               start=job.start.start_pose())
            try:
                outcome = solver.solve(job.job_id, job.task, should_stop=should_stop)
                if job.start is not None and outcome.state == SUCCEEDED:
                    outcome = replace(
                        with_first_foot(outcome, job.start.first_foot),
                        detail=f"{outcome.detail}, from step boundary {job.start.touchdown_index} of the walk",
                    )
            except MemoryError:
                outcome = PlanOutcome(
                    job.job_id, job.task, FAILED,
                    f"planning exceeded the worker memory limit of {memory_limit_mb} MiB; "
                    "raise worker_memory_limit_mb or simplify the task",
                )
            except RecursionError:
                outcome = PlanOutcome(job.job_id, job.task, FAILED, "planning hit Python's recursion limit")
        with cancelled_lock:
            cancelled.discard(job.job_id)
        _write_frame(frames_out, outcome)


if __name__ == "__main__":
    # Run from the imported module, not __main__: frames unpickle to ltl_planner.planning_worker classes.
    from ltl_planner.planning_worker import worker_main as _worker_main

    sys.exit(_worker_main(sys.argv[1:]))
