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


class QpSolveError(QpControllerError):
    """ProxSuite returned no usable solution. Carries the problem and the translated status."""

    def __init__(self, status: str, iterations: int, problem: object) -> None:
        self.status = status
        self.iterations = iterations
        self.problem = problem
        super().__init__(
            f"QP not solved: status '{status}' after {iterations} iterations; "
            "the controller falls back to its safe command"
        )
