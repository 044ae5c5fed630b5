"""install_stop_handlers: a signal that arrives while the handler is inside Event.set does not hang."""

import signal
import threading

from ltl_locomotion.stop_signals import install_stop_handlers


def test_a_second_signal_inside_the_first_handlers_event_set_returns():
    saved = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    try:
        stop_requested = install_stop_handlers()
        handler = signal.getsignal(signal.SIGTERM)
        notify_all = stop_requested._cond.notify_all

        def notify_all_interrupted_by_a_signal():
            # Python runs a handler between any two bytecodes: here while set() holds the Event's lock.
            handler(signal.SIGINT, None)
            notify_all()

        stop_requested._cond.notify_all = notify_all_interrupted_by_a_signal
        first_signal = threading.Thread(target=handler, args=(signal.SIGTERM, None), daemon=True)
        first_signal.start()
        first_signal.join(timeout=30.0)
        assert not first_signal.is_alive(), "the nested handler waited on the lock its own Event.set holds"
        assert stop_requested.is_set()
    finally:
        for number, previous in saved.items():
            signal.signal(number, previous)
