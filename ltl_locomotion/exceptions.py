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


class ParameterConfigError(LtlLocomotionError):
    """A node parameter (from a ROS parameter file or ``-p``) has the wrong type or value.

    Attributes:
        node_name: the node that declares it.
        name: the parameter name.
        expected: the type or rule it must satisfy.
        value: the value it was given.
        params_files: the ``--params-file`` paths the node was started with.
    """

    def __init__(self, node_name: str, name: str, expected: str, value, params_files: list, fix: str):
        self.node_name = node_name
        self.name = name
        self.expected = expected
        self.value = value
        self.params_files = list(params_files)
        # rclpy does not say which of the files or -p overrides set a value: name them all.
        source = ", ".join(self.params_files) + " (or a -p override)" if self.params_files else "the command line (-p)"
        super().__init__(
            f"{source}: key '{node_name}.ros__parameters.{name}': expected {expected}, got {value!r}; fix: {fix}"
        )


class DomainLeaseError(LtlLocomotionError):
    """No ROS domain could be leased (all held by other graphs), or a domain ID is out of range."""
