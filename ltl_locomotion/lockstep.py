"""The simulator/controller lockstep on simulation time, as plain bookkeeping (no ROS).

Tick k of the simulator is stamped ``k * time_step_ns`` (integer nanoseconds, so stamps compare
exactly). The simulator publishes the state of tick k, then advances to k + 1 only with the
command that answers tick k (its header.stamp is tick k's stamp). If that command does not come
within ``command_timeout_s`` of wall time, the last command is held for one tick (the documented
safe command: the controller's last torques, zero before the first one) and the miss is counted;
``max_consecutive_missed_commands`` misses in a row mean the controller has stopped answering and
the run ends as a named failure (ControllerSilentError) instead of hanging.
"""

import time
from dataclasses import dataclass

from ltl_locomotion.exceptions import LtlLocomotionError


class ControllerSilentError(LtlLocomotionError):
    """The controller missed too many consecutive ticks.

    Attributes:
        tick: the tick that was waiting.
        consecutive_misses: misses in a row.
        timeout_s: the per-tick wait [s].
    """

    def __init__(self, tick: int, consecutive_misses: int, timeout_s: float):
        self.tick = tick
        self.consecutive_misses = consecutive_misses
        self.timeout_s = timeout_s
        super().__init__(
            f"controller sent no command for {consecutive_misses} consecutive ticks (waited {timeout_s:g} s each, "
            f"last at tick {tick}); fix: check that controller_node runs and answers /joint_states, or raise "
            "max_consecutive_missed_commands"
        )


@dataclass(frozen=True)
class LockstepConfig:
    """Lockstep settings.

    Attributes:
        time_step_ns: simulated duration of one tick [ns] (1 kHz: 1_000_000).
        command_timeout_s: wall-clock wait for the command of one tick [s].
        max_consecutive_missed_commands: misses in a row that end the run [-].
    """

    time_step_ns: int = 1_000_000
    command_timeout_s: float = 0.05
    max_consecutive_missed_commands: int = 200


@dataclass
class Lockstep:
    """Tick counter and miss bookkeeping of the simulator side."""

    config: LockstepConfig
    tick: int = 0
    missed_commands: int = 0
    consecutive_misses: int = 0

    def stamp_ns(self, tick: int | None = None) -> int:
        """Simulation time of a tick (default: the current one) [ns]."""
        return (self.tick if tick is None else tick) * self.config.time_step_ns

    def answers_current_tick(self, command_stamp_ns: int) -> bool:
        """Whether a command stamped ``command_stamp_ns`` is the one the current tick waits for."""
        return command_stamp_ns == self.stamp_ns()

    def command_received(self) -> None:
        """The current tick got its command."""
        self.consecutive_misses = 0

    def command_missed(self) -> None:
        """The current tick timed out; raises ControllerSilentError past the consecutive limit."""
        self.missed_commands += 1
        self.consecutive_misses += 1
        if self.consecutive_misses >= self.config.max_consecutive_missed_commands:
            raise ControllerSilentError(self.tick, self.consecutive_misses, self.config.command_timeout_s)

    def advance(self) -> None:
        """The simulator stepped: move on to the next tick."""
        self.tick += 1


@dataclass
class RealTimeFactor:
    """Simulated time over wall-clock time, over the last report period."""

    time_step_s: float
    _last_wall_s: float | None = None
    _last_tick: int = 0
    value: float = float("nan")

    def update(self, tick: int, wall_s: float | None = None) -> float:
        """Update at ``tick`` and return the factor since the previous update."""
        now = time.perf_counter() if wall_s is None else wall_s
        if self._last_wall_s is not None and now > self._last_wall_s:
            self.value = (tick - self._last_tick) * self.time_step_s / (now - self._last_wall_s)
        self._last_wall_s = now
        self._last_tick = tick
        return self.value


@dataclass(frozen=True)
class RealTimePacer:
    """Paces the lockstep to the wall clock: tick k is stepped no earlier than its simulated time.

    time_step_s: simulated time per tick [s]; first_tick / first_wall_s: the tick and the
    ``time.perf_counter()`` reading [s] pacing starts from. The pacer only ever waits: a lockstep
    slower than real time runs as fast as it can.
    """

    time_step_s: float
    first_tick: int
    first_wall_s: float

    def wait_s(self, tick: int, now_wall_s: float) -> float:
        """Seconds to sleep before stepping ``tick`` at wall time ``now_wall_s`` (0 when late)."""
        return max(0.0, self.first_wall_s + (tick - self.first_tick) * self.time_step_s - now_wall_s)
