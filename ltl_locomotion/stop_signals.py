"""SIGINT/SIGTERM as a stop request that every node loop polls, installed before anything slow.

rclpy's own handler raises KeyboardInterrupt wherever the main thread happens to be (model
loading, worker clean-up), which turns a clean stop into a crash; a flag polled by the node's
loop stops at a point the node chooses.
"""

import ctypes
import os
import signal
import threading

# Set by ltl_launch in each child's environment: the launcher's pid.
LAUNCHER_PID_VARIABLE = "LTL_LAUNCH_PARENT_PID"
_PR_SET_PDEATHSIG = 1


def install_stop_handlers() -> threading.Event:
    """Route SIGINT and SIGTERM to the returned Event (set on the first one)."""
    stop_requested = threading.Event()
    received = []

    def _request_stop(signal_number, _frame) -> None:
        # Set once: a second signal can run this handler inside the first one's Event.set, which
        # holds the Event's lock (not reentrant), and the node then hangs for ever (seen: a
        # planner_node orphaned by a SIGKILLed launcher, hit by its SIGTERM and a clean-up signal).
        first = not received
        received.append(signal_number)
        if first:
            stop_requested.set()

    signal.signal(signal.SIGINT, _request_stop)
    signal.signal(signal.SIGTERM, _request_stop)
    _stop_with_launcher(stop_requested)
    return stop_requested


def _stop_with_launcher(stop_requested: threading.Event) -> None:
    """Under ltl_launch, get SIGTERM when the launcher dies (even by SIGKILL): no orphaned graph."""
    launcher_pid = os.environ.get(LAUNCHER_PID_VARIABLE)
    if not launcher_pid:
        return
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    except (OSError, AttributeError):
        return  # not Linux: the launcher's own shutdown path still stops us
    # The launcher may have died before prctl took effect.
    if os.getppid() != int(launcher_pid):
        stop_requested.set()
