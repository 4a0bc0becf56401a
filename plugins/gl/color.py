"""Colours: sRGB <-> linear light, and parsing the colours users write."""

from __future__ import annotations

from typing import Any

import numpy as np

from facs_engine.errors import FacsError


def srgb_to_linear(c) -> np.ndarray:
    """Linear-light values of sRGB-encoded ``c`` (any shape, 0..1)."""
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c) -> np.ndarray:
    """sRGB encoding of linear-light ``c`` (any shape, clipped to 0..1)."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


def linear_tuple(c) -> tuple[float, float, float]:
    """``srgb_to_linear(c)`` as a tuple of floats (for a GL uniform)."""
    return tuple(float(x) for x in srgb_to_linear(c))  # type: ignore[return-value]


def parse_color(value: Any) -> tuple[float, float, float]:
    """An sRGB colour from '#rrggbb', 'r,g,b' (0..1 or 0..255), a grey level, or a 3-sequence."""
    try:
        if isinstance(value, str):
            text = value.strip()
            if text.startswith("#") and len(text) in (4, 7):
                h = text[1:]
                if len(h) == 3:
                    h = "".join(ch * 2 for ch in h)
                return tuple(int(h[k : k + 2], 16) / 255.0 for k in (0, 2, 4))  # type: ignore[return-value]
            parts = [float(p) for p in text.replace(" ", ",").split(",") if p]
        elif isinstance(value, (int, float)):
            parts = [float(value)]
        else:
            parts = [float(p) for p in value]
    except (TypeError, ValueError):
        raise FacsError(f"background {value!r}: write '#rrggbb', 'r,g,b' or a grey level") from None
    if len(parts) == 1:
        parts *= 3
    if len(parts) != 3:
        raise FacsError(f"background {value!r}: need 3 components")
    if max(parts) > 1.0:
        parts = [p / 255.0 for p in parts]
    if min(parts) < 0 or max(parts) > 1:
        raise FacsError(f"background {value!r}: components must be in 0..1 (or 0..255)")
    return tuple(parts)  # type: ignore[return-value]
