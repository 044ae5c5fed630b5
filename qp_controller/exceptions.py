"""Exceptions of qp_controller. Every error raised by the controller derives from QpControllerError."""


class QpControllerError(Exception):
    """Base class of all qp_controller errors."""


class PlanError(QpControllerError):
    """A WalkingPlan is malformed (too few footsteps, non-increasing times, wrong foot order)."""


class PlanConversionError(PlanError):
    """The planner's messages cannot become a WalkingPlan; names the field and the fix."""


class StateError(QpControllerError):
    """The measured state handed to the controller is unusable (non-finite, missing joints)."""

    def __init__(self, what: str, value: object) -> None:
        self.what = what
        self.value = value
        super().__init__(f"{what} = {value!r} is not usable; the observation must be finite and name every joint")

