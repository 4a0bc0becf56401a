"""Frames where tracking failed: filled from their valid neighbours (linear) or by holding the last one."""

from __future__ import annotations

import numpy as np


def fill_gaps(times: np.ndarray, values: np.ndarray, valid: np.ndarray, mode: str = "interpolate") -> np.ndarray:
    """(T, C) ``values`` with the rows where ``valid`` is False replaced.

    interpolate : linear in time between the valid rows either side (the first valid row before the
    first, the last after the last); hold : the last valid row (the first valid row before it).
    No valid row at all: zeros (the neutral face). NaN cells in valid rows are filled the same way, per column.
    """
    out = np.array(values, dtype=np.float64, copy=True)
    if out.size == 0:
        return out
    for c in range(out.shape[1]):
        good = valid & np.isfinite(out[:, c])
        if good.all():
            continue
        if not good.any():
            out[:, c] = 0.0
            continue
        gi = np.flatnonzero(good)
        if mode == "interpolate":
            out[~good, c] = np.interp(times[~good], times[gi], out[gi, c])
        else:
            last = np.maximum.accumulate(np.where(good, np.arange(len(good)), -1))
            last[last < 0] = gi[0]
            out[:, c] = out[last, c]
    return out
