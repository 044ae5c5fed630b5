"""ltl_launch's command line as node parameters, without starting a graph."""

import pytest

from ltl_locomotion.launch import build_graph, parse_arguments, watched_readers


def _node_argv(argv: list, node_name: str = "sim_node") -> list:
    specs = {spec.name: spec for spec in build_graph(parse_arguments(["--env", "test_small", *argv]), domain_id=7)}
    return list(specs[node_name].argv)


@pytest.mark.parametrize(("argv", "paced"), [
    ([], "false"), (["--real-time"], "true"), (["--gui"], "true"), (["--gui", "--no-real-time"], "false"),
])
def test_real_time_pacing_is_on_with_the_gui_or_when_asked(argv, paced):
    assert f"real_time:={paced}" in _node_argv(argv)


def test_every_node_gets_the_graph_domain():
    for spec in build_graph(parse_arguments(["--env", "test_small"]), domain_id=7):
        assert spec.environment["ROS_DOMAIN_ID"] == "7", spec.name


def test_with_record_the_task_waits_for_the_recorder_on_the_started_nodes_topics():
    options = parse_arguments(["--env", "test_small", "--record", "run.mcap", "--nodes", "planner_node"])
    assert watched_readers(options) == (
        ("/task", "planner_node"), ("/task", "recorder"), ("/planner/status", "recorder"),
        ("/plan/footsteps", "recorder"), ("/plan/com_trajectory", "recorder"), ("/planner/environment", "recorder"),
    )
    everything = watched_readers(parse_arguments(["--env", "test_small", "--record", "run.mcap"]))
    assert {topic for topic, node in everything if node == "recorder"} == {
        "/task", "/clock", "/joint_states", "/sim/odom", "/sim/com", "/controller/effort", "/controller/diagnostics",
        "/sim/diagnostics", "/planner/status", "/plan/footsteps", "/plan/com_trajectory", "/task/progress",
        "/planner/environment"}
    assert watched_readers(parse_arguments(["--env", "test_small"])) == (("/task", "planner_node"),)
