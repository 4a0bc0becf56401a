"""How long a refined face takes to load (issue 11, goal 3).

    .venv/bin/python benchmarks/face_load.py [--repeats 5]

Three ways to the same 99k-point face (the shipped default face refined by 2 row levels everywhere and
3 column levels over columns 0..26; a 2.6 MB file when written):

* **design + subdivision**: the design face file with those steps under ``subdivision:``, loaded
  (``Library.load``), then refined as ``load_rig`` does (``refine_face``): the goal's reference;
* **written refined face**: the file ``facs-engine subdivide`` writes, loaded with the numeric fast
  path for its rows (:mod:`facs_engine.point_blocks`); goal <= 0.5 s and about the reference;
* **written, without the fast path**: the same file through YAML alone (what it cost before).

Each is ``Library.load([file], shipped=False)`` (read, parse, validate, cross-checks); best of REPEATS,
with the CPU time of the best run. The machine's load is printed: on a shared machine the wall
figures move with it.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import facs_engine.library as library
from facs_engine.library import Library
from facs_engine.subdivision import refine_face
from facs_engine.subdivision_cli import write_face_yaml

ROOT = Path(__file__).resolve().parents[1]
STEPS = [{"rows": [0, 54], "levels": 2}, {"cols": [0, 26], "levels": 3}]
GOAL_SECONDS = 0.5


def best(fn, repeats: int) -> tuple[float, float]:
    """(best wall s, its CPU s)."""
    out = (math.inf, math.inf)
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        fn()
        out = min(out, (time.perf_counter() - t, time.process_time() - c))
    return out


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)
    print(f"load before: {'/'.join(f'{x:.2f}' for x in os.getloadavg())}, {os.cpu_count()} CPUs")
    tmp = Path(tempfile.mkdtemp(prefix="facs-face-load-"))
    design_text = (ROOT / "au_library" / "faces" / "default.yaml").read_text()
    design = tmp / "design.yaml"
    design.write_text(design_text.replace("face: default", "face: design", 1)
                      + "subdivision:\n" + "".join(f"  - {step}\n".replace("'", "") for step in STEPS))
    face = Library.load([design], shipped=False).face("design")
    refined_face = refine_face(face)
    written = write_face_yaml(refined_face.model_copy(update={"face": "written"}), tmp / "written.yaml")
    n, m = refined_face.lattice.shape
    print(f"refined: {n} x {m} designed half, {n * (2 * m - 2) + 1} skin points; written file "
          f"{written.stat().st_size / 1e6:.2f} MB")

    t_design = best(lambda: Library.load([design], shipped=False), args.repeats)
    t_refine = best(lambda: refine_face(face), args.repeats)
    t_written = best(lambda: Library.load([written], shipped=False), args.repeats)
    fast = library.ARRAY_FIELDS
    library.ARRAY_FIELDS = ()
    try:
        t_plain = best(lambda: Library.load([written], shipped=False), min(args.repeats, 2))
    finally:
        library.ARRAY_FIELDS = fast
    reference = t_design[0] + t_refine[0]
    print(f"design face + subdivision: {reference:.3f} s (load {t_design[0]:.3f} s + refine {t_refine[0]:.3f} s; "
          f"CPU {t_design[1] + t_refine[1]:.3f} s)")
    print(f"written refined face:      {t_written[0]:.3f} s (CPU {t_written[1]:.3f} s); "
          f"{t_written[0] / reference:.2f}x the design + subdivision; {t_written[0] / GOAL_SECONDS:.2f} of the "
          f"{GOAL_SECONDS} s goal")
    print(f"written, YAML alone:       {t_plain[0]:.3f} s (CPU {t_plain[1]:.3f} s); the fast path is "
          f"{t_plain[0] / t_written[0]:.0f}x faster")
    print(f"load after: {'/'.join(f'{x:.2f}' for x in os.getloadavg())}")
    for p in tmp.iterdir():
        p.unlink()
    tmp.rmdir()


if __name__ == "__main__":
    sys.exit(main())
