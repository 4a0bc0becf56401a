"""Per-frame vertex normals (``facs_engine.normals.VertexNormals``) against a memory floor.

    python benchmarks/normals.py [--sizes 10000 100000 1000000] [--repeat 30]

Per size: skin points, triangles, ms per frame (best wall time; and the calling thread's CPU time)
on 1 and 2 threads, the floor (the bytes the computation must move at the copy bandwidth measured in
the same run: the gathered corners, the incidence matrix, the face and vertex normals) and the ratio.
Frames alternate between two poses that move every vertex, so each call recomputes everything. The
last columns are an expression's frames instead: a third of the face (its lower rows) moves from frame
to frame and the rest stays, where ``VertexNormals`` recomputes only around the moved vertices (1 thread).
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from _synthetic import synthetic_face  # noqa: E402
from deform import copy_bandwidth  # noqa: E402

from facs_engine.face_mesh import build_face_mesh  # noqa: E402
from facs_engine.normals import VertexNormals  # noqa: E402


def timed(fn, repeat: int) -> tuple[float, float]:
    """(best wall ms, best thread CPU ms) of ``fn()`` (on a shared machine the best is the least disturbed)."""
    fn()
    wall, cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.thread_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
    return min(wall) * 1e3, min(cpu) * 1e3


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=30)
    args = ap.parse_args()
    bandwidth = copy_bandwidth()
    print(f"# {os.cpu_count()} cpus, copy bandwidth {bandwidth / 1e9:.1f} GB/s, load {os.getloadavg()[0]:.2f} (1 min)")
    print(f"{'points':>9} {'tris':>9} | {'1 thread ms':>11} {'cpu ms':>7} | {'2 threads ms':>12} {'cpu ms':>7} | "
          f"{'floor ms':>8} {'best/floor':>10} | {'a third moves ms':>16} {'cpu ms':>7}")
    for size in args.sizes:
        mesh = build_face_mesh(synthetic_face(size))
        V, T = mesh.rest.shape[0], len(mesh.triangles)
        v = mesh.rest.astype(np.float32)
        out = np.empty_like(v)
        whole = [v * 1.001, v * 0.999]  # every vertex moves
        lower = (v[:, 1] < np.quantile(v[:, 1], 1 / 3))[:, None]
        part = [v + lower * np.float32(0.01 * k) for k in (1, 2)]  # a third of the face moves
        rows = []
        for threads, frames in ((1, whole), (2, whole), (1, part)):
            vn = VertexNormals(V, mesh.triangles, mesh.skin, (), threads=threads)
            k = iter(range(10**9))
            rows.append(timed(lambda: vn(frames[next(k) % 2], out), args.repeat))
        floor = (9 * T * 4 + vn.matrix.nnz * 8 + 3 * T * 4 + 2 * 12 * V) / bandwidth * 1e3
        best = min(r[0] for r in rows[:2])
        print(f"{V:9d} {T:9d} | {rows[0][0]:11.2f} {rows[0][1]:7.2f} | {rows[1][0]:12.2f} {rows[1][1]:7.2f} | "
              f"{floor:8.2f} {best / floor:10.1f} | {rows[2][0]:16.2f} {rows[2][1]:7.2f}", flush=True)
    print(f"# load {os.getloadavg()[0]:.2f} (1 min) at the end")


if __name__ == "__main__":
    main()
