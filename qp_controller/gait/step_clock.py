"""The step clock: which support phase the gait is in, since when, and which footstep comes next.

In qp_controller.gait because it is the gait's timing, beside the other per-step pieces
(step_swing, touchdown, step_adaptation), and like them it knows no robot and no solver.

The phases and their order (paper Sec. VI; the times t_k are the plan's touchdown times):

    stop ──stop_ticks──> double support ──t >= footsteps[1].touchdown_time_s──> single support
    single support ──touchdown of the swing foot──> single support on the other foot
                                                    (or double support for ``step_double_support_s``,
                                                    then single support; or done after the last step)

Times are the plan's clock [s] (0: the end of the stop state). The clock is a frozen value: each
transition returns a new StepClock, so a tick's references can be computed from one clock and a
test can check the phase sequence without a robot.
"""

from dataclasses import dataclass, replace

from qp_controller import diagnostics as diag
from qp_controller.plan import FEET, Footstep

#: The phases in which one foot swings.
WALKING_PHASES = (diag.PHASE_SINGLE_SUPPORT_LEFT, diag.PHASE_SINGLE_SUPPORT_RIGHT)


def single_support_phase(stance_foot: str) -> str:
    """The single-support phase name of standing on ``stance_foot`` (a name in FEET)."""
    return diag.PHASE_SINGLE_SUPPORT_LEFT if stance_foot == FEET[0] else diag.PHASE_SINGLE_SUPPORT_RIGHT


def other_foot(foot: str) -> str:
    """The foot of FEET that is not ``foot``."""
    return FEET[1] if foot == FEET[0] else FEET[0]


@dataclass(frozen=True)
class StepClock:
    """Phase and timing of the gait.

    phase: one of the PHASE_* names of qp_controller.diagnostics.
    stance_foot: the foot on the ground in single support; in double support the one that landed last.
    step_index: index of the footstep the swing foot is heading for (2 at the start: footsteps[0]
        and [1] are the initial contacts) [-].
    step_start_s: plan time the current step began: the touchdown that ended the previous one [s].
    lift_off_s: plan time the swing foot left the ground (after the step's double support, if any) [s].
    double_support_until_s: plan time the double support between two steps ends [s].
    duration_override_s: the step's duration after step-timing adaptation, None when not shortened [s].
    stop_ticks_left: ticks of the stop state still to hold; -1 after stop(): held until reset [-].
    """

    phase: str
    stance_foot: str
    step_index: int = 2
    step_start_s: float = 0.0
    lift_off_s: float = 0.0
    double_support_until_s: float = 0.0
    duration_override_s: float | None = None
    stop_ticks_left: int = 0

    # ------------------------------------------------------------------ reading the clock
    @property
    def swing_foot(self) -> str:
        """The foot that is not the stance foot (the swinging one in single support)."""
        return other_foot(self.stance_foot)

    @property
    def in_single_support(self) -> bool:
        """True in either single-support phase."""
        return self.phase in WALKING_PHASES

    @property
    def between_steps(self) -> bool:
        """True in a double support between two steps (not the initial one)."""
        return self.phase == diag.PHASE_DOUBLE_SUPPORT and self.step_index > 2

    def step_duration_s(self, footsteps: tuple[Footstep, ...]) -> float:
        """Duration of the current step t_{k} - t_{k-1}, shortened by step-timing adaptation [s]."""
        k = self.step_index
        planned = footsteps[k].touchdown_time_s - footsteps[k - 1].touchdown_time_s
        return planned if self.duration_override_s is None else min(planned, self.duration_override_s)

    def duration_after_s(self, footsteps: tuple[Footstep, ...], k: int) -> float:
        """Planned duration of the step after footstep ``k`` lands; the current step's when ``k`` is the last [s]."""
        if k + 1 < len(footsteps):
            return footsteps[k + 1].touchdown_time_s - footsteps[k].touchdown_time_s
        return self.step_duration_s(footsteps)

    def step_fraction(self, footsteps: tuple[Footstep, ...], time_s: float) -> float:
        """Elapsed fraction of the current step at plan time ``time_s`` [s] (1 at the scheduled touchdown) [-]."""
        return (time_s - self.step_start_s) / self.step_duration_s(footsteps)

    def heading_rad(self, footsteps: tuple[Footstep, ...], time_s: float) -> float:
        """Base heading reference at plan time ``time_s`` [s]: in single support blended linearly from
        the stance footstep's heading to the target's over the step; in double support the heading of
        the footstep before the target; otherwise (done) the last footstep's [rad]."""
        k = min(self.step_index, len(footsteps) - 1)
        if self.phase in WALKING_PHASES:
            blend = unit_clamp((time_s - self.step_start_s) / self.step_duration_s(footsteps))
            return footsteps[k - 1].heading_rad + blend * (footsteps[k].heading_rad - footsteps[k - 1].heading_rad)
        if self.phase == diag.PHASE_DOUBLE_SUPPORT:
            return footsteps[min(k, len(footsteps) - 1) - 1].heading_rad
        return footsteps[-1].heading_rad

    def lift_off_due(self, footsteps: tuple[Footstep, ...], time_s: float) -> bool:
        """True when a double support ends at plan time ``time_s`` [s]: the initial one at
        footsteps[1]'s touchdown time, one between steps at ``double_support_until_s``."""
        if self.phase != diag.PHASE_DOUBLE_SUPPORT:
            return False
        if self.step_index == 2:
            return time_s >= footsteps[1].touchdown_time_s
        return time_s >= self.double_support_until_s

    # ------------------------------------------------------------------ transitions
    def stop_ticked(self) -> "StepClock":
        """One tick of the stop state: the count goes down, and at 0 the initial double support
        begins. Any other phase (and the stop after stop(), count -1) is returned unchanged."""
        if self.phase != diag.PHASE_STOP or self.stop_ticks_left < 0:
            return self
        left = self.stop_ticks_left - 1 if self.stop_ticks_left > 0 else 0
        if left == 0:
            return replace(self, phase=diag.PHASE_DOUBLE_SUPPORT, stop_ticks_left=0)
        return replace(self, stop_ticks_left=left)

    def stopped(self) -> "StepClock":
        """The stop state, held until the controller is reset."""
        return replace(self, phase=diag.PHASE_STOP, stop_ticks_left=-1)

    def fallen(self) -> "StepClock":
        """The fallen state (the safe command from now on)."""
        return replace(self, phase=diag.PHASE_FALLEN)

    def lifted_off(self, time_s: float, keep_step_start: bool = False) -> "StepClock":
        """Single support on the stance foot from plan time ``time_s`` [s]. ``keep_step_start``: the
        step began at the touchdown before a double support, so its start and adapted duration stay."""
        if keep_step_start:
            return replace(self, phase=single_support_phase(self.stance_foot), lift_off_s=time_s)
        return replace(self, phase=single_support_phase(self.stance_foot), step_start_s=time_s,
                       duration_override_s=None, lift_off_s=time_s)

    def touched_down(self, time_s: float, foot: str, footstep_count: int, double_support_s: float) -> "StepClock":
        """The swing ``foot`` landed at plan time ``time_s`` [s]: it becomes the stance foot, the next
        step begins, heading for the following footstep. After the last of ``footstep_count`` footsteps
        the gait is done; with ``double_support_s`` > 0 [s] both feet stay down that long; otherwise
        the other foot lifts off at once."""
        clock = replace(self, stance_foot=foot, step_start_s=time_s, step_index=self.step_index + 1)
        if clock.step_index >= footstep_count:
            return replace(clock, phase=diag.PHASE_DONE)
        if double_support_s > 0.0:
            # Both feet on the ground for a moment: friction at two points is the only way a point-footed
            # biped can change its yaw momentum (single support conserves it), and it absorbs the impact.
            return replace(clock, phase=diag.PHASE_DOUBLE_SUPPORT, double_support_until_s=time_s + double_support_s,
                           duration_override_s=None)
        return clock.lifted_off(time_s)

    def shortened(self, duration_override_s: float) -> "StepClock":
        """The current step with its duration adapted to ``duration_override_s`` [s] (step_duration_s
        never exceeds the planned duration)."""
        return replace(self, duration_override_s=duration_override_s)


def stopped_clock(footsteps: tuple[Footstep, ...], stop_ticks: int) -> StepClock:
    """The clock at reset: the stop state for ``stop_ticks`` ticks, standing on footsteps[1].foot."""
    return StepClock(phase=diag.PHASE_STOP, stance_foot=footsteps[1].foot, stop_ticks_left=stop_ticks)


def unit_clamp(value: float) -> float:
    """``value`` limited to [0, 1] (plain Python: np.clip on a scalar is slow in the 1 kHz loop)."""
    return 0.0 if value < 0.0 else 1.0 if value > 1.0 else value
