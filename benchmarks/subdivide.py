"""Local subdivision (paper §1.2): time to refine a face and to recompile its rig afterwards.

    python benchmarks/subdivide.py [--repeat 3] [--no-validate-big]

Uses the shipped default face (au_library/faces/default.yaml) with the library's AUs when they load,
else a synthetic 48x34 ellipsoid head with 30 muscles. For 1, 2 and 3 levels, everywhere (all rows
and columns) and locally (the middle third of the rows x the front third of the columns), it prints
the refined lattice, the skin points, the time of the lattice refinement alone (numpy), of the whole
``refine_face`` (validated FaceRig, every index remapped; also without pydantic's per-point
validation), and of ``load_rig`` on the refined face, with ratios to the coarse rig. A last case
refines past one million skin points and checks it takes under 2 s.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from _synthetic import all_muscles_au, synthetic_face  # noqa: E402

from facs_engine.models.face import FaceRig  # noqa: E402
from facs_engine.plugins import Plugins  # noqa: E402
from facs_engine.rig import load_rig  # noqa: E402
from facs_engine.subdivision import refine_face, subdivide_lattice  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def best_of(fn, repeat: int):
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def load_face():
    """(face, aus, label): the default face and library AUs, or the synthetic fallback."""
    path = ROOT / "au_library" / "faces" / "default.yaml"
    if path.is_file():
        try:
            from facs_engine.api import load_library

            lib = load_library(plugins=Plugins(entry_points=False))
            return lib.face("default"), lib.action_units(), f"default face ({path.relative_to(ROOT)})"
        except Exception as exc:  # the library is being authored: fall back to the face file alone
            from facs_engine.yamlio import read_document, validate

            face = validate(read_document(path), FaceRig)
            note = f"default face ({path.relative_to(ROOT)}; library AUs unavailable: {type(exc).__name__})"
            return face, all_muscles_au(face), note
    # ~48 x 34 designed half: V = n*m + n*(m-2) + 1 ~ 3121.
    face = synthetic_face(48 * 34 + 48 * 32 + 1, muscles=30)
    return face, all_muscles_au(face), "synthetic ellipsoid head (default face missing)"


def skin_points(n: int, m: int) -> int:
    return n * m + n * (m - 2) + 1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-validate-big", action="store_true", help="skip the validated refine of the 1M case")
    args = ap.parse_args()
    face, aus, label = load_face()
    builtin = Plugins(entry_points=False)  # the default face's actuator kinds are all built in
    n, m = face.lattice.shape
    print(f"{label}: {n}x{m} designed half, {skin_points(n, m)} skin points, {len(face.muscles)} muscles, {len(aus)} AUs")
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}, {os.cpu_count()} CPUs")
    t_rig0, _ = best_of(lambda: load_rig(face, aus=aus, plugins=builtin), args.repeat)
    print(f"coarse rig compile: {t_rig0 * 1e3:.1f} ms\n")
    half = np.asarray(face.lattice.rows, dtype=np.float64)
    everywhere = {"rows": [0, n - 1], "cols": [0, m - 1]}
    local = {"rows": [n // 3, 2 * n // 3], "cols": [0, m // 3]}
    head = f"{'case':28s} {'lattice':>11s} {'skin pts':>9s} {'lattice':>9s} {'refine_face':>11s} {'no-valid.':>9s} {'rig':>9s} {'rig/coarse':>10s} {'us/pt':>6s}"
    print(head)
    print("-" * len(head))
    for where, rng in (("everywhere", everywhere), ("local " + _fmt(local), local)):
        for levels in (1, 2, 3):
            steps = [dict(rng, levels=levels)]
            t_lat, _ = best_of(lambda: subdivide_lattice(half, steps, creases=face.lattice.creases), args.repeat)
            t_ref, fine = best_of(lambda: refine_face(face, steps), args.repeat)
            t_nov, _ = best_of(lambda: refine_face(face, steps, validate=False), args.repeat)
            t_rig, _ = best_of(lambda: load_rig(fine, aus=aus, plugins=builtin), args.repeat)
            n2, m2 = fine.lattice.shape
            V = skin_points(n2, m2)
            print(
                f"{where + f' x{levels}':28s} {f'{n2}x{m2}':>11s} {V:9d} {t_lat * 1e3:7.1f}ms {t_ref * 1e3:9.1f}ms "
                f"{t_nov * 1e3:7.1f}ms {t_rig * 1e3:7.1f}ms {t_rig / t_rig0:9.1f}x {t_ref / V * 1e6:6.2f}"
            )
    # Past a million skin points: 5 levels of rows, 4 of columns, everywhere.
    steps = [{"cols": [0, m - 1], "levels": 4}, {"rows": [0, n - 1], "levels": 5}]
    t_lat, _ = best_of(lambda: subdivide_lattice(half, steps, creases=face.lattice.creases), 1)
    t_nov, fine = best_of(lambda: refine_face(face, steps, validate=False), 1)
    n2, m2 = fine.lattice.shape
    V = skin_points(n2, m2)
    print(f"\n1M case: rows x32 (5 levels), cols x16 (4 levels) -> {n2}x{m2} designed half, {V} skin points")
    print(f"  lattice refinement (numpy)          {t_lat:6.3f} s")
    print(f"  refine_face, no per-point validation {t_nov:6.3f} s   {'OK' if t_nov < 2 else 'SLOW'}: target < 2 s for >= 1M points")
    if not args.no_validate_big:
        t_ref, fine = best_of(lambda: refine_face(face, steps), 1)
        print(f"  refine_face, validated FaceRig       {t_ref:6.3f} s   {'OK' if t_ref < 2 else 'SLOW'}")
    t_rig, _ = best_of(lambda: load_rig(fine, aus=aus, plugins=builtin), 1)
    print(f"  rig recompile                        {t_rig:6.3f} s   ({t_rig / t_rig0:.0f}x the coarse rig, {V / skin_points(n, m):.0f}x the points)")


def _fmt(step: dict) -> str:
    return "r{}:{} c{}:{}".format(*step["rows"], *step["cols"])


if __name__ == "__main__":
    main()
