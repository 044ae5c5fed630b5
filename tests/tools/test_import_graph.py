"""tools/import_graph.py: every module is in a layer, no arrow points up, and docs/architecture.md
shows the graph of the code (its generated section is what the tool writes now)."""

import importlib.util
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[2]
DOC = REPOSITORY / "docs" / "architecture.md"


def _load_tool():
    spec = importlib.util.spec_from_file_location("import_graph", REPOSITORY / "tools" / "import_graph.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


import_graph = _load_tool()


@pytest.fixture(scope="module")
def graph():
    return import_graph.build()


def test_a_module_takes_the_layer_of_its_longest_entry():
    entries = {"ltl_planner.automaton": "core", "ltl_planner.automaton.bench": "tool"}
    assert import_graph.classify("ltl_planner.automaton.dfa", entries) == "core"
    assert import_graph.classify("ltl_planner.automaton.bench", entries) == "tool"
    assert import_graph.classify("ltl_planner.automaton_x", entries) is None


def test_every_module_is_in_a_layer(graph):
    assert not graph.unclassified, (
        f"{list(graph.unclassified)} are in no layer: add each to the contract `cores` or to a layer of "
        "the contract `layers` in pyproject.toml [tool.importlinter] (docs/architecture.md)")


def test_no_import_points_up_a_layer_or_from_a_core_to_ros(graph):
    assert import_graph.wrong_way(graph) == {}
    assert graph.modules["sim_bridge.sim_node"] == "shell"
    assert graph.modules["qp_controller.robot_model"] == "core"


def test_the_architecture_doc_shows_the_graph_of_the_code(graph):
    text = DOC.read_text(encoding="utf-8")
    assert import_graph.replace_section(text, import_graph.markdown(graph)) == text, (
        "docs/architecture.md's generated section is stale; run "
        ".venv/bin/python tools/import_graph.py --write docs/architecture.md")
