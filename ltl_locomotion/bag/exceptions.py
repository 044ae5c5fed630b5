"""Exceptions of ltl_locomotion.bag; every message names the offending value, the rule and the fix."""


class BagError(Exception):
    """Base class of every error raised by ltl_locomotion.bag."""


class BagFileError(BagError):
    """A bag path that cannot be read as an MCAP file (missing, unreadable, wrong magic)."""

    def __init__(self, path: str, reason: str, fix: str):
        self.path = path
        self.reason = reason
        self.fix = fix
        super().__init__(f"bag '{path}': {reason}; {fix}")


class MessageDefinitionNotFoundError(BagError):
    """No .msg source for a message type in any share/ directory searched."""

    def __init__(self, type_name: str, searched_directories: list):
        self.type_name = type_name
        self.searched_directories = list(searched_directories)
        super().__init__(
            f"message type '{type_name}': no .msg definition found under "
            f"{', '.join(self.searched_directories) or '(no share directories)'}; "
            "install the interface package that provides it (its share/<pkg>/msg/ must exist)"
        )


class InvalidTypeNameError(BagError):
    """A message type name that is not of the form pkg/msg/Type."""

    def __init__(self, type_name: str):
        self.type_name = type_name
        super().__init__(
            f"message type '{type_name}' is not of the form 'pkg/msg/Type'; "
            "use the full ROS 2 type name, e.g. 'sensor_msgs/msg/JointState'"
        )


class QosProfileError(BagError):
    """An offered_qos_profiles YAML string that cannot be parsed."""

    def __init__(self, topic: str, text: str, reason: str):
        self.topic = topic
        self.text = text
        self.reason = reason
        super().__init__(
            f"offered_qos_profiles of topic '{topic}': {reason}; expected the rosbag2 YAML list "
            "of profiles with history/depth/reliability/durability keys"
        )


class PlaybackArgumentError(BagError):
    """A replay or record command-line value that breaks its rule."""

    def __init__(self, option: str, value: str, rule: str, fix: str):
        self.option = option
        self.value = value
        self.rule = rule
        self.fix = fix
        super().__init__(f"{option} '{value}': {rule}; {fix}")


class WriterClosedError(BagError):
    """A write on a bag writer after finish()."""

    def __init__(self, path: str):
        self.path = path
        super().__init__(f"bag '{path}' was already finished; open a new BagWriter to write more")
