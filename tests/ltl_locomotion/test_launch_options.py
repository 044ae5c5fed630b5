"""ltl_launch's command line as node parameters, without starting a graph."""

import pytest

from ltl_locomotion.launch import build_graph, parse_arguments


def _sim_node_argv(argv: list) -> list:
    specs = {spec.name: spec for spec in build_graph(parse_arguments(["--env", "test_small", *argv]), domain_id=7)}
    return list(specs["sim_node"].argv)


@pytest.mark.parametrize(("argv", "paced"), [
    ([], "false"), (["--real-time"], "true"), (["--gui"], "true"), (["--gui", "--no-real-time"], "false"),
])
def test_real_time_pacing_is_on_with_the_gui_or_when_asked(argv, paced):
    assert f"real_time:={paced}" in _sim_node_argv(argv)


def test_every_node_gets_the_graph_domain():
    for spec in build_graph(parse_arguments(["--env", "test_small"]), domain_id=7):
        assert spec.environment["ROS_DOMAIN_ID"] == "7", spec.name
