"""The scheduler: sample a timeline per frame -> AU intensities -> stretch factors -> posed vertices.

AUs that drive the same muscle are summed, then clamped to [-1, d]; every clamp is counted and reported.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterator

import numpy as np

from .frame import Frame, SequenceInfo
from .intensity import AURef
from .interpolation import frame_count, steps
from .library import Library
from .models.expression import Apex, GoTo, Hold, Timeline
from .rig import Rig

State = dict[AURef, float]


@dataclass
class ClampReport:
    """Per actuator: frames in which its summed c was clamped, and the furthest value asked for."""

    frames: dict[str, int] = field(default_factory=dict)
    worst: dict[str, float] = field(default_factory=dict)

    def add(self, name: str, asked: float) -> None:
        self.frames[name] = self.frames.get(name, 0) + 1
        if abs(asked) > abs(self.worst.get(name, 0.0)):
            self.worst[name] = asked

    def lines(self, rig: Rig, total: int) -> list[str]:
        out = []
        for name in sorted(self.frames):
            k = rig.actuators.index(name)
            out.append(
                f"clamped {name} in {self.frames[name]} of {total} frames "
                f"(asked for c = {self.worst[name]:.3g}, allowed {rig.lower[k]:g}..{rig.upper[k]:g})"
            )
        return out


def _vector(state: State, keys: list[AURef]) -> np.ndarray:
    return np.array([state.get(k, 0.0) for k in keys], dtype=np.float64)


def plan(timeline: Timeline, library: Library, fps: float | None = None) -> list[State]:
    """The AU intensities of every frame of a timeline (frames k = 1..N of each segment, in order)."""
    fps = fps or timeline.fps
    current: State = dict(library.target_aus(timeline.start))
    frames: list[State] = []

    def move(target: State, seconds: float, ease: str) -> None:
        nonlocal current
        keys = sorted(set(current) | set(target))
        a, b = _vector(current, keys), _vector(target, keys)
        for s in steps(frame_count(seconds, fps), ease):
            v = a + s * (b - a)
            frames.append({k: float(x) for k, x in zip(keys, v)})
        current = {k: float(x) for k, x in zip(keys, b)}

    for seg in timeline.segments:
        if isinstance(seg, GoTo):
            move(library.target_aus(seg.to), seg.over, seg.ease)
        elif isinstance(seg, Hold):
            frames += [dict(current) for _ in range(frame_count(seg.hold, fps))]
        elif isinstance(seg, Apex):
            before = dict(current)
            move(library.target_aus(seg.event), seg.onset, seg.ease)
            if seg.apex > 0:
                frames += [dict(current) for _ in range(frame_count(seg.apex, fps))]
            move(before, seg.offset, seg.ease)
    return frames


def canonical(state: State) -> dict[str, float]:
    """Per-AU intensities as reported in frames: ``AU12`` when both sides agree, else ``L12``/``R12``; zeros dropped."""
    left: dict[int, float] = {}
    right: dict[int, float] = {}
    for ref, v in state.items():
        if ref.side in ("", "L"):
            left[ref.number] = left.get(ref.number, 0.0) + v
        if ref.side in ("", "R"):
            right[ref.number] = right.get(ref.number, 0.0) + v
    out: dict[str, float] = {}
    for n in sorted(set(left) | set(right)):
        lv, rv = round(left.get(n, 0.0), 6), round(right.get(n, 0.0), 6)
        if lv == rv:
            if lv:
                out[f"AU{n}"] = lv
        else:
            if lv:
                out[f"L{n}"] = lv
            if rv:
                out[f"R{n}"] = rv
    return out


class Scheduler:
    """Turns timelines and expressions into frames for one rig."""

    def __init__(self, rig: Rig, library: Library):
        self.rig = rig
        self.library = library
        self.clamps = ClampReport()

    def frames(self, states: list[State], fps: float) -> Iterator[Frame]:
        """Pose every state; clamps are added to ``self.clamps``."""
        rig = self.rig
        for index, state in enumerate(states):
            c, mask, raw, rot = rig.solve(state)
            for k in np.flatnonzero(mask):
                self.clamps.add(rig.actuators[k], float(raw[k]))
            yield Frame(
                index=index,
                time=(index + 1) / fps,
                vertices=rig.deform(c, rot),
                intensities=canonical(state),
                coefficients=c,
                clamped=tuple(rig.actuators[k] for k in np.flatnonzero(mask)),
                rotations=rot,
            )

    def info(self, name: str, fps: float, count: int) -> SequenceInfo:
        face = self.rig.face
        return SequenceInfo(
            name=name,
            fps=fps,
            frame_count=count,
            mesh=self.rig.mesh,
            face=face.face,
            actuators=self.rig.actuators,
            creases=tuple(face.lattice.creases),
            rig=self.rig,
            library=self.library,
        )
