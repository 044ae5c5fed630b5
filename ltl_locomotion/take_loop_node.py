"""A lean WaitSet + take loop over a node's subscriptions, for the 1 kHz lockstep path.

A WaitSet and ``take_message`` make no callback objects, tasks or futures per message, so two
processes ping-pong faster than with ``spin_once`` (docs/graph.md, "Lockstep"). The subscriptions
are created with a no-op callback and never given to an executor; this loop is the only reader.
"""

from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy


class TakeLoop:
    """Wait for any of ``subscriptions`` and take what is queued.

    Args:
        node: the node owning the subscriptions (its context is waited on).
        subscriptions: rclpy Subscription objects, created with a no-op callback.
    """

    def __init__(self, node, subscriptions: list):
        self._node = node
        self._entries = [(subscription, subscription.handle, subscription.msg_type, subscription.raw)
                         for subscription in subscriptions]
        self._wait_set = _rclpy.WaitSet(len(self._entries), 0, 0, 0, 0, 0, node.context.handle)

    def wait(self, timeout_s: float) -> bool:
        """Block until a subscription has data or ``timeout_s`` passes; True when data is ready."""
        wait_set = self._wait_set
        wait_set.clear_entities()
        for _, handle, _, _ in self._entries:
            wait_set.add_subscription(handle)
        wait_set.wait(max(0, int(timeout_s * 1e9)))
        return bool(wait_set.get_ready_entities("subscription"))

    def take_all(self) -> list:
        """Take every queued message, as (subscription, message) pairs in per-topic arrival order; the
        message is its serialised bytes for a subscription created with ``raw=True``."""
        taken = []
        for subscription, handle, msg_type, raw in self._entries:
            while True:
                result = handle.take_message(msg_type, raw)
                if result is None:
                    break
                taken.append((subscription, result[0]))
        return taken
