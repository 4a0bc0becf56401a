"""The text of ``prefix x y z`` lines from frame to frame: a changed row's line overwrites its old one in place.

A face animation moves a small part of the head at a time: in a 240-frame expression of a 99k-point
face, about 30 % of the vertices (and of the normals) change from one frame to the next. The lines
are :func:`facs_engine.formats.obj.format_aligned`'s: numbers right-aligned in fixed-width columns, so
every line of a frame has the same length and a row's line sits at ``row * width``. :class:`RowText`
keeps the last frame's values and lines; the next frame formats only the rows whose values differ and
puts their lines over the old ones. No splicing, no offsets: the result is byte for byte what
formatting every row gives, because a line depends on its own values and the column width only, and
the width is the one the frame's largest value needs (a frame that needs another width is formatted
anew).
"""

from __future__ import annotations

from concurrent.futures import Executor

import numpy as np

from . import obj
from .obj import format_aligned, int_digits

#: Above this share of changed rows formatting every row (on the pool) is cheaper.
MAX_CHANGED = 0.5


class RowText:
    """``text(values) -> 1-D uint8 ASCII`` of ``prefix`` lines of (N, K) finite values, reusing unchanged rows.

    The values are compared exactly (bit patterns aside from the sign of zero, whose text is the same),
    so a reused line is the line formatting would give. The caller checks finiteness first. Each call
    returns a new array; later calls never change it (a writer may still hold it).
    """

    def __init__(self, prefix: bytes, precision: int, pool: Executor | None = None, threads: int = 1):
        self.prefix = prefix
        self.precision = int(precision)
        self.pool, self.threads = pool, threads  # for formatting every row of a big array
        self._values: np.ndarray | None = None
        self._lines = np.zeros((0, 0), dtype=np.uint8)  # (N, W) of the last frame
        self._digits = 0
        #: rows formatted by the last call (for benchmarks and tests)
        self.formatted = 0

    def __call__(self, values: np.ndarray) -> np.ndarray:
        x = np.asarray(values)
        if x.ndim != 2:
            raise ValueError(f"expected a 2-D array, got shape {x.shape}")
        digits = int_digits(x, self.precision)
        old = self._values
        if old is None or old.shape != x.shape or old.dtype != x.dtype or digits != self._digits:
            return self._all(x, digits)
        ne = np.not_equal(x, old)
        changed = ne[:, 0].copy()
        for k in range(1, ne.shape[1]):  # column by column: any(axis=1) over 3 values is several times slower
            changed |= ne[:, k]
        rows = np.flatnonzero(changed)
        if len(rows) > MAX_CHANGED * len(x):
            return self._all(x, digits)
        lines = self._lines.copy()
        if len(rows):
            # take/put of whole lines (one void item each): several times faster than fancy indexing
            new = format_aligned(self.prefix, np.take(x, rows, axis=0), self.precision, digits)
            line = np.dtype((np.void, lines.shape[1]))
            np.put(lines.reshape(-1).view(line), rows, new.reshape(-1).view(line))
            np.copyto(old, x)
        self._lines = lines
        self.formatted = len(rows)
        return lines.reshape(-1)

    def _all(self, x: np.ndarray, digits: int) -> np.ndarray:
        n = len(x)
        width = obj.aligned_width(self.prefix, x.shape[1], self.precision, digits)
        lines = np.empty((n, width), dtype=np.uint8)
        if self.pool is None or self.threads < 2 or n < 2 * obj.MIN_ROWS_PER_THREAD:
            format_aligned(self.prefix, x, self.precision, digits, out=lines)
        else:  # each task fills its own rows of the lines
            cuts = np.linspace(0, n, self.threads + 1).astype(int)
            jobs = [
                self.pool.submit(format_aligned, self.prefix, x[a:b], self.precision, digits, lines[a:b])
                for a, b in zip(cuts[:-1], cuts[1:])
            ]
            for job in jobs:
                job.result()
        self._values = np.array(x, copy=True)  # the caller may reuse its buffer
        self._lines, self._digits = lines, digits
        self.formatted = n
        return lines.reshape(-1)
