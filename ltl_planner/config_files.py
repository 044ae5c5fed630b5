"""Where the planner's YAML files live: config/ of the checkout, or share/ltl_locomotion/config."""

from pathlib import Path

from ltl_planner.exceptions import PlannerUsageError


def config_directory() -> Path:
    """The config/ folder: the repository's in a checkout, else the installed share/ (ament)."""
    source = Path(__file__).resolve().parent.parent / "config"
    if source.is_dir():
        return source
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory  # noqa: PLC0415 (optional: only a ROS install has it)
    except ImportError:
        return source
    try:
        return Path(get_package_share_directory("ltl_locomotion")) / "config"
    except PackageNotFoundError:
        return source


def resolve(name_or_path, folder: str) -> Path:
    """``env1`` -> config/<folder>/env1.yaml; an existing path is returned as is."""
    candidates = [Path(name_or_path), config_directory() / folder / f"{name_or_path}.yaml",
                  config_directory() / folder / str(name_or_path)]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise PlannerUsageError(
        f"no {folder} file for {name_or_path!r}; looked at {', '.join(str(c) for c in candidates)}. "
        f"Fix: pass a path or one of {sorted(p.stem for p in (config_directory() / folder).glob('*.yaml'))}")
