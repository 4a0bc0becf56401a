#!/usr/bin/env python
"""Numerical checks of the default face and the AU library (a design aid, not a test; the paper's linear
muscles only - the sphincter and eyelid kinds are checked by tests/test_facs_inventory.py).

Validates default.yaml against the FaceRig model, then at rest and at every AU's full intensity:
zero-area triangles, self-intersections of the mirrored skin (edge-triangle tests), skin inside an
eyeball, teeth crossing the skin, flipped triangles, and the motion of the AU's landmarks. The muscle
formula is applied here directly (paper eqs. 3-5), independently of the engine's actuators.

Run:  python au_library/faces/check_default.py [--obj DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from ruamel.yaml import YAML
from scipy.spatial import cKDTree

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "src"))

from facs_engine.components import teeth_row  # noqa: E402
from facs_engine.lattice import build_topology, mirror_positions  # noqa: E402
from facs_engine.models.action_unit import ActionUnit  # noqa: E402
from facs_engine.models.face import FaceRig  # noqa: E402
from facs_engine.transforms import axis_angle_matrix, place  # noqa: E402


def edges_of(tris):
    e = np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0)


def seg_tri_hits(V, edges, Vb, tris_b, skip_shared=True, eps=1e-7):
    """(edge, triangle) pairs where a segment of V crosses a triangle of Vb."""
    C = Vb[tris_b].mean(1)
    Rt = np.linalg.norm(Vb[tris_b] - C[:, None], axis=2).max(1)
    A, B = V[edges[:, 0]], V[edges[:, 1]]
    mid, half = (A + B) / 2, np.linalg.norm(B - A, axis=1) / 2
    lists = cKDTree(C).query_ball_point(mid, half + Rt.max())
    ei = np.repeat(np.arange(len(edges)), [len(x) for x in lists])
    if not len(ei):
        return np.zeros((0, 2), int)
    ti = np.concatenate([np.asarray(x, int) for x in lists])
    ok = np.linalg.norm(mid[ei] - C[ti], axis=1) <= half[ei] + Rt[ti] + 1e-9
    ei, ti = ei[ok], ti[ok]
    if skip_shared:
        sh = (tris_b[ti] == edges[ei, 0:1]).any(1) | (tris_b[ti] == edges[ei, 1:2]).any(1)
        ei, ti = ei[~sh], ti[~sh]
    P0, P1, P2 = (Vb[tris_b[ti, k]] for k in range(3))
    O, D = A[ei], B[ei] - A[ei]
    e1, e2 = P1 - P0, P2 - P0
    pv = np.cross(D, e2)
    det = np.einsum("ij,ij->i", e1, pv)
    good = np.abs(det) > 1e-14
    inv = np.where(good, 1 / np.where(good, det, 1), 0)
    tv = O - P0
    u = np.einsum("ij,ij->i", tv, pv) * inv
    qv = np.cross(tv, e1)
    v = np.einsum("ij,ij->i", D, qv) * inv
    t = np.einsum("ij,ij->i", e2, qv) * inv
    hit = good & (u > eps) & (v > eps) & (u + v < 1 - eps) & (t > eps) & (t < 1 - eps)
    return np.stack([ei[hit], ti[hit]], 1)


def intersect_count(Va, Ta, Vb, Tb):
    """Crossings between two separate meshes (edges of each against triangles of the other)."""
    return len(seg_tri_hits(Va, edges_of(Ta), Vb, Tb, False)) + len(seg_tri_hits(Vb, edges_of(Tb), Va, Ta, False))


def sphere_clearance(V, tris, c, r, n=4):
    P = V[tris]
    best = np.inf
    for a in range(n + 1):
        for b in range(n + 1 - a):
            w = np.array([a, b, n - a - b]) / n
            best = min(best, np.linalg.norm(np.einsum("k,tkj->tj", w, P) - c, axis=1).min())
    return best - r


class Rig:
    def __init__(self, face: FaceRig):
        self.face = face
        n, m = face.lattice.shape
        self.n, self.m = n, m
        self.topo = build_topology(n, m)
        self.rest = mirror_positions(np.asarray(face.lattice.rows, float), np.asarray(face.lattice.crown, float))
        self.tris = self.topo.triangles
        self.edges = edges_of(self.tris)
        self.eyes = []
        self.teeth = {}
        for name, comp in face.components.items():
            if comp.kind == "eye":
                c = np.asarray(comp.place.translate, float)
                self.eyes.append((c, comp.radius))
                if comp.mirror:
                    self.eyes.append((c * [-1, 1, 1], comp.radius))
            else:
                g = teeth_row(comp)
                self.teeth[name] = (place(g.vertices, comp.place), g.triangles, comp.attach)

    def vidx(self, row, col, side="L"):
        return self.topo.index(row, col, side)

    def block(self, blk, side):
        return self.topo.block_vertices(tuple(blk.rows), tuple(blk.cols), side)

    def muscle_disp(self, name, c, P):
        """Eq. 4 for a muscle at stretch c, on both sides for a bilateral muscle.

        Only the paper's linear kind is applied here; the plugin kinds (sphincter, eyelid) are
        checked through the engine by tests/test_facs_inventory.py."""
        mu = self.face.muscles[name]
        D = np.zeros_like(P)
        if mu.kind != "linear":
            return D
        bone = np.array([f.bone for f in mu.fibres], float)
        skin = np.array([f.skin for f in mu.fibres], float)
        sides = [("L", 1.0), ("R", -1.0)]
        if mu.side == "midline":
            idx = np.unique(np.concatenate([self.block(mu.block, "L"), self.block(mu.block, "R")]))
            sides = [(idx, 1.0)]
        for side, sx in sides:
            idx = side if not isinstance(side, str) else self.block(mu.block, side)
            b_, s_ = bone * [sx, 1, 1], skin * [sx, 1, 1]
            r = np.linalg.norm(P[idx][:, None, :] - s_[None], axis=-1)
            w = np.where(r <= mu.radius, np.cos(np.minimum(r / mu.radius, 1) * np.pi / 2), 0.0)
            D[idx] += c * w @ (s_ - b_)
        return D

    def jaw_weights(self):
        j = self.face.jaw
        w = np.zeros(len(self.rest))
        (i1, i2), (c1, c2) = j.block.rows, j.block.cols
        for side in ("L", "R"):
            for i in range(i1, i2 + 1):
                for c in range(c1, c2 + 1):
                    wr = 1.0
                    if j.falloff_rows and i < i1 + j.falloff_rows:
                        wr = (i - i1 + 1) / (j.falloff_rows + 1)
                    if j.falloff_bottom_rows and i > i2 - j.falloff_bottom_rows:
                        wr = min(wr, (i2 - i + 1) / (j.falloff_bottom_rows + 1))
                    wc = 1.0
                    if j.falloff_cols and c > c2 - j.falloff_cols:
                        wc = (c2 - c + 1) / (j.falloff_cols + 1)
                    w[self.vidx(i, c, side)] = wr * wc
        return w

    def pose(self, muscles: dict, jaw_deg=0.0):
        P = self.rest.copy()
        D = sum((self.muscle_disp(k, c, self.rest) for k, c in muscles.items()), np.zeros_like(P))
        P = P + D
        teeth = {k: v[0] for k, v in self.teeth.items()}
        if jaw_deg:
            j = self.face.jaw
            piv = np.asarray(j.pivot, float)
            w = self.jaw_weights()
            # per-vertex partial rotation (angle scaled by the weight)
            for v in np.nonzero(w)[0]:
                R = axis_angle_matrix(np.asarray(j.axis, float), np.radians(jaw_deg * w[v]))
                P[v] = (P[v] - piv) @ R.T + piv
            R = axis_angle_matrix(np.asarray(j.axis, float), np.radians(jaw_deg))
            for k, (tv, tt, att) in self.teeth.items():
                if att == "jaw":
                    teeth[k] = (tv - piv) @ R.T + piv
        return P, teeth

    def report(self, P, teeth, label):
        T = self.tris
        Q = P[T]
        n = np.cross(Q[:, 1] - Q[:, 0], Q[:, 2] - Q[:, 0])
        area = 0.5 * np.linalg.norm(n, axis=1)
        Q0 = self.rest[T]
        n0 = np.cross(Q0[:, 1] - Q0[:, 0], Q0[:, 2] - Q0[:, 0])
        cosang = np.einsum("ij,ij->i", n, n0) / np.maximum(np.linalg.norm(n, axis=1) * np.linalg.norm(n0, axis=1), 1e-12)
        flips = int((cosang < 0).sum())
        self_hits = len(seg_tri_hits(P, self.edges, P, T))
        eye = min(sphere_clearance(P, T, c, r) for c, r in self.eyes)
        inside = sum(int((np.linalg.norm(P - c, axis=1) < r).sum()) for c, r in self.eyes)
        tooth = {k: intersect_count(tv, self.teeth[k][1], P, T) for k, tv in teeth.items()}
        tt = intersect_count(teeth["upper_teeth"], self.teeth["upper_teeth"][1],
                             teeth["lower_teeth"], self.teeth["lower_teeth"][1]) if len(teeth) == 2 else 0
        print(f"{label:>10}: min area {area.min():.4f}  flips {flips}  self-crossings {self_hits}  "
              f"skin in eye {inside}  eye clearance {eye:+.3f}  teeth x skin {tooth}  teeth x teeth {tt}")
        return dict(flips=flips, self=self_hits, eye=eye, inside=inside, teeth=tooth)


def write_obj(path, P, tris):
    with open(path, "w") as f:
        f.writelines(f"v {x:.4f} {y:.4f} {z:.4f}\n" for x, y, z in P)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in tris)


EXPECT = {  # landmark: what it should do, per AU
    1: [("inner_brow", "up")],
    2: [("outer_brow", "up")],
    4: [("inner_brow", "down"), ("inner_brow", "in"), ("mid_brow", "in"), ("mid_brow", "down", 0.1)],
    6: [("cheek", "up")],
    10: [("upper_lip_centre", "up")],
    12: [("mouth_corner", "up"), ("mouth_corner", "out")],
    15: [("mouth_corner", "down")],
    26: [("lower_lip_centre", "down"), ("chin", "down")],
    27: [("lower_lip_centre", "down"), ("chin", "down")],
}


def main() -> int:
    yaml = YAML(typ="safe")
    face = FaceRig.model_validate(yaml.load(HERE / "default.yaml"))
    n, m = face.lattice.shape
    print(f"FaceRig ok: {n} rows x {m} cols, {len(face.muscles)} muscles")
    rows = np.asarray(face.lattice.rows, float)
    assert np.all(rows[:, 0, 0] == 0) and np.all(rows[:, -1, 0] == 0), "midline columns must have x = 0"
    assert np.all(rows[:, 1:-1, 0] > 0), "inner columns must have x > 0"
    rig = Rig(face)
    obj_dir = Path(sys.argv[sys.argv.index("--obj") + 1]) if "--obj" in sys.argv else None
    P0, teeth0 = rig.pose({})
    rig.report(P0, teeth0, "rest")
    if obj_dir:
        obj_dir.mkdir(parents=True, exist_ok=True)
        write_obj(obj_dir / "rest.obj", P0, rig.tris)
    lm = {k: rig.vidx(v.row, v.col) for k, v in face.landmarks.items()}
    ok = True
    for p in sorted((HERE.parent / "aus").glob("AU*.yaml")):
        au = ActionUnit.model_validate(yaml.load(p))
        for k, c in au.muscles.items():
            assert k in face.muscles, f"{p.name}: unknown muscle {k}"
            assert -1 <= c <= face.muscles[k].max_stretch, f"{p.name}: {k} c={c} out of range"
        if au.rotations.jaw:
            assert au.rotations.jaw <= face.jaw.max_open_deg
        P, teeth = rig.pose(au.muscles, au.rotations.jaw)
        r = rig.report(P, teeth, f"AU{au.au}")
        d = P - P0
        parts = []
        for name, want, *least in EXPECT.get(au.au, []):
            v = d[lm[name]]
            val = {"up": v[1], "down": -v[1], "in": -v[0], "out": v[0]}[want]
            good = val >= (least[0] if least else 0.2)
            ok &= good
            parts.append(f"{name} {want} {val * 10:+.1f} mm{'' if good else ' (!)'}")
        print("        " + "; ".join(parts) + f"   max |d| {np.linalg.norm(d, axis=1).max() * 10:.1f} mm")
        if au.au == 1:
            print(f"        AU1 inner/outer brow rise: {d[lm['inner_brow'], 1]:.3f} / {d[lm['outer_brow'], 1]:.3f}")
        if au.au == 2:
            print(f"        AU2 inner/outer brow rise: {d[lm['inner_brow'], 1]:.3f} / {d[lm['outer_brow'], 1]:.3f}")
        if au.au == 10:
            print(f"        AU10 lip centre/corner rise: {d[lm['upper_lip_centre'], 1]:.3f} / {d[lm['mouth_corner'], 1]:.3f}")
        if au.au in (26, 27):
            ul, ll = lm["upper_lip_centre"], lm["lower_lip_centre"]
            print(f"        lip gap {np.linalg.norm(P0[ul] - P0[ll]):.2f} -> {np.linalg.norm(P[ul] - P[ll]):.2f} cm")
        ok &= r["flips"] == 0 and r["self"] == 0 and r["inside"] == 0
        if obj_dir:
            write_obj(obj_dir / f"AU{au.au:02d}.obj", P, rig.tris)
            np.save(obj_dir / f"AU{au.au:02d}.npy", P)
    # expressions and a few AU combinations at full intensity
    aus = {int(p.stem[2:]): ActionUnit.model_validate(yaml.load(p)) for p in (HERE.parent / "aus").glob("AU*.yaml")}
    combos = {"happiness": {6: 0.8, 12: 1.0}, "1+2+4": {1: 1, 2: 1, 4: 1}, "6+12+26": {6: 1, 12: 1, 26: 1},
              "10+15+27": {10: 1, 15: 1, 27: 1}, "12+27": {12: 1, 27: 1}}
    for p in sorted((HERE.parent / "expressions").glob("*.yaml")):
        e = yaml.load(p)
        # (a design aid: one-sided AUs such as R12 are applied to both sides here)
        combos[e["expression"]] = {int(str(k).lstrip("AULR")): v for k, v in (e.get("aus") or {}).items()}
    letters = {"A": 0.2, "B": 0.4, "C": 0.6, "D": 0.8, "E": 1.0}
    for label, mix in combos.items():
        mus, jaw = {}, 0.0
        for a, v in mix.items():
            v = letters.get(v, v)
            for k, c in aus[a].muscles.items():
                mus[k] = mus.get(k, 0.0) + v * c
            jaw += v * aus[a].rotations.jaw
        P, teeth = rig.pose(mus, jaw)
        r = rig.report(P, teeth, label[:10])
        ok &= r["flips"] == 0 and r["self"] == 0 and r["inside"] == 0
    print("ALL OK" if ok else "PROBLEMS FOUND")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
