"""The ``obj`` back end: one Wavefront OBJ file per frame, a shared MTL file and a JSON manifest.

Output folder layout (``--out DIR``)::

    DIR/<face>.mtl           materials (skin, sclera, iris, pupil, teeth), written once at start
    DIR/<prefix>0000.obj     frame 0: v lines, vn lines, then the fixed face block (g / usemtl / f)
    DIR/<prefix>0001.obj     ...
    DIR/manifest.json        written at finish: frames written, their AU intensities, complete or not

Everything that never changes between frames (the face block, the material names, the MTL file) is
built once in ``start``; a frame only formats its vertex positions and normals. That formatting is
vectorised: numbers become fixed-point integers (``rint(x * 10**precision)``), digits come from a
4-digit lookup table, lines are laid out in a fixed-width byte grid and compacted with a boolean mask.
A written number parses back (``float(text)``) to exactly ``np.round(x, precision)`` for float64 ``x``.
Rows are formatted in cache-sized blocks, and (``threads`` > 1) the positions are formatted on a
thread pool while the calling thread computes the normals; the file is written after all of it.

Every file is written atomically (temporary file + rename), so a failed frame never leaves a
truncated ``.obj``.
"""

from __future__ import annotations

import json
import os
import re
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from facs_engine.backend import Backend
from facs_engine.errors import FacsError
from facs_engine.face_mesh import FaceMesh
from facs_engine.frame import Frame, SequenceInfo
from facs_engine.hookspecs import hookimpl
from facs_engine.normals import VertexNormals

from .atomic import write_atomic
from .materials import MATERIALS, OTHER_MATERIAL  # MTL: Kd, Ks, Ns; Ka is 0.2 * Kd, d (opacity) 1

MANIFEST = "manifest.json"
MANIFEST_FORMAT = "facs-engine obj sequence"
MANIFEST_VERSION = 1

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
        packed[:, g] = _LUT4_U32[low]
    packed[:, 0] = _LUT4_U32[rest]
    chars = packed.view(np.uint8).reshape(flat.size, 4 * groups)[:, 4 * groups - width :]
    return chars.reshape(n.shape + (width,))


def _n_digits(value: int) -> int:
    return len(str(int(value)))


def _significant(n: np.ndarray, width: int) -> np.ndarray:
    """(..., width) bool: which of ``_digits(n, width)``'s columns are not leading zeros (the last always is)."""
    thresholds = _POW10[width - 1 :: -1].copy() if width else _POW10[:0].copy()
    thresholds[-1] = 0
    return n[..., None] >= thresholds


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
    x = np.asarray(values, dtype=np.float64)
    if x.ndim != 2:
        raise ValueError(f"expected a 2-D array, got shape {x.shape}")
    rows, k = x.shape
    if rows == 0:
        return np.zeros(0, dtype=np.uint8)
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
    template = np.zeros(line_w, dtype=np.uint8)
    template[:pw] = np.frombuffer(prefix, dtype=np.uint8)
    template[-1] = ord("\n")
    for c in range(k):
        b = pw + c * fw
        template[b : b + 3] = (ord(" "), ord("-"), ord("0"))
        template[b + 2 + dint] = ord(".")
    grid = np.empty((rows, line_w), dtype=np.uint8)
    keep = np.empty((rows, line_w), dtype=bool)
    grid[:] = template
    keep[:] = True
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
    return grid[keep]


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
    template = np.zeros(line_w, dtype=np.uint8)
    template[:pw] = np.frombuffer(prefix, dtype=np.uint8)
    template[-1] = ord("\n")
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
    grid = np.empty((rows, line_w), dtype=np.uint8)
    keep = np.empty((rows, line_w), dtype=bool)
    grid[:] = template
    keep[:] = True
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
    return _join_lines(parts)


def _join_lines(parts: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    texts = [t for t, _ in parts]
    base = np.cumsum([0] + [len(t) for t in texts[:-1]])
    offsets = np.concatenate([np.zeros(1, dtype=np.int64)] + [o[1:] + b for (_, o), b in zip(parts, base)])
    return np.concatenate(texts), offsets


# -- the back end ------------------------------------------------------------------------------------
def _safe_name(text: str, fallback: str = "face") -> str:
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", text).lstrip(".")
    return name or fallback


def _mtl_name(name: str) -> str:
    """A material name without white space (OBJ names end at the first blank)."""
    return re.sub(r"\s", "_", name) or "default"


class ObjSequence(Backend):
    """Wavefront OBJ sequence: ``<prefix>NNNN.obj`` per frame, ``<face>.mtl`` and ``manifest.json``."""

    name = "obj"
    description = "Wavefront OBJ file per frame (v, vn, groups skin/eyes/teeth), a shared MTL and manifest.json"

    class Options(BaseModel):
        model_config = ConfigDict(extra="forbid")

        normals: bool = Field(True, description="write per-vertex normals (vn) and v//vn face indices")
        precision: int = Field(5, ge=1, le=9, description="decimals of positions and normals")
        prefix: str = Field(
            "frame_",
            pattern=r"^(?:[A-Za-z0-9_-][A-Za-z0-9_.-]*)?$",
            description="file name prefix of the frames (letters, digits, '_', '-', '.')",
        )
        fsync: bool = Field(False, description="fsync every file (durable against power loss, slower)")
        threads: int = Field(
            0, ge=0, le=64, description="formatting threads; 0 = one per CPU (at most 4), 1 = no threads"
        )

    options: Options

    def __init__(self, options: BaseModel, out: Path | None):
        super().__init__(options, out)
        self._started = False
        self._pool: ThreadPoolExecutor | None = None
        self._written: list[dict[str, Any]] = []

    # -- lifecycle ---------------------------------------------------------------------------------
    def start(self, info: SequenceInfo) -> None:
        if self.out is None:
            raise FacsError("backend obj: needs an output folder (--out DIR)")
        self.out = Path(self.out)
        try:
            self.out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise FacsError(f"backend obj: cannot create output folder {self.out}: {exc}") from None
        if not self.out.is_dir():
            raise FacsError(f"backend obj: {self.out} is not a folder")
        self.info = info
        mesh = info.mesh
        self._n_vertices = int(mesh.rest.shape[0])
        self._width = max(4, len(str(max(info.frame_count - 1, 0))))
        self._frame_re = re.compile(re.escape(self.options.prefix) + r"(\d+)\.obj")
        self._written = []
        self.mtl_file = f"{_safe_name(info.face)}.mtl"

        threads = self.options.threads or min(4, os.cpu_count() or 1)
        self._threads = threads
        self._pool = ThreadPoolExecutor(threads, thread_name_prefix="obj-format") if threads > 1 else None
        try:
            material_of = self._material_names(mesh)
            self._write_mtl(mesh, sorted(set(material_of.values())))
            self._face_block = self._build_face_block(mesh, material_of)
            self._mtllib = f"mtllib {self.mtl_file}\n".encode()
            self._normals = (
                VertexNormals(self._n_vertices, mesh.triangles, mesh.skin, info.creases)
                if self.options.normals
                else None
            )
        except BaseException:
            if self._pool is not None:
                self._pool.shutdown(wait=True, cancel_futures=True)
                self._pool = None
            raise
        self._started = True

    def frame(self, frame: Frame) -> None:
        v = np.asarray(frame.vertices)
        if v.shape != (self._n_vertices, 3):
            raise FacsError(f"frame {frame.index}: vertices have shape {v.shape}, the mesh needs ({self._n_vertices}, 3)")
        check_finite(v, f"frame {frame.index}: vertices")
        # Positions are formatted on the pool while this thread computes the normals (numpy releases
        # the GIL in the heavy loops); every result is in hand before the file is opened.
        v_parts = self._format(b"v", v)
        nrm_parts: list = []
        if self._normals is not None:
            nrm = self._normals(v)
            check_finite(nrm, f"frame {frame.index}: normals")
            nrm_parts = self._format(b"vn", nrm)
        chunks: list[Any] = [self._header(frame), self._mtllib]
        for part in v_parts + nrm_parts:
            chunks += _result(part)
        chunks.append(self._face_block)
        file = self.frame_file(frame.index)
        write_atomic(self.out / file, chunks, fsync=self.options.fsync)
        self._written.append(
            {
                "index": int(frame.index),
                "time": float(frame.time),
                "file": file,
                "intensities": {str(k): float(val) for k, val in frame.intensities.items()},
                "clamped": [str(c) for c in frame.clamped],
            }
        )

    def finish(self, error: BaseException | None) -> None:
        if not self._started:
            return
        self._started = False
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        if error is None:
            self._remove_stale()
        info = self.info
        manifest: dict[str, Any] = {
            "format": MANIFEST_FORMAT,
            "version": MANIFEST_VERSION,
            "name": info.name,
            "face": info.face,
            "fps": float(info.fps),
            "frame_count": len(self._written),
            "mtl": self.mtl_file,
            "options": self.options.model_dump(),
            "actuators": list(info.actuators),
            "complete": error is None,
            "frames": self._written,
        }
        if error is not None:
            manifest["error"] = str(error) or type(error).__name__
        data = json.dumps(manifest, indent=1, allow_nan=False).encode() + b"\n"
        write_atomic(self.out / MANIFEST, data, fsync=self.options.fsync)

    # -- helpers -----------------------------------------------------------------------------------
    def _format(self, prefix: bytes, values: np.ndarray) -> list:
        """Formatted pieces of ``values`` in order: arrays, or (with a pool) futures of lists of arrays."""
        p = self.options.precision
        if self._pool is None or len(values) < _MIN_ROWS_PER_THREAD * 2:
            return format_row_blocks(prefix, values, p)
        bounds = np.linspace(0, len(values), self._threads + 1).astype(int)
        return [self._pool.submit(format_row_blocks, prefix, values[a:b], p) for a, b in zip(bounds[:-1], bounds[1:])]

    def _format_faces(self, ints: np.ndarray, repeat: int) -> tuple[np.ndarray, np.ndarray]:
        """``format_int_lines(b"f", ...)`` in blocks, split over the pool for big meshes."""
        if self._pool is None or len(ints) < _MIN_ROWS_PER_THREAD * 2:
            return format_int_line_blocks(b"f", ints, repeat)
        bounds = np.linspace(0, len(ints), self._threads + 1).astype(int)
        futures = [self._pool.submit(format_int_line_blocks, b"f", ints[a:b], repeat) for a, b in zip(bounds[:-1], bounds[1:])]
        return _join_lines([f.result() for f in futures])

    def frame_file(self, index: int) -> str:
        """File name of frame ``index``: the prefix and the index zero-padded to at least 4 digits."""
        return f"{self.options.prefix}{index:0{self._width}d}.obj"

    def _header(self, frame: Frame) -> bytes:
        name = json.dumps(self.info.name)
        return f"# facs-engine obj sequence {name} frame {frame.index} time {frame.time:.6f}\n".encode()

    @staticmethod
    def _material_names(mesh: FaceMesh) -> dict[tuple[str, str], str]:
        """(part name, part material) -> MTL material name; irises of different colours get one each."""
        colours = {tuple(c) for c in mesh.iris_colors.values()}
        names: dict[tuple[str, str], str] = {}
        for part in mesh.parts:
            for mat, _, _ in part.materials:
                if mat == "iris" and len(colours) > 1 and part.name in mesh.iris_colors:
                    names[(part.name, mat)] = _mtl_name(f"iris_{part.name.replace('.', '_')}")
                else:
                    names[(part.name, mat)] = _mtl_name(mat)
        return names

    def _write_mtl(self, mesh: FaceMesh, used: list[str]) -> None:
        iris_by_part = {
            _mtl_name(f"iris_{p.replace('.', '_')}"): tuple(c) for p, c in mesh.iris_colors.items()
        }
        iris = next(iter(mesh.iris_colors.values()), MATERIALS["iris"][0])
        lines = [f"# facs-engine materials of face {json.dumps(self.info.face)}"]
        for mat in list(MATERIALS) + [m for m in used if m not in MATERIALS]:
            kd, ks, ns = MATERIALS.get(mat, OTHER_MATERIAL)
            if mat == "iris":
                kd = tuple(iris)
            elif mat in iris_by_part:
                kd, ks, ns = iris_by_part[mat], MATERIALS["iris"][1], MATERIALS["iris"][2]
            lines += [
                "",
                f"newmtl {mat}",
                "Ka " + " ".join(f"{0.2 * c:.4f}" for c in kd),
                "Kd " + " ".join(f"{c:.4f}" for c in kd),
                f"Ks {ks:.4f} {ks:.4f} {ks:.4f}",
                f"Ns {ns:.1f}",
                "d 1.0",
                "illum 2",
            ]
        write_atomic(self.out / self.mtl_file, ("\n".join(lines) + "\n").encode(), fsync=self.options.fsync)

    def _build_face_block(self, mesh: FaceMesh, material_of: dict[tuple[str, str], str]) -> bytes:
        """All ``g`` / ``usemtl`` / ``f`` lines, in triangle order; a statement only where its value changes."""
        tris = np.asarray(mesh.triangles, dtype=np.int64)
        t = len(tris)
        if t == 0:
            return b""
        if tris.min() < 0 or tris.max() >= self._n_vertices:
            raise FacsError("backend obj: the mesh has triangle indices outside its vertices")
        # Label every triangle with (group, material); uncovered triangles keep a default label.
        labels: list[tuple[str, str]] = [("default", "default")]
        label_of = np.zeros(t, dtype=np.int64)
        for part in mesh.parts:
            a, b = part.triangles
            default = {"skin": "skin", "teeth": "teeth", "eyes": "sclera"}.get(part.group, part.group)
            labels.append((part.group, _mtl_name(default)))
            label_of[a:b] = len(labels) - 1
            for mat, ma, mb in part.materials:
                labels.append((part.group, material_of[(part.name, mat)]))
                label_of[ma:mb] = len(labels) - 1
        lab = np.asarray([f"{g}\0{m}" for g, m in labels])[label_of]
        starts = np.flatnonzero(np.r_[True, lab[1:] != lab[:-1]])
        ends = np.r_[starts[1:], t]

        text, offsets = self._format_faces(tris + 1, repeat=2 if self.options.normals else 1)
        out: list[bytes] = []
        group = material = None
        for a, b in zip(starts, ends):
            g, m = str(lab[a]).split("\0")
            if g != group:
                out.append(f"g {_mtl_name(g)}\n".encode())
                group, material = g, None
            if m != material:
                out.append(f"usemtl {m}\n".encode())
                material = m
            out.append(text[offsets[a] : offsets[b]].tobytes())
        return b"".join(out)

    def _remove_stale(self) -> None:
        """Delete ``<prefix><digits>.obj`` files of earlier runs that this run did not write."""
        keep = {f["file"] for f in self._written}
        for path in self.out.iterdir():
            if path.name not in keep and self._frame_re.fullmatch(path.name) and path.is_file():
                try:
                    path.unlink()
                except FileNotFoundError:
                    pass


def _result(part) -> list:
    return part.result() if isinstance(part, Future) else [part]


@hookimpl
def register_backends(register):
    register(ObjSequence)
