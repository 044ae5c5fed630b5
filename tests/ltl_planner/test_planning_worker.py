"""PlanningWorker: real worker processes, real planner; outcomes bigger than a pipe buffer arrive whole."""

import threading
import time
from pathlib import Path

import pytest

from ltl_planner.environment import Environment
from ltl_planner.planning_worker import PlanningJob, PlanningWorker, ReplanStart, WorkerConfig
from ltl_planner.tasks import load_tasks

ENVIRONMENTS = Path(__file__).resolve().parents[2] / "config" / "environments"


class _Outcomes:
    def __init__(self):
        self.items = []
        self._condition = threading.Condition()

    def __call__(self, outcome):
        with self._condition:
            self.items.append(outcome)
            self._condition.notify_all()

    def wait_for(self, job_id: int, timeout_s: float):
        with self._condition:
            found = self._condition.wait_for(lambda: any(o.job_id == job_id for o in self.items), timeout_s)
            if not found:
                raise AssertionError(f"no outcome for job {job_id} within {timeout_s} s; got {self.items}")
            return next(o for o in self.items if o.job_id == job_id)


@pytest.fixture
def worker():
    outcomes = _Outcomes()
    planning = PlanningWorker(WorkerConfig(str(ENVIRONMENTS / "env1.yaml"), "scn1", "levelset", 4096), outcomes)
    yield planning, outcomes
    planning.close()


def test_a_plan_larger_than_the_pipe_buffer_arrives_whole(worker):
    planning, outcomes = worker
    planning.submit(PlanningJob(1, "F yellow & G !obs"), timeout_s=60)
    outcome = outcomes.wait_for(1, timeout_s=60)
    assert outcome.state == "succeeded", outcome.detail
    # Tens of steps of CoM samples: far more than 64 KiB pickled.
    assert outcome.num_steps >= 10
    assert len(outcome.com.time_s) == len(outcome.com.position_in_world) > 200


def test_a_newer_job_preempts_the_running_one(worker):
    planning, outcomes = worker
    planning.submit(PlanningJob(1, "F blue & F red & F G yellow & G !obs"), timeout_s=60)
    preempted = planning.submit(PlanningJob(2, "F yellow"), timeout_s=60)
    assert preempted is not None and preempted.job_id == 1
    first = outcomes.wait_for(1, timeout_s=30)
    assert first.state == "preempted"
    assert "preempted by the newer task 'F yellow'" in first.detail
    assert outcomes.wait_for(2, timeout_s=60).state == "succeeded"


def test_a_job_past_its_timeout_fails_by_name():
    # Uniform-cost search of env3 phi2 (462k expansions, ~1 s on the compiled engine): 20x longer
    # than the timeout, so the job is surely still running when the timeout is checked.
    outcomes = _Outcomes()
    planning = PlanningWorker(WorkerConfig(str(ENVIRONMENTS / "env3.yaml"), "scn2", "none", 4096), outcomes)
    try:
        planning.submit(PlanningJob(1, "F blue & F red & F G yellow & G !obs"), timeout_s=0.05)

        deadline = time.monotonic() + 30
        while not outcomes.items and time.monotonic() < deadline:
            time.sleep(0.01)
            planning.check_timeout()
        outcome = outcomes.wait_for(1, timeout_s=30)
    finally:
        planning.close()
    assert outcome.state == "failed", outcome.detail
    assert "planning ran past timeout_s" in outcome.detail


def test_syntax_errors_and_unknown_propositions_are_rejected_in_the_worker(worker):
    planning, outcomes = worker
    planning.submit(PlanningJob(1, "F (red"), timeout_s=60)
    rejected = outcomes.wait_for(1, timeout_s=30)
    assert rejected.state == "rejected"
    assert "syntax error at column" in rejected.detail
    planning.submit(PlanningJob(2, "F purple"), timeout_s=60)
    unknown = outcomes.wait_for(2, timeout_s=30)
    assert unknown.state == "rejected"
    assert "unknown propositions purple" in unknown.detail
    assert "defines blue, obs, red, yellow" in unknown.detail


def test_a_job_from_a_step_boundary_plans_from_there_on_its_foot():
    outcomes = _Outcomes()
    planning = PlanningWorker(WorkerConfig(str(ENVIRONMENTS / "test_small.yaml"), "scn1", "levelset", 4096), outcomes)
    try:
        start = ReplanStart((1.6, 1.4), 0.0, 0.65, 0.55, first_foot=1, touchdown_index=4)
        planning.submit(PlanningJob(1, "F G yellow & G !obs", start), timeout_s=60)
        from_boundary = outcomes.wait_for(1, timeout_s=60)
        # The next job without a start plans from the environment's start pose again.
        planning.submit(PlanningJob(2, "F G yellow & G !obs"), timeout_s=60)
        from_start = outcomes.wait_for(2, timeout_s=60)
    finally:
        planning.close()
    assert from_boundary.state == "succeeded", from_boundary.detail
    assert from_boundary.detail.endswith(", from step boundary 4 of the walk"), from_boundary.detail
    assert from_boundary.steps[0].position_in_world[:2] == (1.6, 1.4)
    assert [step.foot for step in from_boundary.steps[:3]] == [1, 0, 1]
    assert from_start.steps[0].position_in_world[:2] == (0.5, 1.5)
    assert from_start.steps[0].foot == 0
    assert "step boundary" not in from_start.detail


def test_body_clearance_keeps_the_plan_that_far_from_obstacles():
    env = Environment.from_yaml(ENVIRONMENTS / "env1.yaml")
    assert env.robot.clearance_m == 0.1
    task = load_tasks()["phi1"]
    nearest = {}
    for clearance in (0.0, 0.2):
        outcomes = _Outcomes()
        planning = PlanningWorker(WorkerConfig(str(ENVIRONMENTS / "env1.yaml"), "scn1", "levelset", 4096,
                                               body_clearance_m=clearance), outcomes)
        try:
            planning.submit(PlanningJob(1, task), timeout_s=60)
            outcome = outcomes.wait_for(1, timeout_s=60)
        finally:
            planning.close()
        assert outcome.state == "succeeded", outcome.detail
        xy = outcome.com.position_in_world[:, :2]
        nearest[clearance] = max(c for c in (0.0, 0.1, 0.15, 0.2) if not env.in_collision(xy[:, 0], xy[:, 1], c).any())
    # The file's 0.1 m plan passes closer than 0.15 m to an obstacle or edge; the 0.2 m plan never does.
    assert nearest == {0.0: 0.1, 0.2: 0.2}
