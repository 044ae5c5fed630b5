"""The supervisor's children die with their launcher, even one without stop handlers of its own."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

# Importlib mode puts no test folder on sys.path; the shared helpers sit beside this file.
sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import process_running  # noqa: E402

# A launcher in miniature: one child that installs no handler (a node still importing), then wait.
LAUNCHER = """
import sys, time
from ltl_locomotion.process_supervisor import ProcessSpec, Supervisor
supervisor = Supervisor([ProcessSpec("sleeper", (sys.executable, "-c", "import time; time.sleep(300)"))])
supervisor.start()
time.sleep(300)
"""

# How long the orphan may take to go on a busy machine [s]: a liveness bound (typically milliseconds).
ORPHAN_LIVENESS_S = 30.0



def test_a_child_without_stop_handlers_dies_with_a_sigkilled_launcher():
    launcher = subprocess.Popen([sys.executable, "-c", LAUNCHER], stdout=subprocess.PIPE, text=True,
                                start_new_session=True)
    child_pid = None
    try:
        line = launcher.stdout.readline()
        assert "process started with pid [" in line, line
        child_pid = int(line.split("pid [")[1].split("]")[0])
        # The child has no handler: SIGTERM's default action is what ends it.
        launcher.kill()
        launcher.wait(timeout=60)
        deadline = time.monotonic() + ORPHAN_LIVENESS_S
        while process_running(child_pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        survived = process_running(child_pid)
    finally:
        if child_pid is not None and process_running(child_pid):
            os.kill(child_pid, signal.SIGKILL)
        launcher.kill()
        launcher.wait(timeout=60)
    assert not survived, f"the supervisor's child {child_pid} outlived its SIGKILLed launcher by {ORPHAN_LIVENESS_S} s"
