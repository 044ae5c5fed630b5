"""Pure timing and selection of a replay, mirroring ``ros2 bag play``.

Bag time is the recorded log time [ns]. The playback clock maps bag time to wall time
[monotonic s] with a rate and pauses: ``wall = wall_anchor + (bag - bag_anchor) / rate``,
re-anchored on every resume or step so a pause shifts everything that follows.
"""

import re
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

from ltl_locomotion.bag.exceptions import PlaybackArgumentError
from ltl_locomotion.bag.reader import RawBagMessage


@dataclass(frozen=True)
class PlaybackOptions:
    """rate: bag seconds per wall second [-]; clock_hz: /clock rate, None = no /clock [Hz];
    start_offset_s: bag time skipped from the start [s]; playback_duration_s: bag time played
    from there, None = to the end [s]; remaps: topic in the bag -> topic published."""

    rate: float = 1.0
    loop: bool = False
    topics: Tuple[str, ...] = ()
    exclude_regex: Optional[str] = None
    clock_hz: Optional[float] = None
    start_offset_s: float = 0.0
    start_paused: bool = False
    playback_duration_s: Optional[float] = None
    delay_s: float = 0.0
    remaps: Dict[str, str] = field(default_factory=dict)


def parse_remap(value: str) -> Tuple[str, str]:
    """Parse ``FROM:=TO`` into absolute topic names."""
    if value.count(":=") != 1:
        raise PlaybackArgumentError("--remap", value, "must be FROM:=TO with exactly one ':='",
                                    "e.g. --remap /joint_states:=/replay/joint_states")
    source, target = (part.strip() for part in value.split(":="))
    for name in (source, target):
        if not re.fullmatch(r"/?[A-Za-z_~][A-Za-z0-9_/~{}]*", name) or "//" in name or name.endswith("/"):
            raise PlaybackArgumentError(
                "--remap", value, f"'{name}' is not a valid topic name",
                "use names like /plan/footsteps (letters, digits, _ and /)"
            )
    return ("/" + source.lstrip("/"), "/" + target.lstrip("/"))


def compile_exclude_regex(value: Optional[str]) -> Optional["re.Pattern"]:
    """Compile --exclude-topics, naming the pattern on error."""
    if value is None:
        return None
    try:
        return re.compile(value)
    except re.error as error:
        raise PlaybackArgumentError(
            "--exclude-topics", value, f"is not a valid regular expression ({error})",
            "quote it and fix the pattern, e.g. '^/viz/'"
        ) from error


def check_options(options: PlaybackOptions) -> None:
    """Reject values ros2 bag play would reject, naming the option."""
    if not options.rate > 0.0:
        raise PlaybackArgumentError("--rate", str(options.rate), "must be > 0", "e.g. --rate 0.5 for half speed")
    if options.clock_hz is not None and not options.clock_hz > 0.0:
        raise PlaybackArgumentError("--clock", str(options.clock_hz), "must be > 0 Hz", "e.g. --clock 100")
    if options.start_offset_s < 0.0:
        raise PlaybackArgumentError("--start-offset", str(options.start_offset_s), "must be >= 0 s",
                                    "give seconds from the bag start")
    if options.playback_duration_s is not None and not options.playback_duration_s > 0.0:
        raise PlaybackArgumentError("--playback-duration", str(options.playback_duration_s), "must be > 0 s",
                                    "omit it to play to the end")
    if options.delay_s < 0.0:
        raise PlaybackArgumentError("--delay", str(options.delay_s), "must be >= 0 s",
                                    "give seconds to wait before playing")
    compile_exclude_regex(options.exclude_regex)


def topic_selected(topic: str, options: PlaybackOptions) -> bool:
    """True when ``topic`` passes --topics and --exclude-topics."""
    if options.topics and topic not in options.topics:
        return False
    pattern = compile_exclude_regex(options.exclude_regex)
    return not (pattern and pattern.search(topic))


def select_messages(messages: Iterable[RawBagMessage], options: PlaybackOptions) -> Tuple[List[RawBagMessage], int]:
    """The messages to play, in log-time order (stable), and the bag start time [ns].

    The window starts start_offset_s after the first message of the whole bag and lasts
    playback_duration_s, as in ros2 bag play.
    """
    ordered = sorted(messages, key=lambda message: message.log_time_ns)
    if not ordered:
        return [], 0
    bag_start_ns = ordered[0].log_time_ns
    window_start_ns = bag_start_ns + int(options.start_offset_s * 1e9)
    window_end_ns = None
    if options.playback_duration_s is not None:
        window_end_ns = window_start_ns + int(options.playback_duration_s * 1e9)
    selected = [
        message
        for message in ordered
        if message.log_time_ns >= window_start_ns
        and (window_end_ns is None or message.log_time_ns <= window_end_ns)
        and topic_selected(message.topic, options)
    ]
    return selected, window_start_ns


class PlaybackClock:
    """Bag time <-> wall time under a rate, with pause, resume and single steps."""

    def __init__(self, rate: float, bag_anchor_ns: int, wall_anchor_s: float, paused: bool = False):
        self.rate = rate
        self._bag_anchor_ns = bag_anchor_ns
        self._wall_anchor_s = wall_anchor_s
        self.paused = paused

    def bag_time_ns(self, wall_now_s: float) -> int:
        """The bag time being played at ``wall_now_s`` (frozen while paused)."""
        if self.paused:
            return self._bag_anchor_ns
        return self._bag_anchor_ns + int((wall_now_s - self._wall_anchor_s) * self.rate * 1e9)

    def wall_time_s(self, bag_time_ns: int) -> float:
        """When (monotonic [s]) the message stamped ``bag_time_ns`` is due; inf while paused."""
        if self.paused:
            return float("inf")
        return self._wall_anchor_s + (bag_time_ns - self._bag_anchor_ns) / (self.rate * 1e9)

    def pause(self, wall_now_s: float) -> None:
        """Freeze bag time at its current value."""
        if not self.paused:
            self._bag_anchor_ns = self.bag_time_ns(wall_now_s)
            self.paused = True

    def resume(self, wall_now_s: float) -> None:
        """Continue from the frozen bag time."""
        if self.paused:
            self._wall_anchor_s = wall_now_s
            self.paused = False

    def jump_to(self, bag_time_ns: int, wall_now_s: float) -> None:
        """Set the current bag time (a step while paused, or the start of a loop)."""
        self._bag_anchor_ns = bag_time_ns
        self._wall_anchor_s = wall_now_s


def remapped(topic: str, remaps: Dict[str, str]) -> str:
    """The topic a bag topic is published on."""
    return remaps.get(topic, topic)


def check_topics_exist(requested: Sequence[str], available: Iterable[str]) -> None:
    """Reject --topics naming a topic the bag lacks."""
    available = sorted(available)
    for topic in requested:
        if topic not in available:
            raise PlaybackArgumentError(
                "--topics", topic, "is not a topic of the bag", f"choose among {', '.join(available) or '(none)'}"
            )
