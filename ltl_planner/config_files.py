"""The planner's YAML files by name, in config/ (the folder: ltl_share.paths)."""

from pathlib import Path

from ltl_planner.exceptions import PlannerUsageError
from ltl_share.paths import config_directory

__all__ = ["resolve"]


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
