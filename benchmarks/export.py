"""Benchmark the ``obj`` back end against a naive per-line f-string OBJ writer.

    python benchmarks/export.py [--frames N] [--rows 224] [--cols 224] [--repeats 3] [--precision 5]

Builds a synthetic head (an ellipsoid lattice of ROWS x COLS designed points, mirrored: ~100k vertices
at 224 x 224, plus two eyes), poses N frames (rest + small noise, float32), and writes them

* with the ObjSequence back end (vectorised formatting, precomputed face block, atomic writes), and
* with a naive writer that formats every line with f-strings each frame (same v / vn / g / usemtl / f
  content, normals from the same VertexNormals), and, to isolate the number formatting, the naive
  writer again with the face block precomputed.

Each variant runs REPEATS times into a fresh temporary folder; the best run counts. MB/s is output
bytes (10**6) per second of wall time for the whole frame loop, normals included.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from facs_engine.backend import run_backend
from facs_engine.face_mesh import build_face_mesh
from facs_engine.frame import Frame, SequenceInfo
from facs_engine.models.face import FaceRig
from facs_engine.normals import VertexNormals
from facs_engine_plugins.obj_sequence import ObjSequence


def ellipsoid_rows(n: int, m: int, rx: float = 8.0, ry: float = 11.0, rz: float = 9.0) -> list:
    """An n x m designed half of an ellipsoid head (same construction as tests/conftest.py)."""
    theta = math.pi * (np.arange(n) + 1) / (n + 1)
    phi = math.pi * np.arange(m) / (m - 1)
    x = rx * np.outer(np.sin(theta), np.sin(phi))
    x[:, [0, m - 1]] = 0.0
    y = ry * np.repeat(np.cos(theta)[:, None], m, axis=1)
    z = rz * np.outer(np.sin(theta), np.cos(phi))
    return np.stack([x, y, z], axis=-1).tolist()


def big_face(n: int, m: int) -> FaceRig:
    return FaceRig.model_validate(
        {
            "schema_version": 1,
            "face": "bench",
            "lattice": {"crown": [0.0, 11.0, 0.0], "rows": ellipsoid_rows(n, m), "creases": []},
            "components": {
                "eye": {
                    "kind": "eye",
                    "radius": 1.2,
                    "iris_radius": 0.6,
                    "pupil_radius": 0.25,
                    "place": {"translate": [3.0, 2.0, 7.5]},
                }
            },
        }
    )


def make_frames(rest: np.ndarray, count: int, seed: int = 0) -> list[Frame]:
    rng = np.random.default_rng(seed)
    frames = []
    for i in range(count):
        v = (rest + rng.normal(scale=0.05, size=rest.shape)).astype(np.float32)
        frames.append(Frame(i, i / 30.0, v, {"AU12": 0.5 * (i % 3), "AU6": 0.25}, np.zeros(0, np.float32)))
    return frames


# -- the naive reference writer --------------------------------------------------------------------
def naive_face_block(mesh, normals: bool = True) -> str:
    lines = []
    group = material = None
    for part in mesh.parts:
        for mat, a, b in part.materials:
            if part.group != group:
                lines.append(f"g {part.group}\n")
                group, material = part.group, None
            if mat != material:
                lines.append(f"usemtl {mat}\n")
                material = mat
            for t0, t1, t2 in (mesh.triangles[a:b] + 1).tolist():
                if normals:
                    lines.append(f"f {t0}//{t0} {t1}//{t1} {t2}//{t2}\n")
                else:
                    lines.append(f"f {t0} {t1} {t2}\n")
    return "".join(lines)


def naive_write(folder: Path, info: SequenceInfo, frames, normals: VertexNormals, p: int, precomputed_faces: str | None) -> int:
    total = 0
    for fr in frames:
        lines = [f"# frame {fr.index}\n", f"mtllib {info.face}.mtl\n"]
        for x, y, z in fr.vertices.tolist():
            lines.append(f"v {x:.{p}f} {y:.{p}f} {z:.{p}f}\n")
        for x, y, z in normals(fr.vertices).tolist():
            lines.append(f"vn {x:.{p}f} {y:.{p}f} {z:.{p}f}\n")
        lines.append(precomputed_faces if precomputed_faces is not None else naive_face_block(info.mesh))
        data = "".join(lines).encode()
        (folder / f"naive_{fr.index:04d}.obj").write_bytes(data)
        total += len(data)
    return total


def folder_bytes(folder: Path, suffix: str = ".obj") -> int:
    return sum(p.stat().st_size for p in folder.iterdir() if p.name.endswith(suffix))


def best_of(repeats: int, run) -> tuple[float, int]:
    """(best seconds, bytes) of ``run(folder) -> bytes`` over fresh temporary folders."""
    best, nbytes = math.inf, 0
    for _ in range(repeats):
        folder = Path(tempfile.mkdtemp(prefix="facs-bench-"))
        try:
            t0 = time.perf_counter()
            nbytes = run(folder)
            best = min(best, time.perf_counter() - t0)
        finally:
            shutil.rmtree(folder, ignore_errors=True)
    return best, nbytes


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--rows", type=int, default=224)
    ap.add_argument("--cols", type=int, default=224)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--precision", type=int, default=5)
    args = ap.parse_args(argv)

    print(f"cpu threads the obj back end uses by default: {min(4, os.cpu_count() or 1)}")
    print(f"machine: {platform.platform()}; {platform.processor() or platform.machine()}; "
          f"{os.cpu_count()} CPUs; Python {platform.python_version()}; numpy {np.__version__}")
    t0 = time.perf_counter()
    mesh = build_face_mesh(big_face(args.rows, args.cols))
    print(f"mesh: {mesh.rest.shape[0]} vertices, {len(mesh.triangles)} triangles "
          f"(built in {time.perf_counter() - t0:.1f} s)")
    frames = make_frames(mesh.rest, args.frames)
    info = SequenceInfo("bench", 30.0, len(frames), mesh, "bench", ())
    p = args.precision

    def run_obj(folder: Path) -> int:
        backend = ObjSequence(ObjSequence.parse_options({"precision": p}), folder)
        run_backend(backend, info, frames)
        return folder_bytes(folder)

    def run_obj_1(folder: Path) -> int:
        backend = ObjSequence(ObjSequence.parse_options({"precision": p, "threads": 1}), folder)
        run_backend(backend, info, frames)
        return folder_bytes(folder)

    def run_obj_frames_only(folder: Path) -> int:  # start() (face block, MTL) excluded from the timing
        backend = ObjSequence(ObjSequence.parse_options({"precision": p}), folder)
        backend.start(info)
        t0 = time.perf_counter()
        for fr in frames:
            backend.frame(fr)
        run_obj_frames_only.seconds = time.perf_counter() - t0
        backend.finish(None)
        return folder_bytes(folder)

    normals = VertexNormals(mesh.rest.shape[0], mesh.triangles, mesh.skin, ())
    faces = naive_face_block(mesh)

    def run_naive(folder: Path) -> int:
        return naive_write(folder, info, frames, normals, p, None)

    def run_naive_pre(folder: Path) -> int:
        return naive_write(folder, info, frames, normals, p, faces)

    t_obj, b_obj = best_of(args.repeats, run_obj)
    t_obj1, b_obj1 = best_of(args.repeats, run_obj_1)
    frames_only = []
    for _ in range(args.repeats):
        best_of(1, run_obj_frames_only)
        frames_only.append(run_obj_frames_only.seconds)
    t_obj_frames = min(frames_only)
    t_naive, b_naive = best_of(args.repeats, run_naive)
    t_pre, b_pre = best_of(args.repeats, run_naive_pre)

    # Formatting alone (no file system, no normals): the v lines of one frame.
    from facs_engine.formats.obj import format_row_blocks, format_rows

    v = frames[0].vertices
    t_fmt = min(_timed(lambda: format_row_blocks(b"v", v, p)) for _ in range(max(5, args.repeats)))
    t_fmt_naive = min(
        _timed(lambda: "".join(f"v {x:.{p}f} {y:.{p}f} {z:.{p}f}\n" for x, y, z in v.tolist()).encode())
        for _ in range(args.repeats)
    )
    v_bytes = format_rows(b"v", v, p).size

    mb = 1e6
    n = len(frames)
    print(f"frames: {n}, precision {p}, best of {args.repeats}")
    print(f"bytes per frame: obj {b_obj / n / mb:.2f} MB, naive {b_naive / n / mb:.2f} MB")
    rows = [
        ("obj back end (start + frames + finish)", t_obj, b_obj),
        ("obj back end (frames only)", t_obj_frames, b_obj),
        ("obj back end, threads=1 (start..finish)", t_obj1, b_obj1),
        ("naive f-string writer", t_naive, b_naive),
        ("naive, face block precomputed", t_pre, b_pre),
    ]
    for label, t, b in rows:
        print(f"  {label:40s} {b / t / mb:8.1f} MB/s   {t / n * 1e3:8.1f} ms/frame")
    print(f"ratio obj / naive: {(b_obj / t_obj) / (b_naive / t_naive):.1f}x "
          f"(vs naive with precomputed faces: {(b_obj / t_obj) / (b_pre / t_pre):.1f}x)")
    print(f"v-line formatting only, one thread ({v.shape[0]} vertices, {v_bytes / mb:.2f} MB): vectorised "
          f"{v_bytes / t_fmt / mb:.1f} MB/s ({t_fmt * 1e3:.1f} ms), f-string {v_bytes / t_fmt_naive / mb:.1f} MB/s "
          f"({t_fmt_naive * 1e3:.1f} ms)")


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


if __name__ == "__main__":
    sys.exit(main())
