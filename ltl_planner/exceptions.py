"""Exceptions of ltl_planner. Every error raised by the planner derives from LtlPlannerError."""


class LtlPlannerError(Exception):
    """Base class of all ltl_planner errors."""


class ConfigError(LtlPlannerError):
    """A YAML file (environment, keyframe rules, tasks) does not match its schema.

    Attributes:
        path: the file that was read.
        key: dotted key path of the offending entry (``regions[2].box.min``).
        expected: what the schema wants there.
        value: what was found.
        fix: what to change.
    """

    def __init__(self, path, key: str, expected: str, value, fix: str):
        self.path = str(path)
        self.key = key
        self.expected = expected
        self.value = value
        self.fix = fix
        super().__init__(
            f"{self.path}: key '{key}': expected {expected}, got {value!r}. Fix: {fix}"
        )


class EnvironmentConfigError(ConfigError):
    """An environment file (config/environments/*.yaml) is invalid."""


class FootholdConfigError(ConfigError):
    """A foothold model section (ltl_planner.environment.footholds, e.g. in
    config/params/planner_node.yaml) is invalid."""


class KeyframeRuleConfigError(ConfigError):
    """A keyframe rule file (config/keyframe_rules/*.yaml) is invalid."""


class KeyframeRuleError(LtlPlannerError):
    """The keyframe rules (Sec. III-C) select no keyframe set, or two rules conflict, at a state.

    Attributes:
        position_xy: world position (x, y) [m] of the CoM where the rules were evaluated.
        actions: environment actions true there (eq. 6).
        rules: names of the rules involved (empty when none fired).
    """

    def __init__(self, message: str, position_xy, actions, rules):
        self.position_xy = tuple(float(v) for v in position_xy)
        self.actions = frozenset(actions)
        self.rules = tuple(rules)
        super().__init__(message)


class PrimitiveError(LtlPlannerError):
    """A keyframe admits no motion primitive (Sec. IV): the two pendulum orbits do not intersect.

    Attributes:
        keyframe: the offending keyframe values.
    """

    def __init__(self, message: str, keyframe):
        self.keyframe = keyframe
        super().__init__(message)


class UnknownPropositionError(LtlPlannerError):
    """The task formula names propositions the environment does not define.

    Attributes:
        unknown: propositions of the formula missing from the environment.
        known: propositions the environment defines.
    """

    def __init__(self, unknown, known, environment_name: str = ""):
        self.unknown = tuple(sorted(unknown))
        self.known = tuple(sorted(known))
        where = f" of environment '{environment_name}'" if environment_name else ""
        super().__init__(
            f"unknown proposition(s) {', '.join(self.unknown)} in the task; the propositions"
            f"{where} are: {', '.join(self.known)}. Fix: use one of those names or add a region "
            f"with that 'prop' (or list it under 'propositions') in the environment file."
        )


class PlannerUsageError(LtlPlannerError):
    """plan() was called with an invalid argument (unknown scenario or heuristic, bad budget)."""
