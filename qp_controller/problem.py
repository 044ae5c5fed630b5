"""The QP of eq. (15) as plain data, and the layout of its decision vector.

min 1/2 x^T H x + g^T x  s.t.  A x = b,  l <= C x <= u, with
x = (q̈ [nv], λ_left [3], λ_right [3], τ [na], η_left [3], η_right [3]).
The foot slacks η are the η_st / η_sw of eq. (15d, 15e): a foot in stance has its slack weighted
by w_st, a swinging foot by w_sw.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class VariableLayout:
    """Slices of the decision vector for a robot with ``nv`` velocities and ``na`` actuated joints."""

    nv: int
    na: int

    @property
    def accelerations(self) -> slice:
        return slice(0, self.nv)

    def force(self, foot_index: int) -> slice:
        start = self.nv + 3 * foot_index
        return slice(start, start + 3)

    @property
    def torques(self) -> slice:
        start = self.nv + 6
        return slice(start, start + self.na)

    def slack(self, foot_index: int) -> slice:
        start = self.nv + 6 + self.na + 3 * foot_index
        return slice(start, start + 3)

    @property
    def size(self) -> int:
        return self.nv + 6 + self.na + 6


@dataclass(frozen=True)
class QpProblem:
    """A dense convex QP (ProxSuite's form; ``lower``/``upper`` are its l and u). Arrays are read-only once built."""

    layout: VariableLayout
    H: np.ndarray
    g: np.ndarray
    A: np.ndarray
    b: np.ndarray
    C: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    def __post_init__(self) -> None:
        for array in (self.H, self.g, self.A, self.b, self.C, self.lower, self.upper):
            array.setflags(write=False)


@dataclass(frozen=True)
class CostTerm:
    """weight * || J x - target ||^2 over the full decision vector (J is rows x n)."""

    name: str
    jacobian: np.ndarray
    target: np.ndarray
    weight: float | np.ndarray


@dataclass(frozen=True)
class EqualityRows:
    """A x = b rows."""

    name: str
    A: np.ndarray
    b: np.ndarray


@dataclass(frozen=True)
class InequalityRows:
    """lower <= C x <= upper rows (ProxSuite's l and u)."""

    name: str
    C: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
