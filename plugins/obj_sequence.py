"""The ``obj`` back end: one Wavefront OBJ file per frame, a shared MTL, point caches and a JSON manifest.

Output folder layout (``--out DIR``)::

    DIR/<face>.mtl              materials (skin, sclera, iris, pupil, teeth), written once at start
    DIR/<prefix>0000.obj        frame 0: v, vn, vt lines, then the fixed face block (o / g / usemtl / f)
    DIR/<prefix>0001.obj        ...
    DIR/<name>.<object>.pc2     with ``--set cache=pc2`` (or ``.mdd``): every frame of one object
                                (skin, eyes, teeth), for Blender's Mesh Cache modifier on frame 0's objects
    DIR/manifest.json           ``complete: true`` only once every file of the run is whole

The file formats are free functions in :mod:`facs_engine.formats` (``obj``, ``pc2``, ``mdd``); names,
stale frames and temp files are :class:`facs_engine.frame_files.FrameFiles`' business. This module
only orchestrates: what never changes between frames (face block, texture coordinates, MTL) is built
once in ``start``; a frame formats only the position and normal lines that changed since the frame
before (:class:`facs_engine.formats.row_text.RowText`), and its file is written by a background
thread (:class:`facs_engine.write_behind.WriteBehind`) while the next frame is posed and formatted.

Outputs never lie: before anything else is written, ``start`` replaces an earlier ``manifest.json`` by
one saying ``complete: false`` and removes temp files that killed runs left; every file is written
atomically (temporary file + rename); a frame is listed in the manifest only once its file is whole on
disk, and the first failed write stops the ones after it; a cache is assembled under a temporary name
and renamed at a successful finish, and only then is the manifest marked complete. A kill -9 at any
moment leaves whole files and a manifest that tells the truth.
"""

from __future__ import annotations

import json
import os
import re
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, BinaryIO, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from facs_engine.atomic import atomic_writer, temp_name, write_atomic
from facs_engine.backend import Backend
from facs_engine.errors import FacsError
from facs_engine.face_mesh import FaceMesh
from facs_engine.formats import mdd, pc2
from facs_engine.formats.obj import FaceRun, check_finite, face_block, format_row_blocks, mtl_text, obj_name
from facs_engine.formats.row_text import RowText
from facs_engine.frame import Frame, SequenceInfo
from facs_engine.frame_files import FrameFiles
from facs_engine.normals import VertexNormals
from facs_engine.uv import skin_uv
from facs_engine.write_behind import WriteBehind

from .materials import MATERIALS, OTHER_MATERIAL  # MTL: Kd, Ks, Ns

MANIFEST = "manifest.json"
MANIFEST_FORMAT = "facs-engine obj sequence"
MANIFEST_VERSION = 2
#: metres per unit of the written files
UNIT_SCALE = {"cm": 0.01, "m": 1.0}
CACHE_EXTENSIONS = ("pc2", "mdd")
_UNFINISHED = "the run writing this folder has not finished (or was killed)"


def _safe_name(text: str, fallback: str = "face") -> str:
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", text).lstrip(".")
    return name or fallback


class ObjOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")

    normals: bool = Field(True, description="write per-vertex normals (vn) and v//vn face indices")
    uv: bool = Field(True, description="write the skin's texture coordinates (vt): the lattice's (column, row)")
    units: Literal["cm", "m"] = Field(
        "cm", description="length unit of the files: cm (the engine's) or m (Blender and Unity assume metres)"
    )
    cache: Literal["none", "pc2", "mdd"] = Field(
        "none", description="also write a point cache per object (skin, eyes, teeth) for Blender's Mesh Cache modifier"
    )
    precision: int = Field(5, ge=1, le=9, description="decimals of positions and normals")
    prefix: str = Field(
        "frame_",
        pattern=r"^(?:[A-Za-z0-9_-][A-Za-z0-9_.-]*)?$",
        description="file name prefix of the frames (letters, digits, '_', '-', '.')",
    )
    fsync: bool = Field(False, description="fsync every file (durable against power loss, slower)")
    threads: int = Field(
        0, ge=0, le=64, description="threads: 0 = one per CPU (at most 4), 1 = none (frames formatted and written in turn)"
    )


class _CacheBody:
    """The frames of one object's point cache, streamed to a temporary file; the header goes on at the end."""

    def __init__(self, path: Path, fmt: str, vertices: np.ndarray):
        self.path, self.fmt, self.vertices = path, fmt, vertices
        self.tmp = temp_name(path)
        self.file: BinaryIO = open(self.tmp, "xb")
        self.count = 0

    def add(self, positions: np.ndarray) -> None:
        p = positions[self.vertices]
        self.file.write(pc2.pc2_frame(p) if self.fmt == "pc2" else mdd.mdd_frame(p))
        self.count += 1

    def commit(self, fps: float, fsync: bool) -> None:
        """Header + frames, atomically at ``path``."""
        self.file.close()
        n = len(self.vertices)
        if self.fmt == "pc2":
            header = pc2.pc2_header(n, self.count, 0.0, 1.0)
        else:
            header = mdd.mdd_header(np.arange(self.count) / fps, n)
        try:
            with atomic_writer(self.path, fsync=fsync) as out, open(self.tmp, "rb") as body:
                out.write(header)
                while chunk := body.read(1 << 22):
                    out.write(chunk)
        finally:
            self.tmp.unlink(missing_ok=True)

    def discard(self) -> None:
        self.file.close()
        self.tmp.unlink(missing_ok=True)


class ObjSequence(Backend):
    """Wavefront OBJ sequence: ``<prefix>NNNN.obj`` per frame, ``<face>.mtl``, caches and ``manifest.json``."""

    name = "obj"
    description = "Wavefront OBJ file per frame (objects skin/eyes/teeth, v, vn, vt), a shared MTL, PC2/MDD caches, manifest.json"
    Options = ObjOptions
    options: ObjOptions

    @classmethod
    def estimate_bytes(cls, options: BaseModel, info: SequenceInfo) -> int:
        # ~12 bytes a number at the default precision: v (3), vn (3), vt (2) per vertex, f 9 per triangle.
        per_frame = 12 * (8 * len(info.mesh.rest) + 9 * len(info.mesh.triangles))
        return per_frame * info.frame_count

    def __init__(self, options: BaseModel, out: Path | None):
        super().__init__(options, out)
        self._started = False
        self._pool: ThreadPoolExecutor | None = None
        self._stage: ThreadPoolExecutor | None = None
        self._writer: WriteBehind | None = None
        self._written: list[dict[str, Any]] = []
        self._caches: list[_CacheBody] = []

    # -- lifecycle ---------------------------------------------------------------------------------
    def start(self, info: SequenceInfo) -> None:
        o = self.options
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
        self._scale = UNIT_SCALE["cm"] / UNIT_SCALE[o.units]  # the engine's positions are cm
        self.files = FrameFiles(self.out, o.prefix, "obj", info.frame_count)
        self._written = []
        self.mtl_file = f"{_safe_name(info.face)}.mtl"
        self._objects = _objects(mesh)
        self._cache_names = {
            obj: f"{_safe_name(info.name, 'sequence')}.{obj_name(obj)}" for obj in self._objects
        }

        # First the truth: an earlier manifest must not vouch for this run's mix of files.
        self._write_manifest(complete=False, error=_UNFINISHED)
        # Temp files of killed runs: also those of other sequences' caches and other faces' MTLs here.
        self.files.remove_temp([MANIFEST, "*.mtl", *(f"*.{ext}" for ext in CACHE_EXTENSIONS)])

        threads = o.threads or min(4, os.cpu_count() or 1)
        self._threads = threads
        self._pool = ThreadPoolExecutor(threads, thread_name_prefix="obj-format") if threads > 1 else None
        # Frame k is written while frame k+1 is computed; two waiting frames are enough to keep the disk busy.
        self._writer = WriteBehind(depth=2, fsync=o.fsync) if threads > 1 else None
        # The normals and their text, in frame order on one thread, overlap the positions' text.
        self._stage = ThreadPoolExecutor(1, thread_name_prefix="obj-normals") if self._writer is not None else None
        self._v_lines = RowText(b"v", o.precision, self._pool, threads)
        self._vn_lines = RowText(b"vn", o.precision, self._pool, threads)
        try:
            material_of = _material_names(mesh)
            self._write_mtl(mesh, sorted(set(material_of.values())))
            order, runs = _face_runs(mesh, material_of, self._objects)
            tris = np.asarray(mesh.triangles, dtype=np.int64)
            if len(tris) and (tris.min() < 0 or tris.max() >= self._n_vertices):
                raise FacsError("backend obj: the mesh has triangle indices outside its vertices")
            n_uv = mesh.n_skin if o.uv else 0
            self._face_block = face_block(tris[order], runs, normals=o.normals, n_uv=n_uv, pool=self._pool, threads=threads)
            self._vt = b""
            if o.uv:
                uv = skin_uv(mesh).astype(np.float64)
                uv[:, 1] = 1.0 - uv[:, 1]  # OBJ's v grows upward (skin_uv is in image convention)
                self._vt = b"".join(p.tobytes() for p in format_row_blocks(b"vt", uv, 6))
            self._mtllib = f"mtllib {self.mtl_file}\n".encode()
            self._normals = (
                VertexNormals(self._n_vertices, mesh.triangles, mesh.skin, info.creases) if o.normals else None
            )
            if o.cache != "none":
                self._caches = [
                    _CacheBody(self.out / f"{self._cache_names[obj]}.{o.cache}", o.cache, idx)
                    for obj, idx in self._objects.items()
                ]
        except BaseException:
            self._close(ok=False)
            raise
        self._started = True

    def frame(self, frame: Frame) -> None:
        v = np.asarray(frame.vertices)
        if v.shape != (self._n_vertices, 3):
            raise FacsError(f"frame {frame.index}: vertices have shape {v.shape}, the mesh needs ({self._n_vertices}, 3)")
        check_finite(v, f"frame {frame.index}: vertices")
        pos = v if self._scale == 1.0 else v.astype(np.float64) * self._scale
        normal_lines: Any = b""
        if self._normals is not None:
            if self._stage is not None:  # on its own thread, beside the positions' text; the writer waits for it
                normal_lines = self._stage.submit(self._normal_lines, np.array(v, copy=True), frame.index)
            else:
                normal_lines = self._normal_lines(v, frame.index)
        chunks: list[Any] = [self._header(frame), self._mtllib, self._v_lines(pos), normal_lines, self._vt, self._face_block]
        file = self.files.name(frame.index)
        entry = {
            "index": int(frame.index),
            "time": float(frame.time),
            "file": file,
            "intensities": {str(k): float(val) for k, val in frame.intensities.items()},
            "clamped": [str(c) for c in frame.clamped],
        }
        for cache in self._caches:
            cache.add(pos)
        if self._writer is None:
            write_atomic(self.out / file, chunks, fsync=self.options.fsync)
            self._written.append(entry)
        else:  # listed once the file is whole on disk
            self._writer.submit(self.out / file, chunks, lambda: self._written.append(entry))

    def _normal_lines(self, v: np.ndarray, index: int) -> np.ndarray:
        """The ``vn`` lines of frame ``index``'s (V, 3) vertices (one call at a time: both keep state)."""
        nrm = self._normals(v)
        check_finite(nrm, f"frame {index}: normals")
        return self._vn_lines(nrm)

    def finish(self, error: BaseException | None) -> None:
        if not self._started:
            return
        self._started = False
        try:
            caches = self._close(ok=error is None)
        except BaseException as exc:
            self._write_manifest(complete=False, error=str(exc) or type(exc).__name__)
            raise
        if error is None:
            self.files.remove_stale(f["file"] for f in self._written)
            self._remove_stale_caches(caches)
        self._write_manifest(
            complete=error is None, error=None if error is None else (str(error) or type(error).__name__), caches=caches
        )

    # -- helpers -----------------------------------------------------------------------------------
    def _close(self, ok: bool) -> dict[str, str]:
        """Wait for the frame writes (raising the first failure when ``ok``), stop the threads; commit the
        caches (``ok``) or discard them. Returns object -> cache file written."""
        writer, self._writer = self._writer, None
        failure: BaseException | None = None
        if writer is not None:
            try:
                writer.drain(raise_errors=ok)
            except BaseException as exc:  # noqa: BLE001 - raised below, once the caches are discarded
                failure, ok = exc, False
            finally:
                writer.close()
        if self._stage is not None:  # idle: every write waited for its frame's normals
            self._stage.shutdown(wait=True, cancel_futures=True)
            self._stage = None
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        caches, self._caches = self._caches, []
        written: dict[str, str] = {}
        try:
            for obj, cache in zip(self._objects, caches):
                if ok:
                    cache.commit(self.info.fps, self.options.fsync)
                    written[obj] = cache.path.name
                else:
                    cache.discard()
        finally:
            for cache in caches:
                if not cache.file.closed:
                    cache.discard()
        if failure is not None:
            raise failure
        return written

    def _remove_stale_caches(self, written: dict[str, str]) -> None:
        """A cache of this sequence that this run did not write (another format, cache=none) would lie."""
        keep = set(written.values())
        for stem in self._cache_names.values():
            for ext in CACHE_EXTENSIONS:
                path = self.out / f"{stem}.{ext}"
                if path.name not in keep and path.is_file():
                    path.unlink(missing_ok=True)

    def _write_manifest(self, complete: bool, error: str | None, caches: dict[str, str] | None = None) -> None:
        info, o = self.info, self.options
        manifest: dict[str, Any] = {
            "format": MANIFEST_FORMAT,
            "version": MANIFEST_VERSION,
            "name": info.name,
            "face": info.face,
            "fps": float(info.fps),
            "units": o.units,
            "frame_count": len(self._written),
            "mtl": self.mtl_file,
            "objects": {obj: int(len(idx)) for obj, idx in self._objects.items()},
            "caches": caches or {},
            "options": o.model_dump(),
            "actuators": list(info.actuators),
            "complete": complete,
            "frames": self._written,
        }
        if error is not None:
            manifest["error"] = error
        data = json.dumps(manifest, indent=1, allow_nan=False).encode() + b"\n"
        write_atomic(self.out / MANIFEST, data, fsync=o.fsync)

    def frame_file(self, index: int) -> str:
        """File name of frame ``index``: the prefix and the index zero-padded to at least 4 digits."""
        return self.files.name(index)

    def _header(self, frame: Frame) -> bytes:
        name = json.dumps(self.info.name)
        return (
            f"# facs-engine obj sequence {name} frame {frame.index} time {frame.time:.6f} units {self.options.units}\n"
        ).encode()

    def _write_mtl(self, mesh: FaceMesh, used: list[str]) -> None:
        iris_by_part = {obj_name(f"iris_{p.replace('.', '_')}"): tuple(c) for p, c in mesh.iris_colors.items()}
        iris = next(iter(mesh.iris_colors.values()), MATERIALS["iris"][0])
        materials = {}
        for mat in list(MATERIALS) + [m for m in used if m not in MATERIALS]:
            kd, ks, ns = MATERIALS.get(mat, OTHER_MATERIAL)
            if mat == "iris":
                kd = tuple(iris)
            elif mat in iris_by_part:
                kd, ks, ns = iris_by_part[mat], MATERIALS["iris"][1], MATERIALS["iris"][2]
            materials[mat] = (kd, ks, ns)
        text = mtl_text(materials, f"facs-engine materials of face {json.dumps(self.info.face)}")
        write_atomic(self.out / self.mtl_file, text.encode(), fsync=self.options.fsync)


# -- the mesh's objects, groups and materials ----------------------------------------------------------
def _objects(mesh: FaceMesh) -> dict[str, np.ndarray]:
    """OBJ object (a part's group: skin, eyes, teeth) -> its vertex indices, ascending (as Blender orders them)."""
    ranges: dict[str, list[np.ndarray]] = {}
    for part in mesh.parts:
        ranges.setdefault(part.group, []).append(np.arange(*part.vertices))
    return {g: np.sort(np.concatenate(r)) for g, r in ranges.items()}


def _material_names(mesh: FaceMesh) -> dict[tuple[str, str], str]:
    """(part name, part material) -> MTL material name; irises of different colours get one each."""
    colours = {tuple(c) for c in mesh.iris_colors.values()}
    names: dict[tuple[str, str], str] = {}
    for part in mesh.parts:
        for mat, _, _ in part.materials:
            if mat == "iris" and len(colours) > 1 and part.name in mesh.iris_colors:
                names[(part.name, mat)] = obj_name(f"iris_{part.name.replace('.', '_')}")
            else:
                names[(part.name, mat)] = obj_name(mat)
    return names


def _face_runs(mesh: FaceMesh, material_of: dict[tuple[str, str], str], objects) -> tuple[np.ndarray, list[FaceRun]]:
    """Triangle order (each object's triangles together, otherwise the mesh's order) and its runs."""
    t = len(mesh.triangles)
    labels: list[tuple[str, str]] = [("default", "default")]  # (group, material); uncovered triangles
    label_of = np.zeros(t, dtype=np.int64)
    for part in mesh.parts:
        a, b = part.triangles
        default = {"skin": "skin", "teeth": "teeth", "eyes": "sclera"}.get(part.group, part.group)
        labels.append((part.group, obj_name(default)))
        label_of[a:b] = len(labels) - 1
        for mat, ma, mb in part.materials:
            labels.append((part.group, material_of[(part.name, mat)]))
            label_of[ma:mb] = len(labels) - 1
    rank = {g: k for k, g in enumerate(["default", *objects])}
    group_rank = np.asarray([rank[g] if g in rank else 0 for g, _ in labels])[label_of]
    order = np.argsort(group_rank, kind="stable")
    lab = label_of[order]
    starts = np.flatnonzero(np.r_[True, lab[1:] != lab[:-1]]) if t else np.zeros(0, int)
    ends = np.r_[starts[1:], t]
    runs = [FaceRun(int(a), int(b), labels[lab[a]][0], labels[lab[a]][0], labels[lab[a]][1]) for a, b in zip(starts, ends)]
    return order, runs
