"""SIGINT/SIGTERM as a stop request that every node loop polls, installed before anything slow.

rclpy's own handler raises KeyboardInterrupt wherever the main thread happens to be (model
loading, worker clean-up), which turns a clean stop into a crash; a flag polled by the node's
loop stops at a point the node chooses.
"""

import signal
import threading


def install_stop_handlers() -> threading.Event:
    """Route SIGINT and SIGTERM to the returned Event (set on the first one)."""
    stop_requested = threading.Event()

    def _request_stop(_signal_number, _frame) -> None:
        stop_requested.set()

    signal.signal(signal.SIGINT, _request_stop)
    signal.signal(signal.SIGTERM, _request_stop)
    return stop_requested
