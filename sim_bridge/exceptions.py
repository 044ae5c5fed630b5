"""Exceptions of sim_bridge. Every error raised by the simulator bridge derives from SimBridgeError."""


class SimBridgeError(Exception):
    """Base class of all sim_bridge errors."""


class RobotModelError(SimBridgeError):
    """The URDF does not match what the backend expects (missing joint or link name)."""

    def __init__(self, urdf_path: str, missing: str, available: list[str]) -> None:
        self.urdf_path = urdf_path
        self.missing = missing
        self.available = available
        super().__init__(
            f"{urdf_path}: name '{missing}' not found among {sorted(available)}; "
            "fix the URDF or the joint/foot names passed to the backend"
        )


class TerrainError(SimBridgeError):
    """A terrain description is invalid (non-positive box size, unknown kind)."""


class BackendClosedError(SimBridgeError):
    """step() or reset() was called after close()."""

    def __init__(self) -> None:
        super().__init__("the simulator backend is closed; create a new backend instead of reusing it")
