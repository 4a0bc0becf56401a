"""ARKit blendshape tables (Live Link Face CSV: ``Timecode, BlendShapeCount, EyeBlinkLeft, ...``; or any
table with the 52 names and a ``time`` column), mapped to AUs through ``au_library/mappings/arkit52.yaml``.

Names match case-insensitively in their first letter (Live Link Face writes ``EyeBlinkLeft``). Times:
``time``/``timestamp`` seconds, else the ``Timecode`` ``HH:MM:SS:FF.fff`` at ``timecode_fps``. The head
and eye rotation columns of Live Link Face are not used (their signs are not checked here).
"""

from __future__ import annotations

import numpy as np

from ..intensity import AURef
from ..mappings import ARKIT52, arkit52
from .rows import TableFile, usable_times
from .table import CaptureOptions, CaptureTable, TableReport

_LOWER = {n.lower(): n for n in ARKIT52}


def shape_columns(header: list[str]) -> dict[str, str]:
    """column -> ARKit name for the header's blendshape columns."""
    return {h: _LOWER[h.lower()] for h in header if h.lower() in _LOWER}


def sniff(header: list[str]) -> bool:
    return len(shape_columns(header)) >= 10


def _timecode(text: str, fps: float) -> float:
    parts = text.split(":")
    if len(parts) != 4:
        return float("nan")
    try:
        h, m, s, f = (float(p) for p in parts)
    except ValueError:
        return float("nan")
    return h * 3600.0 + m * 60.0 + s + f / fps


def read(tf: TableFile, opts: CaptureOptions, known: set[int]) -> CaptureTable:
    report = TableReport(gap_mode=opts.gaps)
    shapes = shape_columns(tf.header)
    weights = arkit52().weights()
    h = set(tf.header)
    tcol = next((c for c in ("time", "timestamp") if c in h), None)
    text = [] if tcol else (["Timecode"] if "Timecode" in h else [])
    cols = tf.columns(([tcol] if tcol else []) + list(shapes), report, text=text, strict=opts.strict)
    d = cols.data
    if tcol:
        times = d[tcol]
    elif text:
        times = np.array([_timecode(t, opts.timecode_fps) for t in cols.text["Timecode"]])
    else:
        times = np.arange(len(cols.lines)) / opts.source_fps
    keep = usable_times(times, cols.lines, tf.path, report, tcol or "Timecode")
    times = times[keep]
    sums: dict[AURef, np.ndarray] = {}
    valid = ~cols.bad[keep]
    unmapped = []
    for col, name in shapes.items():
        v = d[col][keep]
        valid &= np.isfinite(v)
        if name not in weights:
            unmapped.append(name)
            continue
        for ref, w in weights[name].items():
            if ref.number in known:
                sums[ref] = sums.get(ref, 0.0) + w * np.clip(np.nan_to_num(v), 0.0, 1.0)
    if unmapped:
        report.notes.append(f"{len(unmapped)} ARKit shape(s) have no AU here (see arkit52.yaml 'unmapped'): {', '.join(unmapped)}")
    refs = tuple(sorted(sums))
    aus = np.stack([np.clip(sums[r], 0.0, 1.0) for r in refs], axis=1) if refs else np.zeros((len(times), 0))
    report.gated = int(np.count_nonzero(~valid))
    return CaptureTable(tf.path, "arkit", times, refs, aus, {}, valid, report)
