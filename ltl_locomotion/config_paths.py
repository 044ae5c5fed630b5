"""Where config/ lives: the source tree in development, share/ltl_locomotion/config once installed."""

from pathlib import Path

from ltl_locomotion.exceptions import ConfigPathError

PACKAGE_NAME = "ltl_locomotion"


def config_directory() -> Path:
    """Return the config/ folder: the repository's when run from a checkout, else the installed share/."""
    source_config = Path(__file__).resolve().parent.parent / "config"
    if source_config.is_dir():
        return source_config
    # Installed without the source tree (colcon or a plain pip install): data_files put it here.
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory  # noqa: PLC0415 (optional: only a ROS install has it)
    except ImportError:
        return source_config
    try:
        return Path(get_package_share_directory(PACKAGE_NAME)) / "config"
    except PackageNotFoundError:
        return source_config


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
