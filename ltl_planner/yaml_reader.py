"""Typed access to a parsed YAML mapping with errors that name the file, key, expectation and fix."""

from pathlib import Path

import yaml

from ltl_planner.exceptions import ConfigError

# libyaml's safe loader when PyYAML was built with it (same documents, ~10x faster to parse: the
# rule and environment files are read on every plan() call, including the millisecond
# infeasibility answers); the pure-Python one otherwise.
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml_mapping(path, error_type=ConfigError) -> dict:
    """Read ``path`` as a YAML mapping; raise ``error_type`` naming the file when it is not one."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as error:
        raise error_type(path, "<file>", "a readable YAML file", str(error),
                         "check the path; the shipped files live under config/") from error
    try:
        data = yaml.load(text, Loader=_SAFE_LOADER)
    except yaml.YAMLError as error:
        raise error_type(path, "<file>", "valid YAML", str(error).splitlines()[0],
                         "fix the YAML syntax at the reported line") from error
    if not isinstance(data, dict):
        raise error_type(path, "<root>", "a mapping of keys", type(data).__name__,
                         "the file must start with 'key: value' lines")
    return data


class YamlReader:
    """Typed getters over one file's mapping; every failure raises ``error_type`` with file and key."""

    def __init__(self, path, error_type=ConfigError):
        self.path = Path(path)
        self.error_type = error_type

    def fail(self, key: str, expected: str, value, fix: str):
        """Raise the configured error for ``key``."""
        raise self.error_type(self.path, key, expected, value, fix)

    def require(self, mapping: dict, key: str, where: str, fix: str):
        """Return ``mapping[key]`` or fail naming ``where.key``."""
        if not isinstance(mapping, dict):
            self.fail(where, "a mapping", mapping, fix)
        if key not in mapping:
            self.fail(_join(where, key), "a value (missing key)", None, fix)
        return mapping[key]

    def number(self, value, key: str, fix: str, minimum=None, maximum=None) -> float:
        """``value`` as a float in [minimum, maximum]."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(key, "a number", value, fix)
        value = float(value)
        if minimum is not None and value < minimum:
            self.fail(key, f"a number >= {minimum}", value, fix)
        if maximum is not None and value > maximum:
            self.fail(key, f"a number <= {maximum}", value, fix)
        return value

    def integer(self, value, key: str, fix: str, minimum=None) -> int:
        """``value`` as an int >= minimum."""
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, "an integer", value, fix)
        if minimum is not None and value < minimum:
            self.fail(key, f"an integer >= {minimum}", value, fix)
        return int(value)

    def string(self, value, key: str, fix: str, choices=None) -> str:
        """``value`` as a non-empty string, optionally one of ``choices``."""
        if not isinstance(value, str) or not value:
            self.fail(key, "a non-empty string", value, fix)
        if choices is not None and value not in choices:
            self.fail(key, f"one of {', '.join(choices)}", value, fix)
        return value

    def vector(self, value, key: str, length: int, fix: str) -> tuple:
        """``value`` as a tuple of ``length`` floats."""
        if not isinstance(value, (list, tuple)) or len(value) != length:
            self.fail(key, f"a list of {length} numbers", value, fix)
        return tuple(self.number(v, f"{key}[{i}]", fix) for i, v in enumerate(value))

    def sequence(self, value, key: str, fix: str, allow_empty: bool = True) -> list:
        """``value`` as a list."""
        if not isinstance(value, list) or (not allow_empty and not value):
            self.fail(key, "a list" + ("" if allow_empty else " with at least one entry"), value, fix)
        return value

    def mapping(self, value, key: str, fix: str, allowed_keys=None) -> dict:
        """``value`` as a dict whose keys are all in ``allowed_keys`` (typos are errors)."""
        if not isinstance(value, dict):
            self.fail(key, "a mapping", value, fix)
        if allowed_keys is not None:
            for name in value:
                if name not in allowed_keys:
                    self.fail(_join(key, str(name)), f"one of the keys {', '.join(allowed_keys)}",
                              name, "remove or rename the key (typo?)")
        return value


def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key
