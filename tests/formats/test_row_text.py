"""Lines reused between frames: always the bytes that formatting every row gives."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import facs_engine.formats.obj as obj
from facs_engine.formats.obj import format_lines, format_rows
from facs_engine.formats.row_text import RowText


def frames(count: int, rows: int = 3000, seed: int = 0, share: float = 0.1, runs: int = 20):
    """Positions that change in a few runs of rows per frame (as a face does), float32."""
    rng = np.random.default_rng(seed)
    x = (rng.normal(size=(rows, 3)) * 8).astype(np.float32)
    out = [x.copy()]
    for _ in range(count - 1):
        x = x.copy()
        width = max(1, int(share * rows / runs))
        for start in rng.integers(0, rows - width, runs):
            x[start : start + width] += rng.normal(scale=0.05, size=(width, 3)).astype(np.float32)
        out.append(x)
    return out


@pytest.mark.parametrize("share, runs", [(0.1, 20), (0.02, 3), (0.6, 30), (0.2, 400)])
def test_every_frame_equals_formatting_every_row(share, runs):
    text = RowText(b"v", 5)
    for x in frames(8, share=share, runs=runs):
        assert text(x).tobytes() == format_rows(b"v", x, 5).tobytes()


def test_only_changed_rows_are_formatted_and_equal_frames_cost_nothing():
    xs = frames(3, share=0.05, runs=5)
    text = RowText(b"vn", 4)
    text(xs[0])
    assert text.formatted == len(xs[0])
    text(xs[1])
    changed = int((xs[1] != xs[0]).any(axis=1).sum())
    assert 0 < text.formatted == changed < len(xs[0]) // 10
    same = text(xs[1].copy())
    assert text.formatted == 0 and same.tobytes() == format_rows(b"vn", xs[1], 4).tobytes()


def test_changes_at_the_ends_a_new_shape_and_the_sign_of_zero():
    x = np.zeros((50, 3))
    text = RowText(b"v", 3)
    text(x)
    y = x.copy()
    y[0, 0], y[-1, 2] = 1.5, -2.25
    assert text(y).tobytes() == format_rows(b"v", y, 3).tobytes()
    z = -y  # -0.0 compares equal to 0.0 and writes the same text
    assert text(z).tobytes() == format_rows(b"v", z, 3).tobytes()
    assert text(z[:7]).tobytes() == format_rows(b"v", z[:7], 3).tobytes()  # fewer rows: formatted anew
    assert text(z[:7].astype(np.float32)).tobytes() == format_rows(b"v", z[:7], 3).tobytes()


def test_the_pool_formats_every_row_alike(monkeypatch):
    monkeypatch.setattr(obj, "MIN_ROWS_PER_THREAD", 100)
    with ThreadPoolExecutor(3) as pool:
        text = RowText(b"v", 5, pool, 3)
        for x in frames(3, rows=2000, share=0.9, runs=50):
            assert text(x).tobytes() == format_rows(b"v", x, 5).tobytes()


def test_format_lines_gives_each_line_offset():
    x = np.random.default_rng(2).normal(scale=30, size=(777, 3))
    text, offsets = format_lines(b"v", x, 4, block_rows=100)
    lines = text.tobytes().split(b"\n")[:-1]
    assert text.tobytes() == format_rows(b"v", x, 4).tobytes()
    assert offsets[0] == 0 and np.diff(offsets).tolist() == [len(line) + 1 for line in lines]
    empty, at = format_lines(b"v", np.zeros((0, 3)), 4)
    assert empty.size == 0 and at.tolist() == [0]
