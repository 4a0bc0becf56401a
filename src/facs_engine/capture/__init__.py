"""Measured input: OpenFace, Py-Feat, ARKit and generic AU tables, and live AU streams.

    >>> import facs_engine as fe
    >>> table = fe.read_table("person.csv")            # format sniffed from the header
    >>> frames = table_frames(table, fps=30)           # per-frame AU states for the scheduler

Readers return a :class:`CaptureTable` (samples at the recording's times); :func:`table_frames` gates
failed frames, optionally smooths (One-Euro), resamples to the output rate and turns head/gaze angles
into AU51-56/61-64. See docs/capture.md for the formats, signs and conversions.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import DataError, FacsError
from ..intensity import AURef
from . import arkit, generic, openface, pyfeat
from .channels import channels_to_aus
from .gating import fill_gaps
from .one_euro import one_euro
from .resample import resample
from .rows import TableFile
from .table import CaptureOptions, CaptureTable, TableReport

#: Suffixes ``render`` treats as tables.
TABLE_SUFFIXES = (".csv", ".tsv", ".jsonl", ".ndjson", ".json")

#: Readers in sniffing order: name -> module with ``sniff(header)`` and ``read(file, options, known)``.
READERS = {"openface": openface, "pyfeat": pyfeat, "arkit": arkit, "generic": generic}

__all__ = ["CaptureOptions", "CaptureTable", "TableFrames", "TableReport", "capture_options", "read_table", "table_frames"]


def capture_options(settings: dict[str, Any] | CaptureOptions | None) -> CaptureOptions:
    """``--capture KEY=VALUE`` settings validated; a FacsError names each bad key."""
    if isinstance(settings, CaptureOptions):
        return settings
    from pydantic import ValidationError

    try:
        return CaptureOptions.model_validate(settings or {})
    except ValidationError as exc:
        known = ", ".join(CaptureOptions.model_fields)
        lines = []
        for e in exc.errors():
            key = ".".join(str(p) for p in e["loc"]) or "(options)"
            msg = "unknown option" if e["type"] == "extra_forbidden" else e["msg"]
            lines.append(f"--capture {key}: {msg} (options: {known})")
        raise FacsError("\n".join(lines)) from None


def sniff(header: list[str]) -> str | None:
    """The one format whose columns the header has; FacsError if several match, None if none."""
    found = [name for name, mod in READERS.items() if mod.sniff(header)]
    if len(found) > 1:
        raise FacsError(f"the header fits several table formats ({', '.join(found)}): choose one with --table-format")
    return found[0] if found else None


def read_table(path: str | Path, options: dict[str, Any] | CaptureOptions | None = None, library=None) -> CaptureTable:
    """Read a capture table (see ``READERS``); AUs the library lacks are ignored and reported."""
    opts = capture_options(options)
    tf = TableFile(path)
    fmt = opts.format if opts.format != "auto" else sniff(tf.header)
    if fmt is None:
        raise DataError.single(
            path,
            "not a table this engine reads: expected OpenFace (timestamp, AU01_r...), Py-Feat (FaceScore, AU01...), "
            "ARKit blendshape names, or 'time' plus AU columns",
        )
    if library is None:
        from ..library import load_library

        library = load_library()
    return READERS[fmt].read(tf, opts, set(library.aus))


@dataclass
class TableFrames:
    """A table at the output rate: ``states`` (N AU states), ``times`` (N,) s from the first sample."""

    states: list[dict[AURef, float]]
    times: np.ndarray
    fps: float
    warnings: list[str] = field(default_factory=list)


def table_frames(table: CaptureTable, fps: float | None = None, options=None, library=None) -> TableFrames:
    """Gate, smooth, resample and convert a table into per-frame AU states (zeros dropped)."""
    opts = capture_options(options)
    if library is None:
        from ..library import load_library

        library = load_library()
    if len(table.times) == 0:
        raise DataError.single(table.path, "no usable rows")
    fps = fps or table.native_fps
    names = list(table.channels)
    data = np.concatenate([table.aus] + [table.channels[n][:, None] for n in names], axis=1)
    data = fill_gaps(table.times, data, table.valid, opts.gaps)
    if opts.smooth == "one_euro":
        data = one_euro(table.times, data, opts.min_cutoff, opts.beta)
    times, data = resample(table.times, data, fps, opts.resample)
    A = len(table.refs)
    columns: dict[AURef, np.ndarray] = {ref: np.clip(data[:, j], 0.0, 1.0) for j, ref in enumerate(table.refs)}
    motion, notes = channels_to_aus({n: data[:, A + k] for k, n in enumerate(names)}, library.action_units())
    for ref, col in motion.items():
        columns[ref] = np.clip(columns.get(ref, 0.0) + col, 0.0, 1.0)
    refs = list(columns)
    matrix = np.round(np.stack([columns[r] for r in refs], axis=1), 6) if refs else np.zeros((len(times), 0))
    states = [{r: v for r, v in zip(refs, row) if v} for row in matrix.tolist()]
    return TableFrames(states, times - times[0], float(fps), table.report.lines() + notes)
