"""Keyboard controls of the replay, as ``ros2 bag play`` has them, when stdin is a terminal.

Space pauses and resumes; the right arrow plays the next message while paused. The terminal
is put in non-canonical, no-echo mode (ISIG kept, so Ctrl-C still interrupts) and restored on
exit, also after an exception.
"""

import os
import select
import sys
import termios
from typing import List, Optional

PAUSE_TOGGLE = "pause_toggle"
PLAY_NEXT = "play_next"
RIGHT_ARROW = b"\x1b[C"


def decode_keys(data: bytes) -> List[str]:
    """Translate raw terminal bytes into replay commands (unknown keys ignored)."""
    commands = []
    index = 0
    while index < len(data):
        if data[index : index + 3] == RIGHT_ARROW:
            commands.append(PLAY_NEXT)
            index += 3
            continue
        if data[index : index + 1] == b" ":
            commands.append(PAUSE_TOGGLE)
        index += 1
    return commands


class TerminalKeyboard:
    """Context manager reading replay commands from a TTY; inert when stdin is not one."""

    def __init__(self, stream=None):
        self._stream = stream if stream is not None else sys.stdin
        self._saved: Optional[list] = None
        self._fd: Optional[int] = None

    @property
    def active(self) -> bool:
        """True when the terminal is in key mode."""
        return self._saved is not None

    def __enter__(self) -> "TerminalKeyboard":
        try:
            fd = self._stream.fileno()
        except (AttributeError, ValueError, OSError):
            return self
        if not os.isatty(fd):
            return self
        self._fd = fd
        self._saved = termios.tcgetattr(fd)
        mode = termios.tcgetattr(fd)
        mode[3] &= ~(termios.ICANON | termios.ECHO)  # lflags: keys one by one, unechoed
        mode[6][termios.VMIN] = 0
        mode[6][termios.VTIME] = 0
        termios.tcsetattr(fd, termios.TCSANOW, mode)
        return self

    def __exit__(self, *exc) -> None:
        if self._saved is not None:
            termios.tcsetattr(self._fd, termios.TCSADRAIN, self._saved)
            self._saved = None

    def poll(self, timeout_s: float) -> List[str]:
        """Commands typed within ``timeout_s``; without a TTY, just the wait."""
        if self._saved is None:
            if timeout_s > 0:
                select.select([], [], [], timeout_s)
            return []
        readable, _, _ = select.select([self._fd], [], [], max(timeout_s, 0.0))
        if not readable:
            return []
        return decode_keys(os.read(self._fd, 64))
