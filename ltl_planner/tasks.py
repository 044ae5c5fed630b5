"""The paper's tasks (eqs. 16, 17) from config/tasks.yaml."""

from ltl_planner.config_files import resolve
from ltl_planner.exceptions import ConfigError
from ltl_planner.yaml_reader import YamlReader, load_yaml_mapping


def load_tasks(path=None) -> dict:
    """{name: formula} of the task file (default config/tasks.yaml)."""
    path = resolve("tasks", ".") if path is None else path
    data = load_yaml_mapping(path, ConfigError)
    reader = YamlReader(path, ConfigError)
    return {str(name): reader.string(text, str(name), "an LTL formula in quotes") for name, text in data.items()}
