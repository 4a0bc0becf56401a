"""Per-frame vertex normals (paper §5) on a tiny lattice: the plain mean, and the upper-lid crease rule.

The expectations are computed here independently of facs_engine.normals' sparse incidence matrix:
by searching the triangle list for the faces around a vertex.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ellipsoid_rows

from facs_engine.lattice import build_topology, mirror_positions
from facs_engine.normals import VertexNormals, face_normals

N_ROWS, N_COLS = 7, 6
CREASE = 3


@pytest.fixture
def lattice():
    half = np.asarray(ellipsoid_rows(N_ROWS, N_COLS), dtype=np.float64)
    # Make the crease row a real ridge: pull its points outward, so the faces above and below tilt apart.
    half[CREASE, :, [0, 2]] *= 1.12
    half[CREASE, [0, -1], 0] = 0.0
    verts = mirror_positions(half, np.array([0.0, 11.0, 0.0]))
    topo = build_topology(N_ROWS, N_COLS)
    return verts, topo


def _unit(v):
    return v / np.linalg.norm(v)


def _expected_plain(verts, tris, v):
    fn = face_normals(verts, tris)
    around = np.flatnonzero((tris == v).any(axis=1))
    return _unit(fn[around].sum(axis=0)), around


def test_plain_vertex_normal_is_the_mean_of_the_adjacent_face_normals(lattice):
    verts, topo = lattice
    normals = VertexNormals(len(verts), topo.triangles)(verts)
    for v in range(len(verts)):
        want, around = _expected_plain(verts, topo.triangles, v)
        assert len(around) >= 2  # the bottom row is an open edge
        np.testing.assert_allclose(normals[v], want, atol=1e-5)
    # They point outward (the ellipsoid is convex about its centre).
    centre = verts.mean(axis=0)
    assert (np.einsum("ij,ij->i", normals, verts - centre) > 0).all()


def test_crease_row_uses_only_the_two_quads_of_the_row_above(lattice):
    verts, topo = lattice
    tris = topo.triangles
    plain = VertexNormals(len(verts), tris)(verts)
    creased = VertexNormals(len(verts), tris, topo, creases=[CREASE])(verts)
    fn = face_normals(verts, tris)
    crease_vertices = np.flatnonzero(topo.row == CREASE)
    assert len(crease_vertices) == 2 * N_COLS - 2  # the whole ring, both halves
    for v in crease_vertices:
        around = np.flatnonzero((tris == v).any(axis=1))
        # Faces of the cell row above: they have a vertex in row CREASE - 1.
        above = [t for t in around if (topo.row[tris[t]] == CREASE - 1).any()]
        below = [t for t in around if (topo.row[tris[t]] == CREASE + 1).any()]
        assert above and below and set(above).isdisjoint(below)
        # Those faces belong to exactly two quads (the ones left and right of the vertex).
        quads = {tuple(np.argwhere(topo.quad_triangles[CREASE - 1] == t)[0][:1]) for t in above}
        assert len(quads) == 2
        want = _unit(fn[above].sum(axis=0))
        np.testing.assert_allclose(creased[v], want, atol=1e-5)
        # And it differs from the plain mean, which also averages the faces below.
        assert np.degrees(np.arccos(np.clip(creased[v] @ plain[v], -1, 1))) > 2.0
    # Every other vertex keeps the plain mean.
    others = np.setdiff1d(np.arange(len(verts)), crease_vertices)
    np.testing.assert_allclose(creased[others], plain[others], atol=1e-6)


def test_row_zero_is_never_a_crease(lattice):
    verts, topo = lattice
    plain = VertexNormals(len(verts), topo.triangles)(verts)
    zero = VertexNormals(len(verts), topo.triangles, topo, creases=[0])(verts)
    np.testing.assert_allclose(zero, plain, atol=1e-6)


def test_degenerate_faces_do_not_poison_normals():
    verts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0]], dtype=np.float64)
    tris = np.array([[0, 1, 2], [1, 2, 3]], dtype=np.int32)  # the second has zero area
    n = VertexNormals(4, tris)(verts)
    assert np.isfinite(n).all()
    np.testing.assert_allclose(n[0], [0, 0, 1], atol=1e-6)


@pytest.mark.parametrize("threads", [1, 2])
def test_two_threads_and_a_reused_output_give_the_same_normals(lattice, threads):
    verts, topo = lattice
    one = VertexNormals(len(verts), topo.triangles, topo, creases=[CREASE], threads=1)
    many = VertexNormals(len(verts), topo.triangles, topo, creases=[CREASE], threads=threads)
    assert many.threads == threads
    out = np.full((len(verts), 3), np.nan, dtype=np.float32)
    for k in range(2):  # the second call must not see the first call's buffers
        moved = verts * (1.0 + 0.1 * k)
        got = many(moved, out=out)
        assert got is out
        np.testing.assert_allclose(got, one(moved), atol=1e-6)
        for v in range(0, len(verts), 7):
            if topo.row[v] != CREASE:
                np.testing.assert_allclose(got[v], _expected_plain(moved, topo.triangles, v)[0], atol=1e-5)


@pytest.mark.parametrize("share", [0.05, 0.2, 0.9])
def test_a_partly_moved_frame_gives_the_full_computation_bit_for_bit(lattice, share):
    """Where few vertices moved only their faces' normals are recomputed; more than
    INCREMENTAL_MAX_MOVED recomputes all. Either way the result is a fresh object's, exactly."""
    verts, topo = lattice
    rng = np.random.default_rng(3)
    frames = VertexNormals(len(verts), topo.triangles, topo, creases=[CREASE])
    frames(verts)
    moved = verts.copy()
    for _ in range(3):  # a chain of frames: each builds on the last call's buffers
        pick = rng.random(len(verts)) < share
        pick[0] = True
        moved = moved.copy()
        moved[pick] += rng.normal(scale=0.05, size=(int(pick.sum()), 3))
        got = frames(moved)
        fresh = VertexNormals(len(verts), topo.triangles, topo, creases=[CREASE])(moved)
        assert np.array_equal(got, fresh)
    assert np.array_equal(frames(moved), fresh)  # nothing moved: the same normals


def test_a_vertex_count_change_recomputes_everything(lattice):
    verts, topo = lattice
    normals = VertexNormals(len(verts), topo.triangles)
    normals(verts)
    with pytest.raises(ValueError):
        normals(verts[:-1])  # the wrong shape is refused, not half-updated
    np.testing.assert_array_equal(normals(verts * 1.5), VertexNormals(len(verts), topo.triangles)(verts * 1.5))
