"""Per-frame deformation time: the compiled sparse operator vs a straightforward per-point loop.

    python benchmarks/deform.py [--sizes 10000 100000 1000000] [--repeat 30]

Prints, per size, the skin points, fibres, non-zero weights, the operator's time per frame, the loop's
time (measured on a sample of points and scaled to all of them, as a full loop at 1M points takes
minutes), the ratio, points/s, and the largest difference from the float64 formula relative to head size.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from _synthetic import all_muscles_au, synthetic_face  # noqa: E402

from facs_engine.intensity import AURef  # noqa: E402
from facs_engine.plugins import Plugins  # noqa: E402
from facs_engine.rig import load_rig  # noqa: E402


def best_of(fn, repeat: int) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def loop_deform(rest, face, rig, c, sample):
    """The formula, point by point and fibre by fibre, in plain Python (the way Waters-style code reads)."""
    out = {}
    side = rig.mesh.skin.side
    for j in sample:
        # Midline points belong to both halves: each side's actuator moves them at half strength.
        share = 0.5 if side[j] == 0 else 1.0
        px, py, pz = rest[j]
        x, y, z = px, py, pz
        for k, name in enumerate(rig.actuators):
            mu = face.muscles[name.split(".")[0]]
            f = mu.fibres[0]
            sx, sy, sz = f.skin
            bx, by, bz = f.bone
            if name.endswith(".R"):
                sx, bx = -sx, -bx
            if not rig_in_block(rig, j, mu, name):
                continue
            r = math.sqrt((sx - px) ** 2 + (sy - py) ** 2 + (sz - pz) ** 2)
            if r <= mu.radius:
                b = share * math.cos(r / mu.radius * math.pi / 2)
                x += c[k] * b * (sx - bx)
                y += c[k] * b * (sy - by)
                z += c[k] * b * (sz - bz)
        out[j] = (x, y, z)
    return out


def rig_in_block(rig, j, mu, name):
    topo = rig.mesh.skin
    side = topo.side[j]
    if name.endswith(".L") and side == -1 or name.endswith(".R") and side == 1:
        return False
    return mu.block.rows[0] <= topo.row[j] <= mu.block.rows[1] and mu.block.cols[0] <= topo.col[j] <= mu.block.cols[1]


def copy_bandwidth() -> float:
    """Bytes per second of a large float32 copy (read and write counted)."""
    a = np.ones(32 * 1024 * 1024 // 4, np.float32)
    b = np.empty_like(a)
    t = best_of(lambda: np.copyto(b, a), 10)
    return 2 * a.nbytes / t


def points_by_fibres(rig, face, c):
    """The plain scipy formulation for comparison: a (V, F) weight matrix times (F, 3) c*m."""
    import scipy.sparse as sp

    from facs_engine.actuators.muscle import bending

    rows, cols, data, cm = [], [], [], []
    topo = rig.mesh.skin
    rest = rig.mesh.rest[: topo.n_vertices]
    for k, name in enumerate(rig.actuators):
        base, _, side = name.partition(".")
        mu = face.muscles[base]
        f = mu.fibres[0]
        sgn = np.array([-1.0, 1, 1]) if side == "R" else np.ones(3)
        skin, bone = np.array(f.skin) * sgn, np.array(f.bone) * sgn
        verts = topo.block_vertices(mu.block.rows, mu.block.cols, side)
        w = bending(rest[verts], skin[None], mu.radius)[:, 0]
        nz = w > 0
        rows.append(verts[nz]); cols.append(np.full(nz.sum(), k)); data.append(w[nz])
        cm.append(c[k] * (skin - bone))
    W = sp.csr_matrix((np.concatenate(data).astype(np.float32), (np.concatenate(rows), np.concatenate(cols))), shape=(len(rest), len(cm)))
    return W, np.asarray(cm, dtype=np.float32)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--loop-sample", type=int, default=3000)
    args = ap.parse_args()
    print(f"machine: {platform.machine()} {platform.processor() or ''} cpus={os.cpu_count()} python {platform.python_version()} numpy {np.__version__}")
    builtin = Plugins(entry_points=False)
    bandwidth = copy_bandwidth()
    print(f"memory copy bandwidth: {bandwidth / 1e9:.1f} GB/s (read + write)")
    print(
        f"{'points':>9} {'fibres':>6} {'nnz':>9} {'compile s':>9} {'operator ms':>11} {'scipy VxF ms':>12} "
        f"{'floor ms':>8} {'loop ms':>10} {'loop/op':>7} {'Mpoints/s':>9} {'max err/head':>12}"
    )
    for size in args.sizes:
        face = synthetic_face(size)
        t0 = time.perf_counter()
        rig = load_rig(face, aus=all_muscles_au(face), plugins=builtin)
        compile_s = time.perf_counter() - t0
        c, _, _, rot = rig.solve({AURef(1): 1.0})
        V = rig.mesh.n_skin
        op = best_of(lambda: rig.deform(c, rot), args.repeat)
        W, CM = points_by_fibres(rig, face, c)
        scipy_ms = best_of(lambda: W @ CM, args.repeat) * 1e3
        # Bytes the operator must touch: values + column indices, and the vertex array read and written.
        floor_ms = (rig.operator.nnz * 8 + V * 12 * 2) / bandwidth * 1e3
        rest = rig.mesh.rest[:V]
        rng = np.random.default_rng(1)
        sample = rng.choice(V, size=min(args.loop_sample, V), replace=False)
        t0 = time.perf_counter()
        ref = loop_deform(rest, face, rig, c.astype(np.float64), sample)
        loop = (time.perf_counter() - t0) / len(sample) * V
        got = rig.deform(c, rot)[:V].astype(np.float64)
        head = np.ptp(rest, axis=0).max()
        err = max(np.abs(got[j] - np.array(ref[j])).max() for j in sample) / head
        print(
            f"{V:9d} {rig.n_fibres:6d} {rig.operator.nnz:9d} {compile_s:9.2f} {op * 1e3:11.3f} {scipy_ms:12.3f} "
            f"{floor_ms:8.3f} {loop * 1e3:10.0f} {loop / op:7.0f} {V / op / 1e6:9.1f} {err:12.2e}"
        )


if __name__ == "__main__":
    main()
