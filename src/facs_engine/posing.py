"""Posing a plan on one rig: solve each key state once, interpolate its clamped coefficients per frame.

The paper (§3) interpolates the muscle coefficients, C_delta = (C_end - C_now) / (t * 24). So each key
state of a plan (a segment's start and end) is solved once: its AUs summed per muscle and clamped to
[-1, d], the jaw to 0..max_open_deg. A frame between two keys is the interpolation of their clamped
coefficient vectors and motion channels (jaw, eyes, head) by the transition's fraction s; with the linear
profile every coefficient moves linearly over the whole segment, also where the summed end state was
clamped (no early saturation). The AU intensities a frame reports are the interpolated intensities.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .frame import Frame, SequenceInfo
from .interpolation import lerp
from .plan import Plan, State
from .rig import Rig
from .timebase import frame_time

if TYPE_CHECKING:  # only the annotation: the library is handed on to back ends in SequenceInfo
    from .library import Library


@dataclass
class ClampReport:
    """Per actuator: frames drawing on a key state in which its summed c was clamped, and the furthest
    value asked for."""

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


@dataclass(frozen=True)
class KeyPose:
    """A solved key state. coefficients : (K,) float64 clamped c; clamped : (K,) bool, summed c was out
    of [-1, d]; summed : (K,) float64 c before clamping; channels : motion channels after clamping."""

    coefficients: np.ndarray
    clamped: np.ndarray
    summed: np.ndarray
    channels: dict[str, float]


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


class FramePoser:
    """Poses the frames of plans on one rig and counts the clamps (``clamps``) over everything posed."""

    def __init__(self, rig: Rig, library: Library | None = None):
        self.rig = rig
        self.library = library
        self.clamps = ClampReport()
        self._keys: dict[tuple, KeyPose] = {}

    def key(self, state: State) -> KeyPose:
        """The solved key state (cached: a segment's end is the next one's start)."""
        cache_key = tuple(sorted((ref, v) for ref, v in state.items() if v))
        if cache_key not in self._keys:
            c, mask, summed, channels = self.rig.solve(state)
            self._keys[cache_key] = KeyPose(c.astype(np.float64), mask, summed, channels)
        return self._keys[cache_key]

    def frames(self, plan: Plan | Iterable[State], fps: float) -> Iterator[Frame]:
        """Pose every frame of ``plan`` (a list of states is a plan of one-frame keys, each solved by
        itself); frame ``index`` is at ``index / fps`` s. Clamps are added to ``self.clamps``."""
        if not isinstance(plan, Plan):
            plan = Plan.of_states(plan)
        rig = self.rig
        for index, (transition, s) in enumerate(plan.samples()):
            a, b = self.key(transition.start), self.key(transition.end)
            c = lerp(a.coefficients, b.coefficients, s).astype(np.float32)
            channels = {ch: float(lerp(a.channels[ch], b.channels[ch], s)) for ch in b.channels}
            # A frame draws on a key with a non-zero weight: the start unless s = 1, the end unless s = 0.
            clamped = (a.clamped & (s < 1.0)) | (b.clamped & (s > 0.0))
            names = []
            for k in np.flatnonzero(clamped):
                asked = [key.summed[k] for key, w in ((a, 1.0 - s), (b, s)) if w > 0.0 and key.clamped[k]]
                self.clamps.add(rig.actuators[k], float(max(asked, key=abs)))
                names.append(rig.actuators[k])
            yield Frame(
                index=index,
                time=frame_time(index, fps),
                vertices=rig.deform(c, channels),
                intensities=canonical(transition.state(s)),
                coefficients=c,
                clamped=tuple(names),
                rotations=channels,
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
