"""Lines reused between frames: always the bytes that formatting every row gives; the aligned layout."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import facs_engine.formats.obj as obj
from facs_engine.errors import FacsError
from facs_engine.formats.obj import format_aligned, format_rows, int_digits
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


def aligned(prefix: bytes, x, precision: int) -> bytes:
    """Every row formatted (the reference RowText must equal)."""
    return format_aligned(prefix, x, precision, int_digits(x, precision)).tobytes()


@pytest.mark.parametrize("share, runs", [(0.1, 20), (0.02, 3), (0.6, 30), (0.2, 400)])
def test_every_frame_equals_formatting_every_row(share, runs):
    text = RowText(b"v", 5)
    for x in frames(8, share=share, runs=runs):
        assert text(x).tobytes() == aligned(b"v", x, 5)


def test_only_changed_rows_are_formatted_and_equal_frames_cost_nothing():
    xs = frames(3, share=0.05, runs=5)
    text = RowText(b"vn", 4)
    text(xs[0])
    assert text.formatted == len(xs[0])
    text(xs[1])
    changed = int((xs[1] != xs[0]).any(axis=1).sum())
    assert 0 < text.formatted == changed < len(xs[0]) // 10
    same = text(xs[1].copy())
    assert text.formatted == 0 and same.tobytes() == aligned(b"vn", xs[1], 4)


def test_changes_at_the_ends_a_new_shape_and_the_sign_of_zero():
    x = np.zeros((50, 3))
    text = RowText(b"v", 3)
    text(x)
    y = x.copy()
    y[0, 0], y[-1, 2] = 1.5, -2.25
    assert text(y).tobytes() == aligned(b"v", y, 3)
    z = -y  # -0.0 compares equal to 0.0 and writes the same text
    assert text(z).tobytes() == aligned(b"v", z, 3)
    assert text(z[:7]).tobytes() == aligned(b"v", z[:7], 3)  # fewer rows: formatted anew
    assert text(z[:7].astype(np.float32)).tobytes() == aligned(b"v", z[:7], 3)


def test_the_pool_formats_every_row_alike(monkeypatch):
    monkeypatch.setattr(obj, "MIN_ROWS_PER_THREAD", 100)
    with ThreadPoolExecutor(3) as pool:
        text = RowText(b"v", 5, pool, 3)
        for x in frames(3, rows=2000, share=0.9, runs=50):
            assert text(x).tobytes() == aligned(b"v", x, 5)


def test_a_frame_that_needs_other_column_widths_is_formatted_anew():
    x = np.full((40, 3), 1.25)
    text = RowText(b"v", 2)
    narrow = text(x).tobytes()
    assert narrow.splitlines()[0] == b"v  1.25  1.25  1.25"
    y = x.copy()
    y[3, 1] = -123.5  # three integer digits: every line widens
    assert text(y).tobytes() == aligned(b"v", y, 2) and text.formatted == len(y)
    assert text(y).tobytes().splitlines()[3] == b"v    1.25 -123.50    1.25"
    assert text(x).tobytes() == narrow  # and narrows again


def test_a_returned_text_never_changes_afterwards():
    xs = frames(4, share=0.2)
    text = RowText(b"v", 5)
    kept = [text(x) for x in xs]
    for x, t in zip(xs, kept):
        assert t.tobytes() == aligned(b"v", x, 5)


@pytest.mark.parametrize("precision", [1, 3, 5, 9])
def test_aligned_lines_parse_back_and_line_up(precision):
    rng = np.random.default_rng(precision)
    x = np.concatenate([rng.normal(scale=40, size=(300, 3)), [[0.0, -0.0, -1e-12], [99.9, -99.9, 0.5]]])
    x[:50] = np.round(x[:50], precision)  # exact ties of the written decimals
    digits = int_digits(x, precision)
    lines = format_aligned(b"v", x, precision, digits)
    assert lines.shape[1] == 1 + 3 * (digits + precision + 3) + 1
    rows = lines.tobytes().split(b"\n")[:-1]
    assert len(rows) == len(x) and all(r.startswith(b"v ") and not r.endswith(b" ") for r in rows)
    parsed = np.array([[float(t) for t in r.split()[1:]] for r in rows])
    np.testing.assert_array_equal(parsed, np.round(x, precision))
    # right-aligned: each number ends at the same column in every line, and reads like the compact text
    compact = format_rows(b"v", x, precision).tobytes().split(b"\n")[:-1]
    assert [r.split() for r in rows] == [c.split() for c in compact]
    assert b"-0." not in lines.tobytes().split(b"\n")[300]  # negative zero and -1e-12 are written unsigned


def test_aligned_rejects_a_narrow_width_and_too_large_values():
    x = np.array([[12.5, 0.0, 0.0]])
    assert format_aligned(b"v", x, 1, 2).tobytes() == b"v  12.5   0.0   0.0\n"
    with pytest.raises(ValueError, match="integer digits"):
        format_aligned(b"v", x, 1, 1)
    with pytest.raises(FacsError, match="too large"):
        int_digits(np.array([[1e12, 0, 0]]), 9)
    assert format_aligned(b"vn", np.zeros((0, 3)), 4, 1).shape == (0, 2 + 3 * 8 + 1)
    with pytest.raises(ValueError, match="C-contiguous"):  # a copy would be filled, not the caller's rows
        format_aligned(b"v", x, 1, 2, out=np.zeros((1, 40), dtype=np.uint8)[:, ::2])
