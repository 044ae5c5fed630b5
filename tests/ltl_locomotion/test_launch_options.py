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


@pytest.mark.parametrize("gait", ["robot_paced", "as_planned"])
def test_gait_sets_the_gait_of_the_simulator_and_the_controller(gait):
    for node_name in ("sim_node", "controller_node"):
        assert f"gait:='{gait}'" in _node_argv(["--gait", gait], node_name), node_name
    for node_name in ("planner_node", "task_monitor"):
        assert not any(argument.startswith("gait:=") for argument in _node_argv(["--gait", gait], node_name))


def test_without_gait_both_nodes_keep_their_parameter_files_gait():
    for node_name in ("sim_node", "controller_node"):
        assert not any(argument.startswith("gait:=") for argument in _node_argv([], node_name)), node_name


def test_a_param_after_gait_overrides_one_node():
    argv = ["--gait", "robot_paced", "--param", "controller_node.gait:=as_planned"]
    assert "gait:='robot_paced'" in _node_argv(argv, "sim_node")
    assert "gait:='as_planned'" in _node_argv(argv, "controller_node")


def test_actuation_delay_sets_the_delay_of_the_simulator_and_the_controller():
    for node_name in ("sim_node", "controller_node"):
        assert "actuation_delay_ticks:=1" in _node_argv(["--actuation-delay-ticks", "1"], node_name), node_name
        assert not any(argument.startswith("actuation_delay_ticks:=") for argument in _node_argv([], node_name))
    assert not any(argument.startswith("actuation_delay_ticks:=")
                   for argument in _node_argv(["--actuation-delay-ticks", "1"], "task_monitor"))


def test_an_actuation_delay_of_two_ticks_is_refused(capsys):
    with pytest.raises(SystemExit) as exit_info:
        parse_arguments(["--env", "test_small", "--actuation-delay-ticks", "2"])
    assert exit_info.value.code == 2
    assert "argument --actuation-delay-ticks: invalid choice: 2 (choose from 0, 1)" in capsys.readouterr().err


def test_an_unknown_gait_is_refused_naming_the_allowed_ones(capsys):
    with pytest.raises(SystemExit) as exit_info:
        parse_arguments(["--env", "test_small", "--gait", "walking"])
    assert exit_info.value.code == 2
    error = capsys.readouterr().err
    assert "argument --gait: invalid choice: 'walking' (choose from " in error, error
    assert "robot_paced" in error and "as_planned" in error, error


def test_with_record_the_task_waits_for_the_recorder_on_the_started_nodes_topics():
    options = parse_arguments(["--env", "test_small", "--record", "run.mcap", "--nodes", "planner_node"])
    assert watched_readers(options) == (
        ("/task", "planner_node"), ("/task", "recorder"), ("/planner/status", "recorder"),
        ("/plan/footsteps", "recorder"), ("/plan/com_trajectory", "recorder"), ("/planner/environment", "recorder"),
    )
    everything = watched_readers(parse_arguments(["--env", "test_small", "--record", "run.mcap"]))
    assert {topic for topic, node in everything if node == "recorder"} == {
        "/task", "/sim/state", "/clock", "/joint_states", "/sim/odom", "/sim/com", "/controller/effort",
        "/controller/diagnostics", "/sim/diagnostics", "/planner/status", "/plan/footsteps", "/plan/com_trajectory",
        "/task/progress", "/planner/environment"}
    assert watched_readers(parse_arguments(["--env", "test_small"])) == (("/task", "planner_node"),)
