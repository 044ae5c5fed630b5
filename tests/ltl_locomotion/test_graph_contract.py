"""The graph contract (ltl_locomotion/graph_contract.py) against docs/graph.md, written out here by
hand, and the library's code reading it: no module but the contract names a topic."""

import ast
from pathlib import Path

import pytest
from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy

from ltl_locomotion import graph_contract as graph

REPOSITORY = Path(__file__).resolve().parents[2]
LIBRARY = ("ltl_locomotion", "ltl_planner", "qp_controller", "sim_bridge")
KEEP_ALL, RELIABLE, LATCHED, VOLATILE = (HistoryPolicy.KEEP_ALL, ReliabilityPolicy.RELIABLE,
                                         DurabilityPolicy.TRANSIENT_LOCAL, DurabilityPolicy.VOLATILE)

# name: (message type, publisher, durability, depth); all reliable, keep last but /task.
DOCUMENTED = {
    "/task": ("String", None, VOLATILE, None),
    "/planner/status": ("PlannerStatus", "planner_node", LATCHED, 100),
    "/plan/footsteps": ("FootstepPlan", "planner_node", LATCHED, 1),
    "/plan/com_trajectory": ("ComTrajectory", "planner_node", LATCHED, 1),
    "/plan/com_path": ("Path", "planner_node", LATCHED, 1),
    "/viz/environment": ("MarkerArray", "planner_node", LATCHED, 1),
    "/viz/plan": ("MarkerArray", "planner_node", LATCHED, 1),
    "/planner/environment": ("String", "planner_node", LATCHED, 1),
    "/sim/state": ("SimState", "sim_node", VOLATILE, 10),
    "/clock": ("Clock", "sim_node", VOLATILE, 10),
    "/joint_states": ("JointState", "sim_node", VOLATILE, 10),
    "/sim/odom": ("Odometry", "sim_node", VOLATILE, 10),
    "/sim/com": ("PointStamped", "sim_node", VOLATILE, 10),
    "/sim/contacts/left_foot": ("WrenchStamped", "sim_node", VOLATILE, 10),
    "/sim/contacts/right_foot": ("WrenchStamped", "sim_node", VOLATILE, 10),
    "/sim/diagnostics": ("SimDiagnostics", "sim_node", VOLATILE, 10),
    "/controller/effort": ("JointState", "controller_node", VOLATILE, 10),
    "/controller/diagnostics": ("ControllerDiagnostics", "controller_node", VOLATILE, 10),
    "/controller/step_boundary": ("StepBoundary", "controller_node", LATCHED, 1),
    "/controller/step_report": ("StepReport", "controller_node", VOLATILE, 100),
    "/task/progress": ("TaskProgress", "task_monitor", VOLATILE, 10),
}


def test_the_contract_has_the_documented_topics():
    assert [topic.name for topic in graph.TOPICS] == list(DOCUMENTED)


@pytest.mark.parametrize("topic", graph.TOPICS, ids=[topic.name for topic in graph.TOPICS])
def test_each_topic_has_its_documented_type_publisher_and_qos(topic):
    type_name, publisher, durability, depth = DOCUMENTED[topic.name]
    assert (topic.message_type.__name__, topic.publisher) == (type_name, publisher)
    assert topic.qos.reliability == RELIABLE and topic.qos.durability == durability
    if depth is None:
        assert topic.qos.history == KEEP_ALL
    else:
        assert (topic.qos.history, topic.qos.depth) == (HistoryPolicy.KEEP_LAST, depth)


def test_no_library_module_but_the_contract_names_a_topic():
    names = set(DOCUMENTED) | {"/sim/contacts/"}
    found = []
    for package in LIBRARY:
        for path in sorted((REPOSITORY / package).rglob("*.py")):
            if path.name == "graph_contract.py":
                continue
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if isinstance(node, ast.Constant) and node.value in names:
                    found.append(f"{path.relative_to(REPOSITORY)}:{node.lineno}: {node.value!r}")
    assert not found, "topic names outside ltl_locomotion/graph_contract.py:\n" + "\n".join(found)
