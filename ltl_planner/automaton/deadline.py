"""The wall-clock bound of one translation, checked in every phase (parse to minimisation).

Every loop of the translation whose length grows with the input polls
:meth:`Deadline.check` often enough (a few milliseconds of work apart, see
:data:`CHECK_STRIDE`) that ``translate(f, timeout_s=T)`` returns or raises within
``T + 0.1`` s even when the process gets only part of a CPU.
"""

import time
from dataclasses import dataclass, field

from ltl_planner.automaton.exceptions import TranslationLimitError

CHECK_STRIDE = 256
"""Units of work (characters, nodes, BDD steps) between two clock reads in the hot loops:
far below the time bound's resolution, and rare enough that the clock reads cost next to
nothing; reading it every unit would cost more than the unit."""


@dataclass
class Deadline:
    """A ``time.monotonic()`` instant after which the translation raises.

    Attributes:
        formula: the LTL text, for the message of the limit error.
        timeout_s: the bound in seconds, as given to ``translate``.
        expires_at: ``time.monotonic()`` value [s] at which the bound is reached.
    """

    formula: str
    timeout_s: float
    expires_at: float = field(default=0.0)

    @classmethod
    def starting_now(cls, formula: str, timeout_s: float) -> "Deadline":
        """The deadline ``timeout_s`` seconds from now."""
        return cls(formula, timeout_s, time.monotonic() + timeout_s)

    def check(self, phase: str = "translation") -> None:
        """Raise TranslationLimitError if the deadline has passed.

        Args:
            phase: what was running, named in the message (``"parsing"``,
                ``"exploration"``, ``"minimisation"``, ...).
        """
        if time.monotonic() > self.expires_at:
            raise TranslationLimitError(
                self.formula,
                "seconds of translation",
                round(self.timeout_s, 3),
                round(self.timeout_s, 3),
                f"the time bound ran out during {phase}; simplify the task, or pass a "
                "larger timeout_s to translate()",
            )
