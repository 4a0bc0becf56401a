"""Per-frame wrinkle weights from AU intensities: a (W,) float32 vector, one value per channel."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..intensity import AURef, parse_au_ref
from ..models.action_unit import ActionUnit
from ..models.appearance import Appearance
from .wrinkles import channel_names


@dataclass(frozen=True)
class WrinkleDriver:
    """Compiled ``wrinkles:`` of an AU library against a face's wrinkle regions.

    channels : (W,) names ``region.L`` / ``region.R``; au_numbers : (A,) the AU order of the tables;
    left, right : (W, A) float32 weight of each channel per unit intensity of each AU on that side
    (a .L channel follows the AU's left intensity, .R its right); missing : AU -> region names it
    asks for that the face does not define (those wrinkles are simply not drawn on this face).
    """

    channels: tuple[str, ...]
    au_numbers: tuple[int, ...]
    left: np.ndarray
    right: np.ndarray
    missing: dict[int, list[str]] = field(default_factory=dict)

    @classmethod
    def compile(cls, appearance: Appearance | None, aus: dict[int, ActionUnit]) -> "WrinkleDriver":
        channels = channel_names(appearance)
        index = {name: k for k, name in enumerate(channels)}
        numbers = tuple(sorted(aus))
        left = np.zeros((len(channels), len(numbers)), dtype=np.float32)
        right = np.zeros_like(left)
        missing: dict[int, list[str]] = {}
        for a, n in enumerate(numbers):
            for region, w in aus[n].wrinkles.items():
                if f"{region}.L" not in index:
                    missing.setdefault(n, []).append(region)
                    continue
                left[index[f"{region}.L"], a] += w
                right[index[f"{region}.R"], a] += w
        return cls(channels, numbers, left, right, missing)

    def weights_from_sides(self, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        """(W,) float32 channel weights for (A,) per-side AU intensities, summed and clamped to 0..1."""
        w = self.left @ np.asarray(left, dtype=np.float32) + self.right @ np.asarray(right, dtype=np.float32)
        return np.clip(w, 0.0, 1.0).astype(np.float32)

    def weights(self, intensities: dict) -> np.ndarray:
        """(W,) float32 channel weights for a frame's intensities (``Frame.intensities``:
        ``{"AU12": 0.6, "L6": 0.2}``, or AURef keys); AUs the table lacks are ignored."""
        pos = {n: a for a, n in enumerate(self.au_numbers)}
        left = np.zeros(len(self.au_numbers), dtype=np.float32)
        right = np.zeros_like(left)
        for key, value in intensities.items():
            ref = key if isinstance(key, AURef) else parse_au_ref(key)[0]
            a = pos.get(ref.number)
            if a is None or not value:
                continue
            if ref.side in ("", "L"):
                left[a] += value
            if ref.side in ("", "R"):
                right[a] += value
        return self.weights_from_sides(left, right)
