"""Wavefront OBJ and MTL writing as free functions on arrays (vectorised; no per-vertex Python).

Numbers become fixed-point integers (``rint(x * 10**precision)``), digits come from a 4-digit lookup
table, lines are laid out in a fixed-width byte grid and compacted with a boolean mask. A written number
parses back (``float(text)``) to exactly ``np.round(x, precision)`` for float64 ``x``. Rows are
formatted in cache-sized blocks; with a thread pool the blocks of big arrays are spread over threads
(numpy releases the GIL in the heavy loops). :func:`format_aligned` writes the same numbers right-aligned
in columns instead (``v   1.50000 -12.25000   0.00000``, every line one length): the OBJ sequence's
``v`` and ``vn`` lines, so that a frame rewrites a changed row's line in place
(:mod:`facs_engine.formats.row_text`).

A file is assembled as::

    # header                      (optional)
    mtllib NAME.mtl               (optional)
    v x y z ...                   positions (V lines)
    vn x y z ...                  normals (V lines, optional; index = vertex index)
    vt u v ...                    texture coordinates of the first U vertices (optional; index = vertex index)
    o OBJECT / g GROUP / usemtl MATERIAL / f a/a/a ...     the face block (:func:`face_block`)

``o`` lines make Blender's importer (and others) split the file into objects; a face uses ``a/a/a`` when
all its vertices have texture coordinates, else ``a//a`` (``a/a`` and ``a`` without normals).
"""

from __future__ import annotations

import re
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from ..atomic import write_atomic
from ..errors import FacsError

#: Largest |x| * 10**precision written exactly (float64 integers are exact below 2**53).
_MAX_SCALED = float(2**53)
#: Below this many rows per thread, formatting stays on the calling thread.
_MIN_ROWS_PER_THREAD = 20000
#: Rows formatted at a time: the byte grids of a block stay in the CPU caches (about 2x faster).
BLOCK_ROWS = 8192

_POW10 = 10 ** np.arange(19, dtype=np.int64)
#: _LUT4[k] = the four ASCII digits of k (0000..9999), viewed as one uint32 per entry.
_LUT4 = (
    np.stack([(np.arange(10000) // 10**k) % 10 for k in (3, 2, 1, 0)], axis=1).astype(np.uint8) + ord("0")
)
_LUT4_U32 = np.ascontiguousarray(_LUT4).view(np.uint32).ravel()



# -- vectorised number formatting -------------------------------------------------------------------
def _digits(n: np.ndarray, width: int) -> np.ndarray:
    """(..., width) uint8 ASCII digits of non-negative int64 ``n`` (each < 10**width), zero-padded."""
    flat = np.ascontiguousarray(n, dtype=np.int64).ravel()
    groups = -(-width // 4)
    packed = np.empty((flat.size, groups), dtype=np.uint32)
    rest = flat
    for g in range(groups - 1, 0, -1):
        rest, low = np.divmod(rest, 10000)
        packed[:, g] = np.take(_LUT4_U32, low)  # take: fancy indexing costs several times more
    packed[:, 0] = np.take(_LUT4_U32, rest)
    chars = packed.view(np.uint8).reshape(flat.size, 4 * groups)[:, 4 * groups - width :]
    return chars.reshape(n.shape + (width,))


def _n_digits(value: int) -> int:
    return len(str(int(value)))


def _significant(n: np.ndarray, width: int) -> np.ndarray:
    """(..., width) bool: which of ``_digits(n, width)``'s columns are not leading zeros (the last always is)."""
    thresholds = _POW10[width - 1 :: -1].copy() if width else _POW10[:0].copy()
    thresholds[-1] = 0
    return n[..., None] >= thresholds


def _template(prefix: bytes, line_w: int) -> np.ndarray:
    """(line_w,) uint8: a line's constant bytes so far: the prefix and the newline."""
    template = np.zeros(line_w, dtype=np.uint8)
    template[: len(prefix)] = np.frombuffer(prefix, dtype=np.uint8)
    template[-1] = ord("\n")
    return template


def _fill(template: np.ndarray, rows: int, out: np.ndarray | None = None) -> np.ndarray:
    """(rows, W) uint8 lines filled with ``template`` (into ``out``, C-contiguous, when given)."""
    if out is not None and not (out.flags.c_contiguous and out.dtype == np.uint8):
        raise ValueError("out must be a C-contiguous uint8 array")  # reshape(-1) below must be a view
    grid = np.empty((rows, len(template)), dtype=np.uint8) if out is None else out
    # Doubling copies of the first row: broadcasting a short row over many is ~10x slower in numpy.
    flat = grid.reshape(-1)
    w = len(template)
    if flat.size:
        flat[:w] = template
    done = w
    while done < flat.size:
        n = min(done, flat.size - done)
        flat[done : done + n] = flat[:n]
        done += n
    return grid


def _grid(template: np.ndarray, rows: int) -> tuple[np.ndarray, np.ndarray]:
    """(rows, W) uint8 lines filled with ``template``, and the (rows, W) keep-mask, all True."""
    return _fill(template, rows), np.ones((rows, len(template)), dtype=bool)


def check_finite(values: np.ndarray, what: str) -> None:
    """Raise FacsError if ``values`` holds NaN or infinity."""
    bad = ~np.isfinite(values)
    if bad.any():
        rows = np.unique(np.nonzero(bad)[0])
        first = ", ".join(str(int(r)) for r in rows[:5]) + (", ..." if len(rows) > 5 else "")
        raise FacsError(f"{what}: {len(rows)} row(s) hold NaN or infinite values (rows {first})")


def format_rows(prefix: bytes, values: np.ndarray, precision: int) -> np.ndarray:
    """``prefix x y z\\n`` lines for (N, K) finite ``values``, fixed-point with ``precision`` decimals.

    Returns a 1-D uint8 array of ASCII. Negative zero is written unsigned; the caller checks finiteness
    (:func:`check_finite`). Raises FacsError if a value is too large to be written exactly.
    """
    laid = _row_grid(prefix, values, precision)
    return np.zeros(0, dtype=np.uint8) if laid is None else laid[0][laid[1]]


# -- fixed-width lines: every number right-aligned in its column -------------------------------------
_BLANK, _MINUS, _POINT = ord(" "), ord("-"), ord(".")


def int_digits(values: np.ndarray, precision: int) -> int:
    """Integer digits (at least 1) that the largest |value| of finite ``values`` needs at ``precision`` decimals.

    Raises FacsError if a value is too large to be written exactly.
    """
    x = np.asarray(values)
    p = int(precision)
    # rint(|x| * 10**p) is monotone in |x|: scaling the peak gives the peak of the scaled values.
    peak = float(np.rint(float(np.abs(x).max()) * float(10**p))) if x.size else 0.0
    if not peak < _MAX_SCALED:
        raise FacsError(f"a value of magnitude {peak / 10**p:g} is too large to write with {p} decimals")
    return _n_digits(int(peak) // 10**p)


def aligned_width(prefix: bytes, columns: int, precision: int, digits: int) -> int:
    """Bytes of one :func:`format_aligned` line, its newline included."""
    return len(prefix) + columns * (digits + precision + 3) + 1


def format_aligned(
    prefix: bytes, values: np.ndarray, precision: int, digits: int, out: np.ndarray | None = None
) -> np.ndarray:
    """(N, W) uint8 lines ``prefix   x  -y   z\\n`` of (N, K) finite ``values``: every line W bytes long.

    Each number is fixed-point with ``precision`` decimals, right-aligned in a field of ``digits +
    precision + 3`` bytes (a blank, then blanks, the sign and the integer digits, ``'.'``, the decimals),
    like C's ``%*.*f``; ``digits`` is at least :func:`int_digits` of the values (ValueError otherwise).
    A number parses back to ``np.round(x, precision)`` as :func:`format_rows`' does, and a line's bytes
    depend on its own values and ``digits`` only, so a changed row's line can overwrite its old one in
    place. Negative zero is written unsigned. ``out``: a C-contiguous (N, W) uint8 array to fill.
    """
    x = np.asarray(values, dtype=np.float64)
    if x.ndim != 2:
        raise ValueError(f"expected a 2-D array, got shape {x.shape}")
    rows, k = x.shape
    p, dint = int(precision), int(digits)
    line_w = aligned_width(prefix, k, p, dint)
    if out is not None and out.shape != (rows, line_w):
        raise ValueError(f"out has shape {out.shape}, the lines need {(rows, line_w)}")
    template = _template(prefix, line_w)
    fw = dint + p + 3
    pw = len(prefix)
    for c in range(k):
        b = pw + c * fw
        template[b : b + 2 + dint] = _BLANK
        template[b + 2 + dint] = _POINT
    grid = _fill(template, rows, out)
    if rows == 0:
        return grid
    s = np.rint(x * float(10**p)).astype(np.int64)
    n = np.abs(s)
    if int(n.max()) >= 10 ** (dint + p):
        raise ValueError(f"a value needs more than {dint} integer digits")
    digits_ = _digits(n, dint + p)  # (rows, k, dint + p)
    neg = s < 0
    blank = np.uint8(_BLANK)
    for c in range(k):
        b = pw + c * fw
        col, nc, negc = digits_[:, c], n[:, c], neg[:, c]
        # Always shown: the last integer digit and the decimals (long strided copies, column by column).
        for j in range(dint - 1, dint + p):
            grid[:, b + 2 + j + (j >= dint)] = col[:, j]
        # Bytes b+1 .. b+dint: blanks, the sign just before the first digit shown, the leading digits.
        shown_next = None  # whether the byte after this one shows a digit (None: always, the last digit)
        for j in range(dint - 1, -1, -1):
            sign_here = negc if shown_next is None else negc & shown_next
            if j == 0:
                grid[:, b + 1] = np.where(sign_here, np.uint8(_MINUS), blank)
                break
            shown = nc >= _POW10[p + dint - j]  # integer digit j-1 is not a leading zero
            grid[:, b + 1 + j] = np.where(shown, col[:, j - 1], np.where(sign_here, np.uint8(_MINUS), blank))
            shown_next = shown
    return grid


def _row_grid(prefix: bytes, values: np.ndarray, precision: int) -> tuple[np.ndarray, np.ndarray] | None:
    """The fixed-width byte grid of :func:`format_rows`' lines and its keep-mask (None for no rows)."""
    x = np.asarray(values, dtype=np.float64)
    if x.ndim != 2:
        raise ValueError(f"expected a 2-D array, got shape {x.shape}")
    rows, k = x.shape
    if rows == 0:
        return None
    p = int(precision)
    scaled = np.rint(x * float(10**p))
    peak = float(np.abs(scaled).max())
    if not peak < _MAX_SCALED:
        raise FacsError(f"a value of magnitude {peak / 10**p:g} is too large to write with {p} decimals")
    s = scaled.astype(np.int64)
    n = np.abs(s)
    dint = _n_digits(int(peak) // 10**p)
    width = dint + p
    digits = _digits(n, width)  # (rows, k, width)

    # One line is prefix, then per column ' ', sign, dint integer digits, '.', p fraction digits, then
    # '\n'. Constant bytes come from a template row; digits and the keep-mask are filled column by
    # column (long strided 1-D copies are fast in numpy, small inner dimensions are not).
    fw = 3 + width
    pw = len(prefix)
    line_w = pw + k * fw + 1
    template = _template(prefix, line_w)
    for c in range(k):
        b = pw + c * fw
        template[b : b + 3] = (ord(" "), ord("-"), ord("0"))
        template[b + 2 + dint] = ord(".")
    grid, keep = _grid(template, rows)
    for c in range(k):
        b = pw + c * fw
        np.less(s[:, c], 0, out=keep[:, b + 1])
        col = digits[:, c]
        for j in range(dint):
            grid[:, b + 2 + j] = col[:, j]
        for j in range(p):
            grid[:, b + 3 + dint + j] = col[:, dint + j]
        for j in range(dint - 1):  # leading zeros of the integer part (its last digit always shows)
            np.greater_equal(n[:, c], _POW10[p + dint - 1 - j], out=keep[:, b + 2 + j])
    return grid, keep


def format_int_lines(prefix: bytes, ints: np.ndarray, repeat: int = 1, joiner: bytes = b"//") -> tuple[np.ndarray, np.ndarray]:
    """``prefix a b c\\n`` lines of non-negative (N, K) ints; each int written ``repeat`` times joined by ``joiner``.

    ``repeat=2, joiner=b"//"`` gives OBJ's ``f a//a b//b c//c``. Returns (1-D uint8 ASCII, (N+1,) line offsets).
    """
    ints = np.asarray(ints, dtype=np.int64)
    rows, k = ints.shape
    if ints.size and ints.min() < 0:
        raise ValueError("format_int_lines writes non-negative integers only")
    width = _n_digits(int(ints.max())) if ints.size else 1
    digits = _digits(ints, width)
    jw = len(joiner)
    tw = width * repeat + jw * (repeat - 1)  # one token: a//a
    fw = 1 + tw
    pw = len(prefix)
    line_w = pw + k * fw + 1
    template = _template(prefix, line_w)
    starts = []  # column of each int's first digit
    for c in range(k):
        pos = pw + c * fw
        template[pos] = ord(" ")
        pos += 1
        for r in range(repeat):
            if r:
                template[pos : pos + jw] = np.frombuffer(joiner, dtype=np.uint8)
                pos += jw
            starts.append((c, pos))
            pos += width
    grid, keep = _grid(template, rows)
    for c, pos in starts:  # column by column: long 1-D copies (see format_rows)
        col = digits[:, c]
        for j in range(width):
            grid[:, pos + j] = col[:, j]
        for j in range(width - 1):
            np.greater_equal(ints[:, c], _POW10[width - 1 - j], out=keep[:, pos + j])
    offsets = np.zeros(rows + 1, dtype=np.int64)
    np.cumsum(np.count_nonzero(keep, axis=1), out=offsets[1:])
    return grid[keep], offsets


def format_row_blocks(prefix: bytes, values: np.ndarray, precision: int, block_rows: int = 0) -> list[np.ndarray]:
    """:func:`format_rows` over blocks of ``block_rows`` rows (cache-sized); the pieces, in order."""
    block_rows = block_rows or BLOCK_ROWS
    return [format_rows(prefix, values[a : a + block_rows], precision) for a in range(0, len(values), block_rows)]


def format_int_line_blocks(
    prefix: bytes, ints: np.ndarray, repeat: int = 1, joiner: bytes = b"//", block_rows: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`format_int_lines` over cache-sized blocks of rows, joined: (ASCII, (N+1,) line offsets)."""
    block_rows = block_rows or BLOCK_ROWS
    if len(ints) <= block_rows:
        return format_int_lines(prefix, ints, repeat, joiner)
    parts = [format_int_lines(prefix, ints[a : a + block_rows], repeat, joiner) for a in range(0, len(ints), block_rows)]
    return join_lines(parts)


def join_lines(parts: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    texts = [t for t, _ in parts]
    base = np.cumsum([0] + [len(t) for t in texts[:-1]])
    offsets = np.concatenate([np.zeros(1, dtype=np.int64)] + [o[1:] + b for (_, o), b in zip(parts, base)])
    return np.concatenate(texts), offsets



# -- parallel formatting -------------------------------------------------------------------------------
#: Below this many rows per thread, formatting stays on the calling thread.
MIN_ROWS_PER_THREAD = 20000


def format_rows_parallel(prefix: bytes, values: np.ndarray, precision: int, pool: Executor | None = None, threads: int = 1) -> list:
    """:func:`format_row_blocks` of ``values``, split over ``threads`` tasks of ``pool`` for big arrays.

    Returns the pieces in order: arrays, or futures of lists of arrays (:func:`gather` resolves them),
    so the caller can compute something else while the pool works.
    """
    if pool is None or threads < 2 or len(values) < MIN_ROWS_PER_THREAD * 2:
        return format_row_blocks(prefix, values, precision)
    bounds = np.linspace(0, len(values), threads + 1).astype(int)
    return [pool.submit(format_row_blocks, prefix, values[a:b], precision) for a, b in zip(bounds[:-1], bounds[1:])]


def gather(parts: Iterable[Any]) -> list[np.ndarray]:
    """The arrays of :func:`format_rows_parallel`'s pieces, in order (waits for futures)."""
    out: list[np.ndarray] = []
    for part in parts:
        out += part.result() if isinstance(part, Future) else [part]
    return out


def _int_lines(ints: np.ndarray, repeat: int, joiner: bytes, pool: Executor | None, threads: int) -> tuple[np.ndarray, np.ndarray]:
    if pool is None or threads < 2 or len(ints) < MIN_ROWS_PER_THREAD * 2:
        return format_int_line_blocks(b"f", ints, repeat, joiner)
    bounds = np.linspace(0, len(ints), threads + 1).astype(int)
    futures = [pool.submit(format_int_line_blocks, b"f", ints[a:b], repeat, joiner) for a, b in zip(bounds[:-1], bounds[1:])]
    return join_lines([f.result() for f in futures])


# -- OBJ -------------------------------------------------------------------------------------------------
def obj_name(name: str) -> str:
    """A name usable after ``o`` / ``g`` / ``usemtl`` / ``newmtl`` (OBJ names end at the first blank)."""
    return re.sub(r"\s", "_", name) or "default"


@dataclass(frozen=True)
class FaceRun:
    """Triangles ``start .. end-1`` belong to one object, group and material."""

    start: int
    end: int
    object: str
    group: str
    material: str


def face_block(
    triangles: np.ndarray,
    runs: Sequence[FaceRun],
    *,
    normals: bool = True,
    n_uv: int = 0,
    pool: Executor | None = None,
    threads: int = 1,
) -> bytes:
    """The ``o`` / ``g`` / ``usemtl`` / ``f`` lines of (T, 3) 0-based ``triangles``, in triangle order.

    ``runs`` cover 0..T in order; a statement is written only where its value changes, so give the
    triangles of one object contiguously (a repeated ``o`` makes a second object in most readers).
    Triangles whose vertices are all below ``n_uv`` reference texture coordinates (``a/a/a``).
    """
    tris = np.asarray(triangles, dtype=np.int64)
    t = len(tris)
    if t == 0:
        return b""
    if tris.min() < 0:
        raise FacsError("obj: triangle indices must be non-negative")
    covered = sorted((r.start, r.end) for r in runs)
    if not covered or covered[0][0] != 0 or covered[-1][1] != t or any(a[1] != b[0] for a, b in zip(covered, covered[1:])):
        raise ValueError("face_block: runs must cover the triangles contiguously from 0")
    with_uv = tris.max(axis=1) < n_uv
    one = tris + 1
    if normals:
        plain, textured = (2, b"//"), (3, b"/")
    else:
        plain, textured = (1, b""), (2, b"/")
    # Each run is formatted in one call per token kind; runs that mix kinds are split where the kind changes.
    out: list[bytes] = []
    obj = group = material = None
    for r in sorted(runs, key=lambda r: r.start):
        if r.object != obj:
            out.append(f"o {obj_name(r.object)}\n".encode())
            obj, group, material = r.object, None, None
        if r.group != group:
            out.append(f"g {obj_name(r.group)}\n".encode())
            group, material = r.group, None
        if r.material != material:
            out.append(f"usemtl {obj_name(r.material)}\n".encode())
            material = r.material
        kind = with_uv[r.start : r.end]
        edges = np.flatnonzero(np.diff(kind)) + 1
        for a, b in zip(np.r_[0, edges] + r.start, np.r_[edges, r.end - r.start] + r.start):
            repeat, joiner = textured if with_uv[a] else plain
            text, _ = _int_lines(one[a:b], repeat, joiner, pool, threads)
            out.append(text.tobytes())
    return b"".join(out)


def vertex_lines(
    vertices: np.ndarray,
    normals: np.ndarray | None = None,
    uv: np.ndarray | None = None,
    *,
    precision: int = 5,
    uv_precision: int = 6,
    pool: Executor | None = None,
    threads: int = 1,
    label: str = "",
) -> list[np.ndarray]:
    """``v`` (and ``vn``, ``vt``) lines of (V, 3) ``vertices``, (V, 3) ``normals``, (U, 2) ``uv``; the pieces in order.

    Raises FacsError (its message starts with ``label``) if a value is NaN or infinite. Positions are formatted on ``pool`` while the
    normals and texture coordinates are formatted on the calling thread.
    """
    check_finite(vertices, f"{label}vertices")
    parts = format_rows_parallel(b"v", vertices, precision, pool, threads)
    rest: list[np.ndarray] = []
    if normals is not None:
        check_finite(normals, f"{label}normals")
        rest += gather(format_rows_parallel(b"vn", normals, precision, pool, threads))
    if uv is not None:
        check_finite(uv, f"{label}texture coordinates")
        rest += format_row_blocks(b"vt", uv, uv_precision)
    return gather(parts) + rest


def obj_bytes(
    vertices: np.ndarray,
    triangles: np.ndarray,
    runs: Sequence[FaceRun] | None = None,
    *,
    normals: np.ndarray | None = None,
    uv: np.ndarray | None = None,
    precision: int = 5,
    mtllib: str | None = None,
    header: str | None = None,
) -> bytes:
    """A whole OBJ file of one mesh: (V, 3) vertices, (T, 3) 0-based triangles, optional normals and uv.

    ``runs`` default to one object ``mesh`` with material ``default``; ``uv`` (U, 2) covers vertices 0..U-1.
    """
    tris = np.asarray(triangles)
    runs = runs if runs is not None else [FaceRun(0, len(tris), "mesh", "mesh", "default")]
    head = (f"# {header}\n" if header else "") + (f"mtllib {mtllib}\n" if mtllib else "")
    pieces = vertex_lines(vertices, normals, uv, precision=precision)
    block = face_block(tris, runs, normals=normals is not None, n_uv=0 if uv is None else len(uv))
    return b"".join([head.encode(), *(p.tobytes() for p in pieces), block])


def write_obj(path: str | Path, *args, fsync: bool = False, **kwargs) -> int:
    """Write :func:`obj_bytes` ``(*args, **kwargs)`` to ``path`` atomically; returns the byte count."""
    return write_atomic(path, obj_bytes(*args, **kwargs), fsync=fsync)


# -- MTL -------------------------------------------------------------------------------------------------
def mtl_text(materials: dict[str, tuple[Sequence[float], float, float]], header: str | None = None) -> str:
    """MTL text: per material ``name -> (Kd rgb, Ks, Ns)``; Ka is 0.2 Kd, opaque (d 1), illum 2."""
    lines = [f"# {header}"] if header else []
    for name, (kd, ks, ns) in materials.items():
        lines += [
            "",
            f"newmtl {obj_name(name)}",
            "Ka " + " ".join(f"{0.2 * c:.4f}" for c in kd),
            "Kd " + " ".join(f"{c:.4f}" for c in kd),
            f"Ks {ks:.4f} {ks:.4f} {ks:.4f}",
            f"Ns {ns:.1f}",
            "d 1.0",
            "illum 2",
        ]
    return "\n".join(lines) + "\n"
