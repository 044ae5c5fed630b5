"""Exceptions of the ltl_locomotion tools. Every error they raise derives from LtlLocomotionError."""


class LtlLocomotionError(Exception):
    """Base class of all ltl_locomotion tool errors (launcher, task sender, report)."""


class ConfigPathError(LtlLocomotionError):
    """A named environment or parameter file does not exist.

    Attributes:
        name: the name or path the user gave.
        searched: the paths that were tried, in order.
    """

    def __init__(self, name: str, searched: list):
        self.name = name
        self.searched = list(searched)
        tried = ", ".join(str(path) for path in self.searched)
        super().__init__(
            f"no file for {name!r}: tried {tried}; fix: pass an existing path or one of the names "
            "in config/environments without the .yaml suffix"
        )


class BagContentError(LtlLocomotionError):
    """A bag lacks what an offline report needs.

    Attributes:
        bag_path: the bag that was read.
        missing: what was expected and not found.
    """

    def __init__(self, bag_path: str, missing: str):
        self.bag_path = bag_path
        self.missing = missing
        super().__init__(
            f"bag {bag_path} has no {missing}; fix: record the whole graph with "
            "`ltl_launch --record PATH.mcap` (it records every topic)"
        )
