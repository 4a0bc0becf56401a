"""Local corner-cutting subdivision (paper §1.2): invariance, ends, poles, midline, creases, re-indexing."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pytest

from facs_engine.checks import face_findings
from facs_engine.errors import FacsError
from facs_engine.lattice import build_topology, lattice_positions, mirror_positions
from facs_engine.models.action_unit import ActionUnit
from facs_engine.models.face import FaceRig
from facs_engine.plugins import Plugins
from facs_engine.rig import load_rig
from facs_engine.subdivision import (
    bspline_curve,
    bspline_domain,
    bspline_surface,
    chaikin_range,
    map_range,
    nearest_index,
    refine,
    refine_face,
    subdivide_lattice,
)
from facs_engine.subdivision_cli import add_subdivide_command, face_yaml, run_subdivide
from facs_engine.yamlio import parse_document, validate

from conftest import ellipsoid_rows, tiny_face_dict

REL = 1e-9  # invariance tolerance, relative to the head's size
DEFAULT_FACE = Path(__file__).resolve().parents[1] / "au_library" / "faces" / "default.yaml"


def ellipsoid(n=12, m=9):
    return np.asarray(ellipsoid_rows(n, m), dtype=np.float64)


def size(a) -> float:
    return float(np.ptp(a.reshape(-1, 3), axis=0).max())


BUILTIN = Plugins(entry_points=False)


def kinds():
    return BUILTIN.actuator_kinds()


# -- eq. 1 and the 1-D invariance --------------------------------------------------------------------------
def test_one_level_is_eq1_and_keeps_the_ends():
    P = np.array([[0.0, 0, 0], [4.0, 0, 0], [4.0, 8, 0], [0.0, 8, 4]])
    Q, p = chaikin_range(P, 0, 3, 1)
    assert len(Q) == 8 and np.array_equal(Q[0], P[0]) and np.array_equal(Q[-1], P[-1])
    for k in range(3):
        assert np.allclose(Q[1 + 2 * k], 0.75 * P[k] + 0.25 * P[k + 1], atol=0)
        assert np.allclose(Q[2 + 2 * k], 0.25 * P[k] + 0.75 * P[k + 1], atol=0)
    assert p.tolist() == [0, 0.25, 0.75, 1.25, 1.75, 2.25, 2.75, 3]


@pytest.mark.parametrize("levels", [1, 2, 3, 5])
def test_curve_is_kept_inside_the_range_and_outside_it(levels):
    rng = np.random.default_rng(levels)
    P = rng.normal(size=(14, 3)) * 3
    f, l = 3, 10
    Q, p = chaikin_range(P, f, l, levels)
    a, b = bspline_domain(np.arange(len(P)))
    t = np.linspace(a, b, 40001)
    dev = np.linalg.norm(bspline_curve(P, t) - bspline_curve(Q, t, p), axis=1) / size(P)
    inside = (t >= f + 0.5) & (t <= l - 0.5)
    outside = (t <= f - 0.5) | (t >= l + 0.5)
    assert dev[inside].max() <= REL
    assert dev[outside].max() == 0.0
    # The two end pieces do change (the end rule), as documented.
    assert dev[(t > f - 0.5) & (t < f + 0.5)].max() > 1e-3
    # Points outside the range are the very same numbers.
    assert np.array_equal(Q[: f + 1], P[: f + 1]) and np.array_equal(Q[-(len(P) - l):], P[l:])
    # Refined polygon length: each level doubles the segments of the range and adds one.
    segs = l - f
    for _ in range(levels):
        segs = 2 * segs + 1
    assert len(Q) == len(P) - (l - f) + segs


def test_end_piece_stays_within_an_eighth_of_the_corner():
    """Documented bound: the changed end pieces are within Hausdorff distance |D|/8 of the coarse ones."""
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(3)
    for trial in range(8):
        P = rng.normal(size=(10, 3)) * rng.uniform(0.2, 3.0, size=(10, 1))
        for levels in (1, 3, 6):
            Q, p = chaikin_range(P, 3, 7, levels)
            for end, t in ((3, np.linspace(2.5, 3.5, 3001)), (7, np.linspace(6.5, 7.5, 3001))):
                A, B = bspline_curve(P, t), bspline_curve(Q, t, p)
                h = max(cKDTree(A).query(B)[0].max(), cKDTree(B).query(A)[0].max())
                gap = max(np.linalg.norm(np.diff(A, axis=0), axis=1).max(), np.linalg.norm(np.diff(B, axis=0), axis=1).max())
                D = np.linalg.norm(P[end - 1] - 2 * P[end] + P[end + 1])
                assert h <= D / 8 + gap


def test_levels_equal_repeated_steps_on_the_design_range():
    half = ellipsoid()
    a, rp_a, cp_a = subdivide_lattice(half, [{"rows": [2, 8], "cols": [1, 6], "levels": 3}])
    b, rp_b, cp_b = subdivide_lattice(half, [{"cols": [1, 6]}] * 3 + [{"rows": [2, 8]}] * 3)
    assert np.array_equal(a, b) and np.array_equal(rp_a, rp_b) and np.array_equal(cp_a, cp_b)
    # Row and column steps commute (up to rounding): the refinement is a tensor product.
    c, rp_c, cp_c = subdivide_lattice(half, [{"rows": [2, 8], "cols": [1, 6]}] * 3)
    assert np.allclose(a, c, rtol=0, atol=1e-12 * size(half)) and np.array_equal(rp_a, rp_c) and np.array_equal(cp_a, cp_c)


@pytest.mark.parametrize(
    "steps, axis",
    [
        ([{"rows": [2, 9], "levels": 1}], "rows"),
        ([{"rows": [0, 11], "levels": 3}], "rows"),
        ([{"cols": [0, 8], "levels": 2}], "cols"),
        ([{"cols": [2, 5], "levels": 1}], "cols"),
    ],
)
def test_each_coarse_polygon_keeps_its_curve(steps, axis):
    half = ellipsoid()
    new, rp, cp = subdivide_lattice(half, steps)
    s = steps[0][axis]
    params = rp if axis == "rows" else cp
    t_all = np.linspace(*bspline_domain(np.arange(half.shape[0 if axis == "rows" else 1])), 20001)
    t = t_all[(t_all >= s[0] + 0.5) & (t_all <= s[1] - 0.5)]
    if axis == "rows":  # every column polygon
        coarse = bspline_curve(half, t)
        fine = bspline_curve(new, t, params)
    else:  # every row polygon
        coarse = bspline_curve(np.swapaxes(half, 0, 1), t)
        fine = bspline_curve(np.swapaxes(new, 0, 1), t, params)
    assert np.abs(coarse - fine).max() / size(half) <= REL


def test_biquadratic_surface_is_kept_inside_the_refined_rectangle():
    half = ellipsoid(14, 11)
    rows, cols = (2, 11), (1, 8)
    new, rp, cp = subdivide_lattice(half, [{"cols": list(cols), "rows": list(rows), "levels": 2}])
    s = np.linspace(rows[0] + 0.5, rows[1] - 0.5, 301)
    t = np.linspace(cols[0] + 0.5, cols[1] - 0.5, 301)
    dev = np.abs(bspline_surface(half, s, t) - bspline_surface(new, s, t, rp, cp)).max()
    assert dev / size(half) <= REL


def test_surface_outside_the_range_does_not_move():
    half = ellipsoid(14, 11)
    rows, cols = (4, 9), (3, 7)
    new, rp, cp = subdivide_lattice(half, [{"cols": list(cols), "rows": list(rows), "levels": 2}])
    # Every lattice point whose row and column survive is bitwise the same point.
    ri = [nearest_index(rp, i) for i in range(14)]
    ci = [nearest_index(cp, j) for j in range(11)]
    for i in [*range(0, rows[0] + 1), *range(rows[1], 14)]:
        for j in [*range(0, cols[0] + 1), *range(cols[1], 11)]:
            assert rp[ri[i]] == i and cp[ci[j]] == j
            assert np.array_equal(new[ri[i], ci[j]], half[i, j])
    # Rows outside the row range keep all their (unrefined-direction) points: the whole row survives
    # except where the column step inserted points.
    for i in [*range(0, rows[0] + 1), *range(rows[1], 14)]:
        assert np.array_equal(new[ri[i], : cols[0] + 1], half[i, : cols[0] + 1])
        assert np.array_equal(new[ri[i], ci[cols[1]] :], half[i, cols[1] :])
    # The biquadratic surface does not move where neither step reached (outside both bands) ...
    s_out = np.concatenate([np.linspace(0.5, rows[0] - 0.5, 101), np.linspace(rows[1] + 0.5, 12.5, 101)])
    t_out = np.concatenate([np.linspace(0.5, cols[0] - 0.5, 101), np.linspace(cols[1] + 0.5, 9.5, 101)])
    assert np.array_equal(bspline_surface(half, s_out, t_out), bspline_surface(new, s_out, t_out, rp, cp))
    # ... and elsewhere it moves only on the end strips of the two ranges.
    s_all, t_all = np.linspace(0.5, 12.5, 241), np.linspace(0.5, 9.5, 181)
    dev = np.linalg.norm(bspline_surface(half, s_all, t_all) - bspline_surface(new, s_all, t_all, rp, cp), axis=-1)
    strip = lambda x, r: (np.abs(x - r[0]) < 0.5) | (np.abs(x - r[1]) < 0.5)  # noqa: E731
    keep = ~strip(s_all, rows)[:, None] & ~strip(t_all, cols)[None, :]
    assert dev[keep].max() / size(half) <= REL
    assert dev[~keep].max() > 1e-4 * size(half)


# -- poles, midline, orientation, creases ------------------------------------------------------------------
def test_midline_stays_exact_with_column_zero_and_last_in_range():
    face = FaceRig.model_validate(tiny_face_dict(8, 7))
    for steps in ([{"cols": [0, 6], "levels": 3}], [{"cols": [0, 2]}, {"cols": [4, 6], "levels": 2}]):
        new = refine_face(face, steps)
        half = np.asarray(new.lattice.rows)
        assert (half[:, 0, 0] == 0.0).all() and (half[:, -1, 0] == 0.0).all()
        assert (half[:, 1:-1, 0] > 0).all()
        assert list(face_findings(new)) == []
        # The midline is shared: mirroring adds no duplicate points.
        pos = lattice_positions(new.lattice)
        assert len(np.unique(np.round(pos, 12), axis=0)) == len(pos)


def _edges_used(triangles):
    e = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0, return_counts=True)


@pytest.mark.parametrize("steps", [[{"rows": [0, 4], "levels": 2}], [{"rows": [0, 3], "cols": [0, 6], "levels": 2}]])
def test_refining_next_to_the_crown_keeps_the_fan_closed(steps):
    face = FaceRig.model_validate(tiny_face_dict(8, 7))
    r = refine(face, steps)
    n, m = r.face.lattice.shape
    topo = build_topology(n, m)
    # Row 0 starts the range, so it survives; the crown does not move.
    assert r.row_params[0] == 0.0 and r.face.lattice.crown == face.lattice.crown
    row0 = np.asarray(face.lattice.rows)[:1]
    if "cols" in steps[0]:  # the column step refines row 0 like every row; the row step leaves it alone
        row0, _ = chaikin_range(row0, *steps[0]["cols"], steps[0]["levels"], axis=1)
    assert np.array_equal(np.asarray(r.face.lattice.rows)[:1], row0)
    edges, count = _edges_used(topo.triangles)
    assert set(count.tolist()) <= {1, 2}
    boundary = edges[count == 1]
    assert len(boundary) == 2 * m - 2 and set(topo.row[boundary.ravel()].tolist()) == {n - 1}
    fan = topo.triangles[topo.triangles.max(axis=1) == topo.crown]
    assert len(fan) == 2 * m - 2 and set(fan[:, 1].tolist()) == set(topo.ring[0].tolist())


def _outward(half, crown):
    n, m, _ = half.shape
    topo = build_topology(n, m)
    pos = mirror_positions(half, crown)
    p = pos[topo.triangles]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    return np.einsum("ij,ij->i", normal, p.mean(axis=1))


def _dented(n=16, m=13):
    """An ellipsoid with a cavity: a smooth pocket pressed into the front (rows 6..10, cols 0..4)."""
    half = ellipsoid(n, m)
    ii, jj = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    depth = 2.5 * np.exp(-(((ii - 8) / 1.6) ** 2) - ((jj / 2.2) ** 2))
    radial = half / np.linalg.norm(half, axis=-1, keepdims=True)
    return half - depth[..., None] * radial


@pytest.mark.parametrize(
    "steps",
    [
        [{"rows": [0, 11], "levels": 3}],
        [{"cols": [0, 8], "levels": 3}],
        [{"rows": [0, 5], "cols": [0, 4], "levels": 2}, {"rows": [6, 11], "cols": [5, 8]}],
    ],
)
def test_no_triangle_flips_on_the_ellipsoid(steps):
    half, crown = ellipsoid(), np.array([0.0, 11.0, 0.0])
    assert (_outward(half, crown) > 0).all()
    new, _, _ = subdivide_lattice(half, steps)
    assert (_outward(new, crown) > 0).all()


def test_a_cavity_keeps_its_orientation():
    half, crown = _dented(), np.array([0.0, 11.0, 0.0])
    assert (_outward(half, crown) > 0).all()
    for steps in ([{"rows": [5, 11], "cols": [0, 5], "levels": 3}], [{"rows": [0, 15], "cols": [0, 12], "levels": 2}]):
        new, _, _ = subdivide_lattice(half, steps)
        assert (_outward(new, crown) > 0).all()


def test_a_crease_row_survives_and_stays_the_crease():
    face = FaceRig.model_validate(tiny_face_dict(10, 7) | {})
    d = tiny_face_dict(10, 7)
    d["lattice"]["creases"] = [2, 5]
    face = FaceRig.model_validate(d)
    r = refine(face, [{"rows": [1, 8], "levels": 2}])  # 5 strictly inside, 2 strictly inside
    half0, half = np.asarray(face.lattice.rows), np.asarray(r.face.lattice.rows)
    assert len(r.face.lattice.creases) == 2
    for c, new_c in zip([2, 5], r.face.lattice.creases):
        assert r.row_params[new_c] == c
        assert np.array_equal(half[new_c], half0[c])
        # The rows either side are cut points of the segments next to the crease (lid above, below).
        assert c - 1 < r.row_params[new_c - 1] < c < r.row_params[new_c + 1] < c + 1
    # Crease at a range end or outside: also kept.
    r2 = refine(face, [{"rows": [5, 8]}])
    assert [r2.row_params[c] for c in r2.face.lattice.creases] == [2.0, 5.0]


def test_a_crease_splits_the_range_for_invariance():
    """With a crease inside, the curve is kept on each side's interior (the crease acts as a range end)."""
    half = ellipsoid(12, 7)
    new, rp, _ = subdivide_lattice(half, [{"rows": [1, 10], "levels": 2}], creases=[5])
    t = np.concatenate([np.linspace(1.5, 4.5, 2001), np.linspace(5.5, 9.5, 2001)])
    assert np.abs(bspline_curve(half, t) - bspline_curve(new, t, rp)).max() / size(half) <= REL


# -- re-indexing -------------------------------------------------------------------------------------------
def test_blocks_landmarks_and_jaw_follow():
    face = FaceRig.model_validate(tiny_face_dict(8, 7))
    r = refine(face, [{"rows": [1, 6], "cols": [0, 4], "levels": 2}])
    new = r.face
    rp, cp = r.row_params, r.col_params
    for name, mu in face.muscles.items():
        b = new.muscles[name].block
        sel_r = rp[b.rows[0] : b.rows[1] + 1]
        sel_c = cp[b.cols[0] : b.cols[1] + 1]
        # Design row i owns the parametric interval [i - 1/2, i + 1/2): the block is every new row in
        # the coarse block's rows' intervals, and nothing else.
        assert (sel_r >= mu.block.rows[0] - 0.5).all() and (sel_r < mu.block.rows[1] + 0.5).all()
        assert (sel_c >= mu.block.cols[0] - 0.5).all() and (sel_c < mu.block.cols[1] + 0.5).all()
        assert b.rows[0] == 0 or rp[b.rows[0] - 1] < mu.block.rows[0] - 0.5
        assert b.rows[1] == len(rp) - 1 or rp[b.rows[1] + 1] >= mu.block.rows[1] + 0.5
        assert b.cols[0] == 0 or cp[b.cols[0] - 1] < mu.block.cols[0] - 0.5
        assert b.cols[1] == len(cp) - 1 or cp[b.cols[1] + 1] >= mu.block.cols[1] + 0.5
        # It covers the same region: its extent differs from the coarse one by less than half a row.
        assert abs(sel_r[0] - mu.block.rows[0]) < 0.5 and abs(sel_r[-1] - mu.block.rows[1]) < 0.5
    jb = new.jaw.block
    assert face.jaw.block.rows[0] - 0.5 <= rp[jb.rows[0]] and rp[jb.rows[1]] == face.jaw.block.rows[1]
    assert cp[jb.cols[1]] < face.jaw.block.cols[1] + 0.5 and jb.cols[0] == 0
    # The jaw's fade reaches full weight at the same design row.
    assert rp[jb.rows[0] + new.jaw.falloff_rows] == face.jaw.block.rows[0] + face.jaw.falloff_rows
    # Landmarks: a surviving point maps to itself exactly; a cut one to its nearest new point.
    half0, half = np.asarray(face.lattice.rows), np.asarray(new.lattice.rows)
    chin, cheek = new.landmarks["chin"], new.landmarks["cheek"]
    assert (rp[chin.row], cp[chin.col]) == (6.0, 0.0)  # row 6 is the range's last row: it survives
    assert np.array_equal(half[chin.row, chin.col], half0[6, 0])
    lm = face.landmarks["cheek"]
    assert abs(rp[cheek.row] - lm.row) <= 0.125 and abs(cp[cheek.col] - lm.col) <= 0.125
    assert rp[cheek.row] < lm.row  # a tie goes to the lower index
    # Every index is inside the new lattice and the face passes every check.
    assert list(face_findings(new, kinds())) == []
    assert new.subdivision == []


def test_blocks_partition_the_refined_rows():
    rp = np.array([0, 1, 1.25, 1.75, 2.25, 2.75, 3])
    assert map_range(rp, 2, 2) == (3, 4)  # a cut one-row block keeps its two nearest rows
    assert map_range(rp, 1, 2) == (1, 4)
    assert map_range(rp, 3, 3) == (5, 6)
    assert map_range(rp, 0, 3) == (0, 6)
    # Adjacent blocks stay adjacent: no gap, no overlap; blocks sharing a row share its new rows.
    assert map_range(rp, 0, 1)[1] + 1 == map_range(rp, 2, 3)[0]
    assert map_range(rp, 0, 2)[1] == map_range(rp, 2, 3)[1] - 2 and map_range(rp, 2, 3)[0] == 3


def _au(muscle, c):
    return {1: ActionUnit(au=1, name="Test", muscles={muscle: c})}


def _displacements(face, muscle, c):
    rig = load_rig(face, aus=_au(muscle, c), plugins=BUILTIN)
    pose = rig.pose("AU1")
    return rig, pose.vertices[: rig.mesh.n_skin].astype(np.float64) - rig.rest[: rig.mesh.n_skin]


@pytest.mark.parametrize("muscle, c", [("cheek_puller", -0.6), ("cheek_puller", 0.5), ("brow_midline", -0.8)])
def test_muscle_field_matches_the_coarse_one(muscle, c):
    face = FaceRig.model_validate(tiny_face_dict(24, 19))
    steps = [{"rows": [1, 22], "cols": [0, 16], "levels": 2}]
    r = refine(face, steps)
    rig0, d0 = _displacements(face, muscle, c)
    rig1, d1 = _displacements(r.face, muscle, c)
    t0, t1 = rig0.mesh.skin, rig1.mesh.skin
    rp, cp = r.row_params, r.col_params
    scale = np.abs(d0).max()
    assert scale > 0
    # 1. At the coarse face's surviving positions the field is the coarse field.
    n, m = face.lattice.shape
    survivors = 0
    for i in range(n):
        for j in range(m):
            ii, jj = nearest_index(rp, i), nearest_index(cp, j)
            if rp[ii] != i or cp[jj] != j:
                continue
            survivors += 1
            for side in ("L", "R"):
                assert np.allclose(d1[t1.index(ii, jj, side)], d0[t0.index(i, j, side)], atol=1e-5 * scale)
    assert survivors >= 20
    # 2. Elsewhere it is the coarse field refined the same way, within the smoothing of the B-spline,
    #    away from the block's edge (where the coarse field jumps to 0).
    b = face.muscles[muscle].block
    half_d0 = np.zeros((n, m, 3))
    for i in range(n):
        for j in range(m):
            half_d0[i, j] = d0[t0.index(i, j, "L")]
    ref, _, _ = subdivide_lattice(half_d0, steps, creases=face.lattice.creases)
    n1, m1 = r.face.lattice.shape
    got = np.array([[d1[t1.index(i, j, "L")] for j in range(m1)] for i in range(n1)])
    # Away from the midline too for a bilateral muscle: on the shared midline points its .L and .R
    # halves' sideways pulls cancel (the field's x is 0 there, as symmetry requires), so the coarse
    # field's x jumps between columns 0 and 1, and two levels of cutting spread that over cols < 1.5.
    c0 = 1.5 if face.muscles[muscle].side == "bilateral" else 0
    inner = ((rp >= b.rows[0] + 1) & (rp <= b.rows[1] - 1))[:, None] & ((cp >= c0) & (cp <= b.cols[1] - 1))[None, :]
    assert inner.sum() >= 4
    err = np.linalg.norm(got - ref, axis=-1)[inner]
    # Eq. 5's field is only C0 (a cone at the fibre's skin point, a kink at r = a), so the smoothing is
    # first order in the spacing: a few per cent on average, up to about a seventh of the peak where a
    # refined point falls just outside r = a while its coarse neighbours are inside (measured 0.146).
    assert err.max() <= 0.15 * scale and np.sqrt((err**2).mean()) <= 0.04 * scale
    # 3. The block covers the same region: moved points lie in the coarse block's parametric extent.
    moved = np.linalg.norm(got, axis=-1) > 1e-7 * scale
    r_moved, c_moved = rp[np.any(moved, axis=1)], cp[np.any(moved, axis=0)]
    assert (r_moved >= b.rows[0] - 0.5).all() and (r_moved < b.rows[1] + 0.5).all()
    assert (c_moved < b.cols[1] + 0.5).all()


def test_an_au_moves_its_landmarks_as_on_the_coarse_face():
    face = FaceRig.model_validate(tiny_face_dict(10, 9))
    rig0, d0 = _displacements(face, "cheek_puller", -0.6)
    for steps in ([{"rows": [1, 8], "cols": [0, 6], "levels": 1}], [{"rows": [0, 9], "cols": [0, 8], "levels": 3}]):
        r = refine(face, steps)
        rig1, d1 = _displacements(r.face, "cheek_puller", -0.6)
        for name in face.landmarks:
            for side in ("L", "R"):
                lm0, lm1 = face.landmarks[name], r.face.landmarks[name]
                m0 = d0[rig0.mesh.skin.index(lm0.row, lm0.col, side)]
                m1 = d1[rig1.mesh.skin.index(lm1.row, lm1.col, side)]
                assert np.linalg.norm(m1 - m0) <= 0.2 * np.abs(d0).max() + 1e-6
        # The cheek landmark sits where the muscle pulls hardest: its motion is within 10 %.
        lm0, lm1 = face.landmarks["cheek"], r.face.landmarks["cheek"]
        m0 = d0[rig0.mesh.skin.index(lm0.row, lm0.col)]
        m1 = d1[rig1.mesh.skin.index(lm1.row, lm1.col)]
        assert np.linalg.norm(m1 - m0) <= 0.1 * np.linalg.norm(m0)


def test_the_jaw_still_opens_the_same_skin():
    face = FaceRig.model_validate(tiny_face_dict(10, 9))
    r = refine(face, [{"rows": [2, 9], "cols": [0, 8], "levels": 2}])
    aus = {26: ActionUnit(au=26, name="Jaw Drop", rotations={"jaw": 12})}
    rig0, rig1 = load_rig(face, aus=aus, plugins=BUILTIN), load_rig(r.face, aus=aus, plugins=BUILTIN)
    w0 = dict(zip(rig0.jaw.vertices.tolist(), rig0.jaw.weights.tolist()))
    t0, t1 = rig0.mesh.skin, rig1.mesh.skin
    # Full-weight coarse points that survive keep full weight; refined points stay in the block's extent.
    w1 = dict(zip(rig1.jaw.vertices.tolist(), rig1.jaw.weights.tolist()))
    for v, w in w0.items():
        i, j = t0.row[v], t0.col[v]
        ii, jj = nearest_index(r.row_params, i), nearest_index(r.col_params, j)
        if w == 1.0 and r.row_params[ii] == i and r.col_params[jj] == j:
            assert w1[t1.index(ii, jj, "L")] == 1.0
    b = face.jaw.block
    rows = r.row_params[t1.row[rig1.jaw.vertices]]
    assert rows.min() >= b.rows[0] - 0.5 and rows.max() < b.rows[1] + 0.5


# -- faces, files, CLI -------------------------------------------------------------------------------------
def test_refine_face_applies_the_faces_own_steps():
    d = tiny_face_dict(8, 7)
    d["subdivision"] = [{"cols": [0, 3], "levels": 2}, {"rows": [2, 6]}, {"cols": [2, 5]}]
    face = FaceRig.model_validate(d)
    new = refine_face(face)
    assert new.subdivision == []
    # Later steps are written in design indices too: cols [2, 5] acts between design cols 2 and 5.
    _, _, cp = subdivide_lattice(np.asarray(face.lattice.rows), face.subdivision)
    assert new.lattice.shape[1] == len(cp)
    assert cp[0] == 0 and cp[-1] == 6 and 6.0 in cp.tolist() and 5.0 in cp.tolist()
    # Applying again does nothing (the steps were used up).
    assert refine_face(new) == new


def test_validate_false_gives_the_same_face():
    face = FaceRig.model_validate(tiny_face_dict(8, 7))
    steps = [{"rows": [1, 6], "cols": [0, 4], "levels": 2}]
    a, b = refine_face(face, steps), refine_face(face, steps, validate=False)
    assert np.array_equal(np.asarray(a.lattice.rows), np.asarray(b.lattice.rows))
    assert a.landmarks == b.landmarks and a.muscles == b.muscles and a.jaw == b.jaw
    assert a.lattice.creases == b.lattice.creases


def test_refined_face_round_trips_through_yaml():
    face = FaceRig.model_validate(tiny_face_dict(8, 7))
    new = refine_face(face, [{"rows": [0, 7], "cols": [0, 6], "levels": 2}])
    text = face_yaml(new, ["a header line"])
    assert text.startswith("# a header line\n")
    back = validate(parse_document(text, "refined.yaml"), FaceRig)
    assert back == new
    assert list(face_findings(back, kinds())) == []


@pytest.mark.parametrize(
    "steps, message",
    [
        ([{"rows": [3, 20]}], "rows [3, 20] is outside"),
        ([{"cols": [2, 7]}], "cols [2, 7] is outside"),
    ],
)
def test_bad_ranges_are_user_errors(steps, message):
    face = FaceRig.model_validate(tiny_face_dict(8, 7))
    with pytest.raises(FacsError, match=message.replace("[", r"\[").replace("]", r"\]")):
        refine_face(face, steps)


def _cli(argv):
    p = argparse.ArgumentParser()
    add_subdivide_command(p.add_subparsers(dest="command"))
    return p.parse_args(argv)


def test_cli_writes_the_refined_face(tmp_path, tiny_library_dir):
    src = tiny_library_dir / "faces" / "tiny.yaml"
    (tmp_path / "out").mkdir()
    out = tmp_path / "out" / "tiny_fine.yaml"
    assert run_subdivide(_cli(["subdivide", str(src), "--rows", "1:5", "--cols", "0:3", "--levels", "2", "-o", str(out)])) == 0
    text = out.read_text()
    assert text.startswith("# Refined from face 'tiny'")
    face = validate(parse_document(text, out), FaceRig)
    assert face.face == "tiny_fine" and face.subdivision == []
    coarse = FaceRig.model_validate(tiny_face_dict())
    assert face == refine_face(coarse, [{"rows": [1, 5], "cols": [0, 3], "levels": 2}]).model_copy(update={"face": "tiny_fine"})
    assert [p.name for p in out.parent.iterdir()] == ["tiny_fine.yaml"]  # no temporary file left
    # A face by name, from the library.
    out2 = tmp_path / "out" / "named.yaml"
    args = _cli(["subdivide", "tiny", "--rows", "2:4", "-o", str(out2), "--library", str(tiny_library_dir)])
    assert run_subdivide(args) == 0 and out2.is_file()


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--rows", "1-5"], "write FIRST:LAST"),
        (["--rows", "5:1"], "FIRST must be less than LAST"),
        (["--rows", "2:40"], "has rows 0..7"),
        (["--cols", "0:9"], "has cols 0..6"),
        ([], "needs --rows"),
        (["--rows", "1:3", "--levels", "9"], "must be 1..6"),
    ],
)
def test_cli_bad_ranges_write_nothing(tmp_path, tiny_library_dir, argv, message):
    src = tiny_library_dir / "faces" / "tiny.yaml"
    (tmp_path / "out").mkdir()
    out = tmp_path / "out" / "out.yaml"
    with pytest.raises(FacsError, match=message) as info:
        run_subdivide(_cli(["subdivide", str(src), *argv, "-o", str(out)]))
    assert "\n" not in str(info.value)
    assert list(out.parent.iterdir()) == []


# -- the shipped default face (when it exists) -------------------------------------------------------------
@pytest.mark.skipif(not DEFAULT_FACE.is_file(), reason="the default face is not authored yet")
def test_default_face_refines_without_new_flips():
    """No refined triangle turns against the coarse B-spline surface, except next to the crease row
    (kept sharp on purpose) and next to coarse cells that already disagree with it (pinched fold corners)."""
    face = validate(parse_document(DEFAULT_FACE.read_text(), DEFAULT_FACE), FaceRig)
    half0, crown = np.asarray(face.lattice.rows), np.asarray(face.lattice.crown)
    n, m, _ = half0.shape

    def ext(h):  # mirrored neighbour columns beyond both midlines, so the surface spans the midline
        a, b = h[:, 1:2] * [-1, 1, 1], h[:, -2:-1] * [-1, 1, 1]
        return np.concatenate([a, h, b], axis=1)

    net, cpe = ext(half0), np.arange(-1, m + 1.0)

    def spline_normal(s, t, eps=1e-5):
        S = lambda s, t: bspline_surface(net, s, t, None, cpe)  # noqa: E731
        return np.cross(S(s + eps, t) - S(s - eps, t), S(s, t + eps) - S(s, t - eps))

    def cells(h, rp, cp):
        topo = build_topology(*h.shape[:2])
        pos = mirror_positions(h, crown)
        p = pos[topo.triangles[topo.quad_triangles[:, : h.shape[1] - 1]]]
        return np.cross(p[..., 1, :] - p[..., 0, :], p[..., 2, :] - p[..., 0, :]), (rp[:-1] + rp[1:]) / 2, (cp[:-1] + cp[1:]) / 2

    N0, s0, t0 = cells(half0, np.arange(n, dtype=float), np.arange(m, dtype=float))
    ok0 = (s0 > 0.5) & (s0 < n - 1.5)
    d0 = np.einsum("abkc,abc->abk", N0[ok0], spline_normal(s0[ok0], t0))
    sign = np.sign(np.median(d0))
    suspect = np.einsum("abc,abc->ab", N0[..., 0, :], N0[..., 1, :]) <= 0
    suspect[np.flatnonzero(ok0)] |= (d0 * sign <= 0).any(-1)
    creases = np.asarray(face.lattice.creases or [-10])
    for steps in (
        [{"rows": [0, n - 1], "levels": 2}],
        [{"cols": [0, m - 1], "levels": 2}],
        [{"rows": [0, n - 1], "cols": [0, m - 1], "levels": 2}],
    ):
        h, rp, cp = subdivide_lattice(half0, steps, creases=face.lattice.creases)
        N, s, t = cells(h, rp, cp)
        ok = (s > 0.5) & (s < n - 1.5) & (np.abs(s[:, None] - creases[None, :]).min(axis=1) >= 0.5)
        d = np.einsum("abkc,abc->abk", N[ok], spline_normal(s[ok], t)) * sign
        r0, r1, c0, c1 = rp[:-1][ok], rp[1:][ok], cp[:-1], cp[1:]
        near = np.zeros(d.shape[:2], dtype=bool)
        for a, b in np.argwhere(suspect):
            near |= ((r0 < a + 1.5) & (r1 > a - 0.5))[:, None] & ((c0 < b + 1.5) & (c1 > b - 0.5))[None, :]
        assert not ((d <= 0).any(-1) & ~near).any(), steps


def test_actuator_params_follow_and_their_rows_are_kept():
    d = tiny_face_dict(10, 9)
    d["muscles"]["cheek_puller"]["params"] = {"margin_row": 4, "opposite_row": 6, "row_weights": [0.0, 0.5, 1.0, 1.0, 0.5]}
    d["muscles"]["cheek_puller"]["block"] = {"rows": [3, 7], "cols": [0, 4]}
    face = FaceRig.model_validate(d)
    r = refine(face, [{"rows": [1, 8], "levels": 2}])
    p = r.face.muscles["cheek_puller"].params
    b = r.face.muscles["cheek_puller"].block
    # The rows an actuator names are feature lines: kept exactly, like creases.
    assert r.row_params[p["margin_row"]] == 4 and r.row_params[p["opposite_row"]] == 6
    half0, half = np.asarray(face.lattice.rows), np.asarray(r.face.lattice.rows)
    assert np.array_equal(half[p["margin_row"]], half0[4])
    # One weight per new block row, sampled at its design row (linear in between, exact on survivors).
    w = p["row_weights"]
    assert len(w) == b.rows[1] - b.rows[0] + 1
    assert np.allclose(w, np.interp(r.row_params[b.rows[0] : b.rows[1] + 1] - 3, np.arange(6), [0, 0.5, 1, 1, 0.5, 0]))
    assert w[p["margin_row"] - b.rows[0]] == 0.5


def test_a_landmark_on_a_block_edge_stays_in_the_block():
    d = tiny_face_dict(10, 9)
    d["landmarks"]["edge"] = {"row": 5, "col": 4}  # cheek_puller's block is cols [0, 4]
    face = FaceRig.model_validate(d)
    r = refine(face, [{"cols": [1, 7], "levels": 1}])
    lm, b = r.face.landmarks["edge"], r.face.muscles["cheek_puller"].block
    assert r.col_params[lm.col] == 3.75 and b.cols[0] <= lm.col <= b.cols[1]


@pytest.mark.skipif(not DEFAULT_FACE.is_file(), reason="the default face is not authored yet")
def test_default_face_rig_after_refinement_moves_landmarks_alike():
    from facs_engine.api import load_library
    from facs_engine.intensity import AURef

    lib = load_library(plugins=BUILTIN)  # the default face's actuator kinds are built in
    face = lib.face("default")
    n, m = face.lattice.shape
    fine = refine_face(face, [{"rows": [0, n - 1], "cols": [0, m - 1], "levels": 1}])
    assert list(face_findings(fine, kinds())) == []
    rig0, rig1 = load_rig(face, lib, plugins=BUILTIN), load_rig(fine, lib, plugins=BUILTIN)
    errors = []
    for au in rig0.au_numbers:
        if au in rig0.unavailable:
            continue
        p0, p1 = rig0.pose({AURef(au): 1.0}), rig1.pose({AURef(au): 1.0})
        scale = np.abs(p0.vertices - rig0.rest).max()
        if scale == 0:
            continue
        for name in face.landmarks:
            for side in ("L", "R"):
                m0 = rig0.landmark(p0.vertices, f"{name}.{side}") - rig0.landmark(rig0.rest, f"{name}.{side}")
                m1 = rig1.landmark(p1.vertices, f"{name}.{side}") - rig1.landmark(rig1.rest, f"{name}.{side}")
                errors.append(np.linalg.norm(m1 - m0) / scale)
    errors = np.asarray(errors)
    # Most landmarks move alike; the worst sit on a discontinuity of an AU's field (a block's edge,
    # a lid margin, the eye corner where the lid block ends), where a cut point has no exact
    # counterpart: the new point half a cut away lies on the other side of the jump.
    assert np.percentile(errors, 90) <= 0.05 and np.percentile(errors, 99) <= 0.25 and errors.max() <= 0.5


def test_the_jaw_lip_corner_keeps_its_weights():
    """A refined face's jaw weights with a lip-corner blend lie between those of the coarse points round
    each new point (both are linear along the lattice), and the blend still reaches the new points."""
    d = tiny_face_dict(10, 9)
    d["jaw"]["lip_corner"] = {"rows": [4, 6], "col_factors": [0.0, 0.5, 1.0], "fade_rows": 1}
    face = FaceRig.model_validate(d)
    r = refine(face, [{"rows": [2, 9], "cols": [0, 8], "levels": 1}])
    aus = {26: ActionUnit(au=26, name="Jaw Drop", rotations={"jaw": 12})}
    rig0, rig1 = load_rig(face, aus=aus, plugins=BUILTIN), load_rig(r.face, aus=aus, plugins=BUILTIN)
    w0 = dict(zip(rig0.jaw.vertices.tolist(), rig0.jaw.weights.tolist()))
    w1 = dict(zip(rig1.jaw.vertices.tolist(), rig1.jaw.weights.tolist()))
    t0, t1 = rig0.mesh.skin, rig1.mesh.skin
    blended = 0
    for ii, pr in enumerate(r.row_params):
        if not 3 <= pr <= 7:  # the corner rows with their fade (the block's own edges are tested above)
            continue
        for jj, pc in enumerate(r.col_params[:8]):
            around = [w0.get(t0.index(i, j), 0.0) for i in {int(np.floor(pr)), int(np.ceil(pr))}
                      for j in {int(np.floor(pc)), int(np.ceil(pc))}]
            w = w1.get(t1.index(ii, jj), 0.0)
            assert min(around) - 0.05 <= w <= max(around) + 0.05, (pr, pc, w, around)  # ramps re-discretized
            blended += 4 <= pr <= 6 and 0 < w < 1
    assert blended >= 4
