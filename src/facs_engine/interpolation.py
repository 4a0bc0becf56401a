"""Interpolation profiles of a transition (paper §3): linear per the paper, and ease-in-out.

A transition over ``t`` seconds at ``fps`` makes ``N = round(t * fps)`` frames (:mod:`.timebase`);
frame ``k = 1..N`` of it sits at ``C_now + s(k/N) * (C_end - C_now)``, which for the linear profile is
the paper's ``C_delta = (C_end - C_now) / (t * 24)`` per frame at 24 fps; the last frame is exactly
``C_end``. The C are the clamped muscle coefficients of the two key states (:mod:`.posing`).
"""

from __future__ import annotations

import numpy as np


def linear(u: np.ndarray) -> np.ndarray:
    return np.asarray(u, dtype=np.float64)


def ease_in_out(u: np.ndarray) -> np.ndarray:
    """Cosine ease: zero velocity at both ends, (1 - cos(pi u)) / 2."""
    return (1.0 - np.cos(np.pi * np.asarray(u, dtype=np.float64))) / 2.0


PROFILES = {"linear": linear, "ease_in_out": ease_in_out}


def steps(n: int, ease: str = "linear") -> np.ndarray:
    """(n,) interpolation fractions of frames k = 1..n; the last is exactly 1.0."""
    s = PROFILES[ease](np.arange(1, n + 1) / n)
    s[-1] = 1.0
    return s


def lerp(a, b, s: float):
    """``a + s (b - a)``, written so that s = 0 gives exactly ``a`` and s = 1 exactly ``b``."""
    return (1.0 - s) * a + s * b
