"""``ltl_send_task "FORMULA" [--timeout S]``: publish one task on /task and follow its status.

The ``ros2 topic pub --once /task std_msgs/msg/String "{data: '...'}"`` a user would otherwise need
(the pip wheels ship no ros2 CLI), plus the wait for the answer: prints each /planner/status
update about this task and exits 0 on ``succeeded``, 1 on any other final state or on timeout.
"""

import argparse
import sys
import time

import rclpy
from std_msgs.msg import String

from ltl_locomotion import graph_contract as graph
from ltl_locomotion_msgs.msg import PlannerStatus

FINAL_STATES = ("succeeded", "infeasible", "rejected", "failed", "preempted")
EXIT_SUCCEEDED = 0
EXIT_NOT_SUCCEEDED = 1
# Waiting for the planner's subscription to match before publishing: /task is volatile, so a
# message sent before discovery completes would be lost.
DISCOVERY_POLL_PERIOD_S = 0.05
HISTORY_DRAIN_S = 0.3


def parse_arguments(argv: list | None) -> argparse.Namespace:
    """Parse the command line."""
    parser = argparse.ArgumentParser(prog="ltl_send_task", description=__doc__.split("\n\n")[0])
    parser.add_argument("formula", help="LTL task, e.g. \"F red & F G yellow & G !obstacle\"")
    parser.add_argument("--timeout", type=float, default=60.0, metavar="S",
                        help="wall-clock seconds to wait for a final status (default 60)")
    return parser.parse_args(argv)


def main(argv: list | None = None) -> int:
    """Send the task, print its status updates, exit 0 only on ``succeeded``."""
    options = parse_arguments(argv)

    rclpy.init(args=[])
    node = rclpy.create_node("ltl_send_task")
    final = []
    sent_at = [None]

    def on_status(message: PlannerStatus) -> None:
        # Transient-local history may hold answers to earlier identical tasks: count only updates
        # received after we sent.
        if message.task != options.formula or sent_at[0] is None or final:
            return
        print(f"{message.state}: {message.detail}", flush=True)
        if message.state in FINAL_STATES:
            final.append(message)

    publisher = node.create_publisher(graph.TASK.message_type, graph.TASK.name, graph.DEFAULT_QOS)
    # Transient local: even a `rejected` that comes back within a millisecond is not missed.
    status = graph.PLANNER_STATUS
    subscription = node.create_subscription(status.message_type, status.name, on_status, status.qos)
    try:
        deadline = time.monotonic() + options.timeout
        while publisher.get_subscription_count() == 0 or subscription.get_publisher_count() == 0:
            if time.monotonic() > deadline:
                print(f"ltl_send_task: no planner on /task and /planner/status after {options.timeout:g} s; "
                      "fix: start the planner (ltl_launch or planner_node)", file=sys.stderr)
                return EXIT_NOT_SUCCEEDED
            rclpy.spin_once(node, timeout_sec=DISCOVERY_POLL_PERIOD_S)
        # Drain the latched history of earlier tasks (ignored: sent_at is still None), then send.
        history_end = time.monotonic() + HISTORY_DRAIN_S
        while time.monotonic() < history_end:
            rclpy.spin_once(node, timeout_sec=DISCOVERY_POLL_PERIOD_S)
        publisher.publish(String(data=options.formula))
        sent_at[0] = time.monotonic()
        while not final:
            remaining_s = deadline - time.monotonic()
            if remaining_s <= 0.0:
                print(f"ltl_send_task: no final status within {options.timeout:g} s", file=sys.stderr)
                return EXIT_NOT_SUCCEEDED
            rclpy.spin_once(node, timeout_sec=min(0.1, remaining_s))
        state = final[0]
        if state.state == "succeeded":
            print(f"plan: {state.num_steps} steps, cost {state.cost:.2f}, {state.expanded_nodes} nodes expanded, "
                  f"{state.planning_time_s:.3f} s", flush=True)
            return EXIT_SUCCEEDED
        return EXIT_NOT_SUCCEEDED
    except KeyboardInterrupt:
        return EXIT_NOT_SUCCEEDED
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
