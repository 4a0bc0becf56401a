"""Timeline playback for the viewer: which frame shows, playing or paused, looping; no GL.

The clock is wall time: :meth:`Playback.advance` moves on by as many whole frames at ``fps`` as have
passed since the last call, so a slow draw drops frames instead of slowing the animation.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

#: One frame to play: vertices (V, 3) float32 cm, and the AU intensities {"AU12": 0.8, "L6": 0.4, ...}.
PlayFrame = tuple[np.ndarray, dict[str, float]]


class Playback:
    """The frame index over ``frames`` at ``fps``; ``loop`` wraps at the ends, else clamps and stops."""

    def __init__(self, frames: Sequence[PlayFrame], fps: float, loop: bool = True, playing: bool = False):
        if not frames:
            raise ValueError("playback needs at least one frame")
        self.frames = list(frames)
        self.fps = float(fps) or 24.0
        self.loop = loop
        self.index = 0
        self.playing = playing and len(self.frames) > 1
        self._clock = 0.0  # seconds not yet turned into frames
        self._last_time: float | None = None

    @property
    def frame_count(self) -> int:
        return len(self.frames)

    @property
    def current(self) -> PlayFrame:
        return self.frames[self.index]

    def play(self) -> None:
        """Play from the current frame (a single frame cannot play); the clock restarts."""
        self.playing = len(self.frames) > 1
        self._last_time = None

    def pause(self) -> None:
        self.playing = False

    def seek(self, index: int) -> None:
        """Show frame ``index``: wrapped when looping, else clamped to the first/last frame."""
        n = len(self.frames)
        self.index = int(index) % n if self.loop else int(np.clip(index, 0, n - 1))

    def advance(self, now: float) -> bool:
        """Move on to the frame due at time ``now`` (seconds, any monotonic clock); True if it moved."""
        moved = False
        if self.playing:
            if self._last_time is not None:
                self._clock += now - self._last_time
            step = int(self._clock * self.fps)
            if step:
                self._clock -= step / self.fps
                nxt = self.index + step
                if nxt >= len(self.frames) and not self.loop:
                    nxt = len(self.frames) - 1
                    self.playing = False
                self.seek(nxt)
                moved = True
        self._last_time = now
        return moved
