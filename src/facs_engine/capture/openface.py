"""OpenFace 2.x FeatureExtraction CSV (the wiki's "Output Format" page).

Columns used: ``timestamp`` (s), ``success`` (0/1), ``confidence`` (0..1), ``AUxx_r`` (intensity 0-5,
divided by 5), ``AUxx_c`` (presence 0/1, optional gating), ``pose_Rx/Ry/Rz`` (radians, camera frame) and
``gaze_angle_x/y`` (radians). Header names may carry the leading space OpenFace writes (", AU01_r").
AUs OpenFace does not estimate stay at 0.
"""

from __future__ import annotations

import re

import numpy as np

from ..intensity import AURef
from .headpose import baseline_rows, gaze_channels, head_channels
from .rows import TableFile, usable_times
from .table import CaptureOptions, CaptureTable, TableReport

_AU_R = re.compile(r"^AU(\d{2})_r$")
_POSE = ("pose_Rx", "pose_Ry", "pose_Rz")
_GAZE = ("gaze_angle_x", "gaze_angle_y")


def sniff(header: list[str]) -> bool:
    return "timestamp" in header and any(_AU_R.match(h) for h in header)


def read(tf: TableFile, opts: CaptureOptions, known: set[int]) -> CaptureTable:
    report = TableReport(gap_mode=opts.gaps)
    h = set(tf.header)
    au_cols = [c for c in tf.header if _AU_R.match(c)]
    refs, used = [], []
    for c in au_cols:
        n = int(_AU_R.match(c)[1])
        if n in known:
            refs.append(AURef(n))
            used.append(c)
        else:
            report.ignored_columns.append(c)
    presence = [c.replace("_r", "_c") for c in used if opts.au_c and c.replace("_r", "_c") in h]
    gate = [c for c in ("success", "confidence") if c in h]
    pose = list(_POSE) if opts.head and set(_POSE) <= h else []
    gaze = list(_GAZE) if opts.gaze and set(_GAZE) <= h else []
    cols = tf.columns(["timestamp", *gate, *used, *presence, *pose, *gaze], report, strict=opts.strict)
    d = cols.data
    times = d["timestamp"]
    keep = usable_times(times, cols.lines, tf.path, report, "timestamp")
    sel = lambda a: a[keep]  # noqa: E731
    times = times[keep]
    valid = ~cols.bad[keep]
    if "success" in d:
        valid &= sel(d["success"]) > 0.5
    if "confidence" in d:
        valid &= sel(d["confidence"]) >= opts.min_confidence
    aus = np.stack([np.clip(sel(d[c]) / 5.0, 0.0, 1.0) for c in used], axis=1) if used else np.zeros((len(times), 0))
    for j, c in enumerate(used):
        pc = c.replace("_r", "_c")
        if pc in presence:
            aus[:, j] *= sel(d[pc]) > 0.5
    valid &= np.isfinite(aus).all(axis=1)
    channels: dict[str, np.ndarray] = {}
    rows = baseline_rows(valid, opts.baseline)
    finite = lambda names: np.all([np.isfinite(sel(d[n])) for n in names], axis=0)  # noqa: E731
    if pose:
        valid &= finite(pose)
        rows = baseline_rows(valid, opts.baseline)
        rx, ry, rz = (np.nan_to_num(sel(d[n])) for n in pose)
        channels.update(head_channels(rx, ry, rz, rows))
    if gaze:
        valid &= finite(gaze)
        rows = baseline_rows(valid, opts.baseline)
        ax, ay = (np.nan_to_num(sel(d[n])) for n in gaze)
        head = [np.nan_to_num(sel(d[n])) for n in pose] if pose else [None] * 3
        channels.update(gaze_channels(ax, ay, *head, rows=rows))
    if rows is not None and (pose or gaze):
        report.notes.append(f"head/gaze baseline: {opts.baseline} ({len(rows)} frame(s))")
    report.gated = int(np.count_nonzero(~valid))
    return CaptureTable(tf.path, "openface", times, tuple(refs), aus, channels, valid, report)

