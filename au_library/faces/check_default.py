#!/usr/bin/env python
"""Numerical checks of the default face and the AU library, through the engine itself.

Loads the shipped library and rig (``facs_engine.load_library`` / ``load_rig``), poses every AU at E,
every shipped expression and a few combinations with ``Rig.pose``, and reports per pose: the smallest
triangle, flipped triangles, skin self-crossings, skin inside an eyeball, teeth crossing the skin, and
the motion of the AU's landmarks. Exit status 0 when everything holds (``tests/test_default_face.py``
runs it).

Run:  python au_library/faces/check_default.py [--obj DIR]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from facs_engine.api import load_library, load_rig
from facs_engine.intersect import eye_clearance, mesh_intersections, self_intersections

#: landmark: what it must do at E, per AU (with the least motion, cm; 0.2 unless given)
EXPECT = {
    1: [("inner_brow", "up")],
    2: [("outer_brow", "up")],
    4: [("inner_brow", "down"), ("inner_brow", "in"), ("mid_brow", "in"), ("mid_brow", "down", 0.1)],
    6: [("cheek", "up")],
    9: [("nostril_wing", "up")],
    10: [("upper_lip_centre", "up")],
    12: [("mouth_corner", "up"), ("mouth_corner", "out")],
    15: [("mouth_corner", "down")],
    17: [("chin", "forward", 0.15)],
    18: [("upper_lip_centre", "forward", 0.5), ("mouth_corner", "in")],
    22: [("upper_lip_centre", "forward", 0.4)],
    26: [("lower_lip_centre", "down"), ("chin", "down")],
    27: [("lower_lip_centre", "down"), ("chin", "down")],
}
COMBOS = ["AU1+AU2+AU4", "AU6+AU12+AU26", "AU10+AU15+AU27", "AU12+AU27", "AU4+AU6+AU7+AU43", "AU5+AU7",
          "AU6+AU7+AU43", "AU12+AU25+AU26", "AU17+AU24", "AU18+AU27"]


def check_pose(rig, v: np.ndarray) -> dict:
    """Figures of one posed head ``v`` (V, 3): min area cm², flips, self-crossings, eye clearance cm, teeth crossings."""
    n = rig.mesh.n_skin
    T = rig.mesh.skin.triangles
    skin = v[:n].astype(np.float64)
    Q, Q0 = skin[T], rig.rest[:n].astype(np.float64)[T]
    nrm = np.cross(Q[:, 1] - Q[:, 0], Q[:, 2] - Q[:, 0])
    nrm0 = np.cross(Q0[:, 1] - Q0[:, 0], Q0[:, 2] - Q0[:, 0])
    teeth = {}
    for p in rig.mesh.parts:
        if p.group == "teeth":
            (s, e), (a, b) = p.vertices, p.triangles
            teeth[p.name] = len(mesh_intersections(v[s:e], rig.mesh.triangles[a:b] - s, skin, T))
    return {
        "min_area": float(0.5 * np.linalg.norm(nrm, axis=1).min()),
        "flips": int((np.einsum("ij,ij->i", nrm, nrm0) < 0).sum()),
        "self": len(self_intersections(skin, T)),
        "eye": eye_clearance(rig, v),
        "teeth": teeth,
    }


def landmark_motions(rig, v: np.ndarray, au: int) -> list[tuple[str, float, bool]]:
    """(label, motion cm, as expected?) for each of EXPECT[au]."""
    out = []
    for name, want, *least in EXPECT.get(au, []):
        full = f"{name}.L" if rig.face.landmarks[name].col > 0 else name
        d = rig.landmark(v, full) - rig.landmark(rig.rest, full)
        val = {"up": d[1], "down": -d[1], "in": -d[0], "out": d[0], "forward": d[2]}[want]
        out.append((f"{name} {want}", float(val), bool(val >= (least[0] if least else 0.2))))
    return out


def write_obj(path: Path, v: np.ndarray, tris: np.ndarray) -> None:
    with open(path, "w") as f:
        f.writelines(f"v {x:.4f} {y:.4f} {z:.4f}\n" for x, y, z in v)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in tris)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--obj", type=Path, help="also write each pose's skin as OBJ into this folder")
    args = ap.parse_args(argv)
    lib = load_library()
    rig = load_rig(library=lib)
    n, m = rig.face.lattice.shape
    print(f"default face: {n} rows x {m} cols, {len(rig.face.muscles)} muscles, {len(rig.action_units)} AUs")
    poses = {"rest": (rig.rest, None)}
    for k in sorted(rig.action_units):
        poses[f"AU{k}"] = (rig.pose(f"AU{k}").vertices, k)
    for name in sorted(lib.expressions):
        poses[name] = (rig.pose(lib.expression_aus(name)).vertices, None)
    for combo in COMBOS:
        poses[combo] = (rig.pose(combo).vertices, None)
    if args.obj:
        args.obj.mkdir(parents=True, exist_ok=True)
    ok = True
    for label, (v, au) in poses.items():
        r = check_pose(rig, v)
        good = r["flips"] == 0 and r["self"] == 0 and r["eye"] > 0 and not any(r["teeth"].values())
        moves = landmark_motions(rig, v, au) if au is not None else []
        good &= all(g for *_, g in moves)
        ok &= good
        print(f"{label:>16}: min area {r['min_area']:.4f}  flips {r['flips']}  self-crossings {r['self']}  "
              f"eye clearance {r['eye']:+.3f}  teeth x skin {r['teeth']}{'' if good else '  (!)'}")
        if moves:
            print(" " * 18 + "; ".join(f"{t} {val * 10:+.1f} mm{'' if g else ' (!)'}" for t, val, g in moves))
        if args.obj:
            write_obj(args.obj / f"{label.replace('+', '_')}.obj", v[: rig.mesh.n_skin], rig.mesh.skin.triangles)
    print("ALL OK" if ok else "PROBLEMS FOUND")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
