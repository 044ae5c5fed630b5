"""Exceptions of ltl_planner. Every error raised by the planner derives from LtlPlannerError."""


class LtlPlannerError(Exception):
    """Base class of all ltl_planner errors."""
