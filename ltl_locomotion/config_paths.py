"""config/'s files by name: environments and node parameter files (the folder: ltl_share.paths)."""

from pathlib import Path

from ltl_locomotion.exceptions import ConfigPathError
from ltl_share.paths import config_directory

__all__ = ["node_params_file", "resolve_environment"]


def resolve_environment(name_or_path: str) -> Path:
    """Map ``env1`` to config/environments/env1.yaml; an existing path is returned as is.

    Raises:
        ConfigPathError: neither the path nor the name exists.
    """
    candidates = [Path(name_or_path)]
    environments = config_directory() / "environments"
    candidates.append(environments / name_or_path)
    candidates.append(environments / f"{name_or_path}.yaml")
    for candidate in candidates:
        if candidate.is_file():
            return candidate.resolve()
    raise ConfigPathError(name_or_path, candidates)


def node_params_file(node_name: str) -> Path:
    """Return config/params/<node_name>.yaml, the ROS parameter file of that node.

    Raises:
        ConfigPathError: the file does not exist.
    """
    path = config_directory() / "params" / f"{node_name}.yaml"
    if not path.is_file():
        raise ConfigPathError(node_name, [path])
    return path
