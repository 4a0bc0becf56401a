"""The viewer's sliders as data: one per AU and per expression, plus the timeline's scrub bar; no GL.

The live pose is ``clamp(AU sliders + sum of weight * expression AUs, 0, 1)``; while the timeline
plays, the AU sliders mirror the shown frame's intensities. A panel (:mod:`.panel`, or a GUI
toolkit) only draws these and sets their values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facs_engine.errors import FacsError

#: The FACS intensity letters at 0.2, 0.4, ... 1.0.
LETTERS = "ABCDE"


@dataclass
class Slider:
    """A slider: its key, label, value 0..1 and its track rectangle in window pixels (set when drawn)."""

    key: str
    label: str
    value: float = 0.0
    rect: tuple[float, float, float, float] = (0, 0, 0, 0)
    kind: str = "au"  # "au", "expression" or "scrub"

    @property
    def letter(self) -> str:
        """The FACS letter of an AU value ("-" below 0.1)."""
        return LETTERS[min(int(round(self.value * 5)) - 1, 4)] if self.value >= 0.1 else "-"


class Sliders:
    """The scrub bar, then (with a library) a slider per AU and per non-empty expression."""

    def __init__(self, library=None):
        self.library = library
        self.items = [Slider("scrub", "FRAME", 0.0, kind="scrub")]
        if library is not None:
            for n in library.action_units():
                self.items.append(Slider(f"AU{n}", f"AU{n}", 0.0, kind="au"))
            for name in sorted(library.expressions):
                if library.expression_aus(name):
                    self.items.append(Slider(name, name, 0.0, kind="expression"))

    def __iter__(self):
        return iter(self.items)

    def of_kind(self, kind: str) -> list[Slider]:
        return [s for s in self.items if s.kind == kind]

    def get(self, key: str) -> Slider:
        for s in self.items:
            if s.key.upper() == key.upper():
                return s
        raise FacsError(f"viewer: no slider {key!r} (sliders: {', '.join(s.key for s in self.items)})")

    def reset(self) -> None:
        """Every AU and expression slider to 0 (the scrub bar keeps its place)."""
        for s in self.items:
            if s.kind != "scrub":
                s.value = 0.0

    def live_intensities(self) -> dict:
        """The live pose's AU intensities {AURef: value}: AU sliders plus weighted expressions, clamped."""
        from facs_engine.intensity import AURef

        out: dict = {}
        for s in self.items:
            if s.kind == "au" and s.value > 0:
                ref = AURef(int(s.key[2:]), "")
                out[ref] = out.get(ref, 0.0) + s.value
            elif s.kind == "expression" and s.value > 0:
                for ref, v in self.library.expression_aus(s.key).items():
                    out[ref] = out.get(ref, 0.0) + s.value * v
        return {k: float(np.clip(v, 0.0, 1.0)) for k, v in out.items()}

    def mirror(self, intensities: dict[str, float]) -> None:
        """Show a timeline frame: AU sliders take its intensities (L and R averaged in), expressions 0."""
        for s in self.items:
            if s.kind == "au":
                n = s.key[2:]
                both = intensities.get(f"AU{n}") or 0.0
                s.value = float(both + ((intensities.get(f"L{n}") or 0.0) + (intensities.get(f"R{n}") or 0.0)) / 2)
            elif s.kind == "expression":
                s.value = 0.0
