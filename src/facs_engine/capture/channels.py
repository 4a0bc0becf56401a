"""Motion channels in degrees -> the AU intensities that make them (AU51-56 head, AU61-64 eyes).

The degrees per AU come from the library's AU files (AU51 ``head_yaw: 35`` ...), so a library that
retunes them still poses the recorded angle.
"""

from __future__ import annotations

import numpy as np

from ..intensity import AURef
from ..models.action_unit import ActionUnit


def channel_aus(aus: dict[int, ActionUnit], channels) -> dict[str, tuple[tuple[int, float], tuple[int, float]]]:
    """channel -> ((AU for +, degrees at 1), (AU for -, degrees at 1)): AUs that move only that channel."""
    out = {}
    for ch in channels:
        pos = neg = None
        for n, au in sorted(aus.items()):
            rot = {k: v for k, v in au.rotations.model_dump().items() if v}
            if set(rot) != {ch} or any(au.translations.model_dump().values()):
                continue
            deg = rot[ch]
            if deg > 0 and pos is None:
                pos = (n, deg)
            elif deg < 0 and neg is None:
                neg = (n, -deg)
        if pos and neg:
            out[ch] = (pos, neg)
    return out


def channels_to_aus(channels: dict[str, np.ndarray], aus: dict[int, ActionUnit]) -> tuple[dict[AURef, np.ndarray], list[str]]:
    """AU intensity columns (N,) for the channels (degrees), and a note per channel that went past its AU."""
    table = channel_aus(aus, list(channels))
    out: dict[AURef, np.ndarray] = {}
    notes = []
    for ch, deg in channels.items():
        if ch not in table:
            notes.append(f"no AU in this library drives {ch} alone: the table's {ch} is ignored")
            continue
        (pn, pdeg), (nn, ndeg) = table[ch]
        out[AURef(pn)] = np.clip(deg / pdeg, 0.0, 1.0)
        out[AURef(nn)] = np.clip(-deg / ndeg, 0.0, 1.0)
        over = int(np.count_nonzero((deg > pdeg) | (deg < -ndeg)))
        if over:
            notes.append(
                f"{ch} beyond AU{pn}/AU{nn} (+{pdeg:g}/-{ndeg:g} deg) in {over} frame(s), up to "
                f"{float(np.max(np.abs(deg))):.0f} deg: held at the AU's maximum"
            )
    return out, notes
