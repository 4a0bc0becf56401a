"""The One-Euro filter (Casiez, Roussel & Vogel, CHI 2012): a low-pass whose cut-off rises with speed,
so a still face is steady and a fast one does not lag. Works on irregular sample times.
"""

from __future__ import annotations

import math

import numpy as np


def _alpha(cutoff: np.ndarray | float, dt: float) -> np.ndarray | float:
    tau = 1.0 / (2.0 * math.pi * cutoff)
    return 1.0 / (1.0 + tau / dt)


class OneEuro:
    """One filter over a vector of channels; feed it samples in time order.

    min_cutoff : Hz, the cut-off at rest (lower: steadier); beta : how fast the cut-off rises with the
    signal's speed (higher: less lag); d_cutoff : Hz, the cut-off of the speed estimate.
    """

    def __init__(self, min_cutoff: float = 1.5, beta: float = 0.5, d_cutoff: float = 1.0):
        self.min_cutoff, self.beta, self.d_cutoff = min_cutoff, beta, d_cutoff
        self._x: np.ndarray | None = None
        self._dx: np.ndarray | None = None
        self._t = 0.0

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        """The filtered (C,) value at time ``t`` (seconds) for a raw (C,) sample ``x``."""
        x = np.asarray(x, dtype=np.float64)
        if self._x is None:
            self._x, self._dx, self._t = x.copy(), np.zeros_like(x), t
            return self._x.copy()
        dt = t - self._t
        if dt <= 0.0:
            return self._x.copy()
        dx = (x - self._x) / dt
        self._dx = self._dx + _alpha(self.d_cutoff, dt) * (dx - self._dx)
        cutoff = self.min_cutoff + self.beta * np.abs(self._dx)
        self._x = self._x + _alpha(cutoff, dt) * (x - self._x)
        self._t = t
        return self._x.copy()


def one_euro(times: np.ndarray, values: np.ndarray, min_cutoff: float = 1.5, beta: float = 0.5, d_cutoff: float = 1.0) -> np.ndarray:
    """(T, C) ``values`` sampled at ``times`` (T,) seconds, filtered forward in time."""
    f = OneEuro(min_cutoff, beta, d_cutoff)
    out = np.empty_like(np.asarray(values, dtype=np.float64))
    for k in range(len(times)):
        out[k] = f(float(times[k]), values[k])
    return out
