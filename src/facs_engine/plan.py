"""A sequence's frames as transitions between key AU states: what a timeline means in frames.

Frame 0 is the start state at t = 0. Each segment of a timeline then adds its N = round(t * fps) frames,
k = 1..N at times (frames before) + k / fps, the last exactly on the segment's end state, so segments
join without a repeated frame: a 1 s change at 24 fps makes 25 frames, 0..24. An expression or inline
AUs is one frame. The key states (segment ends) are what the poser solves and clamps; the frames
between two keys interpolate the solved coefficients with the transition's fractions
(:mod:`facs_engine.posing`). This module knows nothing of rigs.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .intensity import AURef
from .interpolation import lerp, steps
from .models.expression import Event, GoTo, Hold, Timeline
from .timebase import frame_count

if TYPE_CHECKING:  # only the annotation: a plan reads the library's targets, nothing else
    from .library import Library

#: AU intensities (0..1) of one state.
State = dict[AURef, float]

_ONE = np.ones(1)


@dataclass(frozen=True, eq=False)
class Transition:
    """Frames between two key states, frame j at ``start + fractions[j] * (end - start)``.

    start, end : AU intensities of the key states; fractions : (n,) float64 in [0, 1], one per frame,
    from the segment's profile (a hold has start == end).
    """

    start: State
    end: State
    fractions: np.ndarray

    def state(self, s: float) -> State:
        """The AU intensities at fraction ``s`` (every AU of either key, zeros kept)."""
        keys = sorted(set(self.start) | set(self.end))
        return {k: float(lerp(self.start.get(k, 0.0), self.end.get(k, 0.0), s)) for k in keys}


class Plan(Sequence[State]):
    """The frames of a sequence as transitions between key states.

    As a sequence it is each frame's (interpolated) AU intensities, ``len(plan)`` frames; the poser
    reads :attr:`transitions` instead.
    """

    def __init__(self, transitions: Iterable[Transition]):
        self.transitions: tuple[Transition, ...] = tuple(t for t in transitions if len(t.fractions))
        self._ends = np.cumsum([len(t.fractions) for t in self.transitions], dtype=np.int64)

    @classmethod
    def still(cls, state: State) -> "Plan":
        """One frame at ``state`` (an expression, inline AUs)."""
        return cls([Transition(state, state, _ONE)])

    @classmethod
    def of_states(cls, states: Iterable[State]) -> "Plan":
        """One frame per state, each its own key: every frame is solved and clamped by itself."""
        return cls(Transition(s, s, _ONE) for s in states)

    def samples(self) -> Iterator[tuple[Transition, float]]:
        """Every frame in order as (its transition, its fraction s)."""
        for t in self.transitions:
            for s in t.fractions:
                yield t, float(s)

    def key_states(self) -> list[State]:
        """The start and end state of every transition (the states the poser solves)."""
        return [s for t in self.transitions for s in (t.start, t.end)]

    def __len__(self) -> int:
        return int(self._ends[-1]) if len(self._ends) else 0

    def __getitem__(self, index):  # int -> State, slice -> list[State]
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        n = len(self)
        if not -n <= index < n:
            raise IndexError(f"frame {index} of a {n}-frame plan")
        index %= n
        k = int(np.searchsorted(self._ends, index, side="right"))
        t = self.transitions[k]
        return t.state(float(t.fractions[index - (int(self._ends[k - 1]) if k else 0)]))

    def __iter__(self) -> Iterator[State]:
        for t, s in self.samples():
            yield t.state(s)


def plan_timeline(timeline: Timeline, library: Library, fps: float | None = None) -> Plan:
    """The frames of ``timeline`` at ``fps`` (default the timeline's): frame 0 is its start state at
    t = 0, then each segment's frames k = 1..N in order."""
    fps = fps or timeline.fps
    current: State = library.target_aus(timeline.start)
    transitions = [Transition(current, current, _ONE)]

    def move(target: State, seconds: float, ease: str) -> None:
        nonlocal current
        transitions.append(Transition(current, target, steps(frame_count(seconds, fps), ease)))
        current = target

    def hold(seconds: float) -> None:
        transitions.append(Transition(current, current, np.ones(frame_count(seconds, fps))))

    for seg in timeline.segments:
        if isinstance(seg, GoTo):
            move(library.target_aus(seg.to), seg.over, seg.ease)
        elif isinstance(seg, Hold):
            hold(seg.hold)
        elif isinstance(seg, Event):
            before = current
            move(library.target_aus(seg.event), seg.onset, seg.ease)
            if seg.apex > 0:
                hold(seg.apex)
            move(before, seg.offset, seg.ease)
    return Plan(transitions)
