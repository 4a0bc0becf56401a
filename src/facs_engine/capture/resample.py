"""Samples at the recording's (jittery) times -> frames at the output rate."""

from __future__ import annotations

import numpy as np


def frame_times(start: float, end: float, fps: float) -> np.ndarray:
    """(N,) times start + k / fps, k = 0.. while <= end (a 1e-6 s tolerance keeps the last sample)."""
    n = int(np.floor((end - start) * fps + 1e-6)) + 1
    return start + np.arange(max(n, 1)) / fps


def resample(times: np.ndarray, values: np.ndarray, fps: float, method: str = "linear") -> tuple[np.ndarray, np.ndarray]:
    """(N,) output times and (N, C) values at ``fps`` from (T,) strictly increasing ``times`` and (T, C) values.

    linear : interpolate between the two samples around each output time; nearest : the closest sample.
    """
    values = np.asarray(values, dtype=np.float64)
    out_t = frame_times(float(times[0]), float(times[-1]), fps)
    if len(times) == 1:
        return out_t, np.repeat(values[:1], len(out_t), axis=0)
    if method == "nearest":
        i = np.clip(np.searchsorted(times, out_t), 1, len(times) - 1)
        i -= (out_t - times[i - 1]) <= (times[i] - out_t)  # a tie goes to the earlier sample
        return out_t, values[i]
    # Linear: the interval of each output time, and its fraction, once for every column.
    i = np.clip(np.searchsorted(times, out_t, side="right") - 1, 0, len(times) - 2)
    w = np.clip((out_t - times[i]) / (times[i + 1] - times[i]), 0.0, 1.0)[:, None]
    return out_t, values[i] * (1.0 - w) + values[i + 1] * w
