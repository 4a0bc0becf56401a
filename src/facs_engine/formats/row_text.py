"""The text of ``prefix x y z`` lines from frame to frame: rows that did not change keep their bytes.

A face animation moves a small part of the head at a time: in a 240-frame expression of a 99k-point
face, 13 % of the vertices (and of the normals) change from one frame to the next. :class:`RowText`
remembers the last frame's values, line bytes and line offsets; the next frame formats only the rows
whose values differ (:func:`facs_engine.formats.obj.format_lines`) and splices them between the kept
runs of old bytes. The result is byte for byte what formatting every row gives, because a line's
text depends on its own values only.
"""

from __future__ import annotations

from concurrent.futures import Executor

import numpy as np

from . import obj
from .obj import format_lines, join_lines

#: Above this share of changed rows (or this many runs of them per row) formatting every row is cheaper.
MAX_CHANGED = 0.5
MAX_RUNS_PER_ROW = 1 / 32


class RowText:
    """``text(values) -> 1-D uint8 ASCII`` of ``prefix`` lines of (N, K) finite values, reusing unchanged rows.

    The values are compared exactly (bit patterns aside from the sign of zero, whose text is the same),
    so a reused line is the line formatting would give. The caller checks finiteness first.
    """

    def __init__(self, prefix: bytes, precision: int, pool: Executor | None = None, threads: int = 1):
        self.prefix = prefix
        self.precision = int(precision)
        self.pool, self.threads = pool, threads  # for formatting every row of a big array
        self._values: np.ndarray | None = None
        self._text = np.zeros(0, dtype=np.uint8)
        self._offsets = np.zeros(1, dtype=np.int64)
        #: rows formatted by the last call (for benchmarks and tests)
        self.formatted = 0

    def __call__(self, values: np.ndarray) -> np.ndarray:
        x = np.asarray(values)
        old = self._values
        if old is None or old.shape != x.shape or old.dtype != x.dtype:
            return self._all(x)
        ne = np.not_equal(x, old)
        changed = ne[:, 0].copy()
        for k in range(1, ne.shape[1]):  # column by column: any(axis=1) over 3 values is several times slower
            changed |= ne[:, k]
        rows = np.flatnonzero(changed)
        if len(rows) == 0:
            self.formatted = 0
            return self._text
        edges = np.flatnonzero(changed[1:] != changed[:-1]) + 1
        if len(rows) > MAX_CHANGED * len(x) or len(edges) > MAX_RUNS_PER_ROW * len(x):
            return self._all(x)
        # take/put rather than fancy indexing: several times faster at these sizes
        new_text, new_offsets = format_lines(self.prefix, np.take(x, rows, axis=0), self.precision)
        starts = np.r_[0, edges]
        ends = np.r_[edges, len(x)]
        is_new = changed[starts]
        # Byte range of every run: in the new text for changed runs, in the old one for the others.
        sizes = np.where(is_new, ends - starts, 0)
        first = np.cumsum(sizes) - sizes  # each changed run's first row among the formatted ones
        lo = np.where(is_new, new_offsets[first], self._offsets[starts])
        hi = np.where(is_new, new_offsets[np.minimum(first + sizes, len(rows))], self._offsets[ends])
        sources = (self._text, new_text)
        pieces = [sources[n][a:b] for n, a, b in zip(is_new.tolist(), lo.tolist(), hi.tolist())]
        lengths = np.diff(self._offsets)
        np.put(lengths, rows, np.diff(new_offsets))
        offsets = np.zeros(len(x) + 1, dtype=np.int64)
        np.cumsum(lengths, out=offsets[1:])
        self._remember(x, np.concatenate(pieces), offsets)
        self.formatted = len(rows)
        return self._text

    def _all(self, x: np.ndarray) -> np.ndarray:
        if self.pool is None or self.threads < 2 or len(x) < 2 * obj.MIN_ROWS_PER_THREAD:
            text, offsets = format_lines(self.prefix, x, self.precision)
        else:
            cuts = np.linspace(0, len(x), self.threads + 1).astype(int)
            jobs = [self.pool.submit(format_lines, self.prefix, x[a:b], self.precision) for a, b in zip(cuts[:-1], cuts[1:])]
            text, offsets = join_lines([job.result() for job in jobs])
        self._remember(x, text, offsets)
        self.formatted = len(x)
        return text

    def _remember(self, x: np.ndarray, text: np.ndarray, offsets: np.ndarray) -> None:
        self._values = np.array(x, copy=True)  # the caller may reuse its buffer
        self._text, self._offsets = text, offsets
