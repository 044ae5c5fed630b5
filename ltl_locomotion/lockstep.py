"""The simulator/controller lockstep on simulation time, as plain bookkeeping (no ROS).

Tick k of the simulator is stamped ``k * time_step_ns`` (integer nanoseconds, so stamps compare
exactly). The simulator publishes the state of tick k, then advances to k + 1 only with the
command stamped with tick k - d, where d is ``actuation_delay_ticks`` (never before tick 0: the
first d + 1 steps apply the command of tick 0). With d = 0 the command computed from tick k's state
is applied at once (the default); with d = 1 it is applied one tick later, as a real robot's bus
delivers it, and the simulator steps tick k (physics, 0.25-1 ms) while the controller computes the
command of tick k (docs/graph.md): the two processes overlap instead of taking turns. Either way the command
of each tick is a fixed one, so the walk does not depend on the machine's load. If it does not come
within ``command_timeout_s`` of wall time, the last command is held for one tick (the documented
safe command: the controller's last torques, zero before the first one) and the miss is counted;
``max_consecutive_missed_commands`` misses in a row mean the controller has stopped answering and
the run ends as a named failure (ControllerSilentError) instead of hanging.
"""

import time
from collections import deque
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


class LockstepConfigError(LtlLocomotionError):
    """A lockstep setting out of range.

    Attributes:
        name: the setting.
        value: the value given.
    """

    def __init__(self, name: str, value, rule: str):
        self.name = name
        self.value = value
        super().__init__(f"{name} = {value!r}: {rule}")


# The actuation delay sim_node (parameter actuation_delay_ticks) and ltl_walk apply by default [ticks].
# 0: the controller's gains are tuned without a delay, and with one tick stairs4 falls (a shank on a
# tread edge) while env1 phi1's legs come 10.5 mm from the terrain instead of 24 (docs/graph.md).
ACTUATION_DELAY_TICKS = 0


@dataclass(frozen=True)
class LockstepConfig:
    """Lockstep settings.

    Attributes:
        time_step_ns: simulated duration of one tick [ns] (1 kHz: 1_000_000).
        command_timeout_s: wall-clock wait for the command of one tick [s].
        max_consecutive_missed_commands: misses in a row that end the run [-].
        actuation_delay_ticks: ticks between the state a command answers and the tick that
            applies it [ticks] (module docstring).
    """

    time_step_ns: int = 1_000_000
    command_timeout_s: float = 0.05
    max_consecutive_missed_commands: int = 200
    actuation_delay_ticks: int = 0

    def __post_init__(self) -> None:
        if self.actuation_delay_ticks < 0:
            raise LockstepConfigError(
                "actuation_delay_ticks", self.actuation_delay_ticks,
                "a command cannot act before the state it answers; fix: give 0 (applied on the tick it "
                "answers, the default) or 1 (one tick later)",
            )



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

    def command_tick(self) -> int:
        """The tick whose command the current tick applies: ``tick - actuation_delay_ticks``, at least 0."""
        return max(self.tick - self.config.actuation_delay_ticks, 0)

    def command_stamp_ns(self) -> int:
        """The stamp of the command the current tick waits for and applies [ns]."""
        return self.stamp_ns(self.command_tick())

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


class CommandQueue:
    """Commands received ahead of the tick that applies them, by stamp [ns].

    With an actuation delay the command of tick k may arrive while the simulator still waits for
    that of tick k - 1 (DDS does not reorder one writer's samples, but a take may return both);
    it is kept until its tick. Stamps older than the one a tick waits for answer ticks already
    held on the last command: late, not lost, and dropped.
    """

    def __init__(self) -> None:
        self._by_stamp_ns: dict = {}

    def add(self, stamp_ns: int, command) -> None:
        """Keep ``command``, stamped ``stamp_ns`` [ns] (a later one with the same stamp replaces it)."""
        self._by_stamp_ns[stamp_ns] = command

    def take(self, stamp_ns: int):
        """The command stamped ``stamp_ns`` [ns], or None; drops every older one.

        The command itself is kept: with a delay of d ticks, ticks 0 to d all apply tick 0's.
        """
        for older_ns in [s for s in self._by_stamp_ns if s < stamp_ns]:
            del self._by_stamp_ns[older_ns]
        return self._by_stamp_ns.get(stamp_ns)

    def __len__(self) -> int:
        return len(self._by_stamp_ns)


class ActuationDelayLine:
    """The in-process form of the lockstep's actuation delay (ltl_walk, which has no simulator node).

    ``apply(command_k)`` is called once per tick k with the command computed from tick k's state and
    returns the command tick k applies: that of tick ``max(k - delay_ticks, 0)``, as sim_node does.
    """

    def __init__(self, delay_ticks: int):
        LockstepConfig(actuation_delay_ticks=delay_ticks)  # the same range check
        self._line = deque(maxlen=delay_ticks + 1)

    def apply(self, command):
        """The command to apply on this tick, given the one just computed."""
        self._line.append(command)
        return self._line[0]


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
