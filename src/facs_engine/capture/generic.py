"""The generic per-frame AU table: CSV or JSON Lines with ``time`` (seconds) and AU columns in any of the
project's notations (``AU12``, ``L12``, ``R6``; values 0..1 or letters A-E).
"""

from __future__ import annotations

import numpy as np

from ..errors import DataError, Problem
from ..intensity import AURef, parse_au_ref
from .rows import TableFile, usable_times
from .table import CaptureOptions, CaptureTable, TableReport


def au_columns(header: list[str]) -> dict[str, AURef]:
    out = {}
    for h in header:
        try:
            ref, letter = parse_au_ref(h)
        except ValueError:
            continue
        if letter is None and not h.strip().isdigit():
            out[h] = ref
    return out


def sniff(header: list[str]) -> bool:
    return "time" in header and bool(au_columns(header))


def read(tf: TableFile, opts: CaptureOptions, known: set[int]) -> CaptureTable:
    report = TableReport(gap_mode=opts.gaps)
    cols_au = {}
    for c, ref in au_columns(tf.header).items():
        if ref.number in known:
            cols_au[c] = ref
        else:
            report.ignored_columns.append(c)
    if "time" not in tf.header:
        raise DataError.single(tf.path, "no 'time' column (seconds)")
    cols = tf.columns(["time", *cols_au], report, strict=opts.strict, letters=True)
    d = cols.data
    times = d["time"]
    keep = usable_times(times, cols.lines, tf.path, report, "time")
    times = times[keep]
    refs = tuple(cols_au.values())
    aus = np.stack([d[c][keep] for c in cols_au], axis=1) if refs else np.zeros((len(times), 0))
    valid = ~cols.bad[keep]
    out_of_range = (aus < 0.0) | (aus > 1.0)
    for r, j in zip(*np.nonzero(out_of_range)):
        name = list(cols_au)[j]
        report.add(Problem(tf.path, int(cols.lines[keep][r]), 1, f"column {name!r}", f"intensity {aus[r, j]:g} is outside 0..1"))
    valid &= ~out_of_range.any(axis=1)
    aus = np.where(out_of_range, np.nan, aus)
    report.gated = int(np.count_nonzero(~valid))
    return CaptureTable(tf.path, "generic", times, refs, aus, {}, valid, report)

