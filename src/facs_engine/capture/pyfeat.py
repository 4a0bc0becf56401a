"""Py-Feat's Fex CSV (``detector.detect_video(...).to_csv``): ``AU01``... columns in 0..1, ``FaceScore``.

Times: ``approx_time`` (seconds, or ``HH:MM:SS.ss``) when present, else ``frame`` / ``source_fps``.
Rows without a face (empty AU cells) or with FaceScore under ``min_confidence`` are gated. Py-Feat's
Pitch/Roll/Yaw come from a different head model whose signs are not checked here: they are not used.
"""

from __future__ import annotations

import re

import numpy as np

from ..intensity import AURef
from .rows import TableFile, usable_times
from .table import CaptureOptions, CaptureTable, TableReport

_AU = re.compile(r"^AU(\d{2})$")


def sniff(header: list[str]) -> bool:
    return "FaceScore" in header and any(_AU.match(h) for h in header)


def _clock(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        parts = text.split(":")
        try:
            return sum(float(p) * 60.0**k for k, p in enumerate(reversed(parts)))
        except ValueError:
            return float("nan")


def read(tf: TableFile, opts: CaptureOptions, known: set[int]) -> CaptureTable:
    report = TableReport(gap_mode=opts.gaps)
    used, refs = [], []
    for c in tf.header:
        m = _AU.match(c)
        if m and int(m[1]) in known:
            used.append(c)
            refs.append(AURef(int(m[1])))
        elif m:
            report.ignored_columns.append(c)
    h = set(tf.header)
    timed = "approx_time" in h
    numeric = [c for c in ("frame", "FaceScore") if c in h] + used
    cols = tf.columns(numeric, report, text=["approx_time"] if timed else [], strict=opts.strict)
    d = cols.data
    if timed:
        times = np.array([_clock(t) for t in cols.text["approx_time"]])
    elif "frame" in d:
        times = d["frame"] / opts.source_fps
    else:
        times = np.arange(len(cols.lines)) / opts.source_fps
    keep = usable_times(times, cols.lines, tf.path, report, "approx_time" if timed else "frame")
    times = times[keep]
    aus = np.stack([np.clip(d[c][keep], 0.0, 1.0) for c in used], axis=1) if used else np.zeros((len(times), 0))
    valid = ~cols.bad[keep] & np.isfinite(aus).all(axis=1)
    if "FaceScore" in d:
        valid &= np.nan_to_num(d["FaceScore"][keep]) >= opts.min_confidence
    report.gated = int(np.count_nonzero(~valid))
    return CaptureTable(tf.path, "pyfeat", times, tuple(refs), aus, {}, valid, report)
