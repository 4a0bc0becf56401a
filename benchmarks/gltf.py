"""Benchmark the ``gltf`` back end.

    python benchmarks/gltf.py [--frames 240] [--levels 2] [--repeats 3]

1. The shipped ``smile`` timeline as a .glb end to end: the CLI in a fresh process
   (``python -m facs_engine render smile --backend gltf``; goal < 1 s), the same with the ``obj`` back
   end (the start-up and posing every back end pays), and ``facs_engine.render`` in this process
   (library loaded: rig compiled, frames posed, file written).
2. The default face refined everywhere (``refine_face``, LEVELS corner-cutting levels in rows and
   columns: ~100k skin points at 2 row levels and 3 column levels), ``smile`` re-timed to FRAMES frames:
   the rig compile, then the export alone (posing every frame + morph/joint extraction + writing;
   goal < 5 s). Best of REPEATS.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from facs_engine.api import load_library, render, resolve_target
from facs_engine.backend import run_backend
from facs_engine.models.face import SubdivisionStep
from facs_engine.rig import Rig
from facs_engine.scheduler import Scheduler
from facs_engine_plugins.gltf_backend import GltfBackend


def best(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--frames", type=int, default=240)
    ap.add_argument("--row-levels", type=int, default=2)
    ap.add_argument("--col-levels", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    print(f"load: {os.getloadavg()[0]:.2f} (1-min), {os.cpu_count()} CPUs")
    tmp = Path(tempfile.mkdtemp(prefix="facs-gltf-bench-"))

    cli = [sys.executable, "-m", "facs_engine", "render", "smile", "--backend", "gltf", "--out", str(tmp / "smile.glb")]
    t_cli = best(lambda: subprocess.run(cli, check=True, capture_output=True), args.repeats)
    obj = [sys.executable, "-m", "facs_engine", "render", "smile", "--backend", "obj", "--out", str(tmp / "obj")]
    t_obj = best(lambda: subprocess.run(obj, check=True, capture_output=True), args.repeats)
    lib = load_library()
    t_api = best(lambda: render("smile", "gltf", tmp / "smile.glb", library=lib, progress=False), args.repeats)
    size = (tmp / "smile.glb").stat().st_size
    print(f"smile.glb ({size / 1e6:.2f} MB): CLI end to end {t_cli:.3f} s (goal < 1 s, {t_cli / 1.0:.2f} of it); "
          f"render() with the library loaded {t_api:.3f} s; the same CLI with the obj back end {t_obj:.3f} s "
          f"(gltf / obj: {t_cli / t_obj:.2f})")

    face = lib.face()
    n, m = len(face.lattice.rows), len(face.lattice.rows[0])
    steps = [SubdivisionStep(rows=(0, n - 1), levels=args.row_levels), SubdivisionStep(cols=(0, m - 1), levels=args.col_levels)]
    big = face.model_copy(update={"subdivision": steps})
    t = time.perf_counter()
    rig = Rig(big, lib.action_units())
    t_compile = time.perf_counter() - t
    target = resolve_target("smile", lib)
    fps = target.fps * args.frames / len(target.states)
    target = resolve_target("smile", lib, fps=fps)
    states = target.states

    def export() -> None:
        sched = Scheduler(rig, lib)
        backend = GltfBackend(GltfBackend.Options(), tmp / "big.glb")
        run_backend(backend, sched.info("big", fps, len(states)), sched.frames(states, fps))

    t_export = best(export, args.repeats)
    size = (tmp / "big.glb").stat().st_size
    print(f"refined face: {rig.mesh.n_skin} skin points ({len(rig.mesh.rest)} vertices), {len(states)} frames: "
          f"rig compile {t_compile:.2f} s; export {t_export:.2f} s (goal < 5 s, {t_export / 5.0:.2f} of it), "
          f"{size / 1e6:.1f} MB")


if __name__ == "__main__":
    main()
