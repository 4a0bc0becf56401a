"""Frame time (CONVENTIONS.md "Time"): the default rate, how many frames a change makes, when a frame is.

Pure Python, no numpy: the data models import it for the timeline's default fps.
"""

from __future__ import annotations

#: Frames per second where a timeline or the command line names none: the paper's 24.
DEFAULT_FPS = 24.0


def frame_count(seconds: float, fps: float) -> int:
    """Frames a change of ``seconds`` makes at ``fps`` (at least one): round(seconds * fps)."""
    return max(1, int(round(seconds * fps)))


def frame_time(index: int, fps: float) -> float:
    """Seconds of frame ``index`` (0-based): index / fps, so frame 0, the start state, is at t = 0."""
    return index / fps
