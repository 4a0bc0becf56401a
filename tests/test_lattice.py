import numpy as np
import pytest

from facs_engine.lattice import build_topology, lattice_positions
from facs_engine.models.face import FaceRig

from conftest import tiny_face_dict


@pytest.fixture
def surface():
    face = FaceRig.model_validate(tiny_face_dict(8, 7))
    return lattice_positions(face.lattice), build_topology(8, 7)


def test_vertex_count_shares_midline(surface):
    pos, topo = surface
    n, m = 8, 7
    assert len(pos) == topo.n_vertices == n * m + n * (m - 2) + 1
    # No duplicated positions: the midline is shared, not doubled.
    assert len(np.unique(np.round(pos, 9), axis=0)) == len(pos)


def test_triangles_face_outward(surface):
    pos, topo = surface
    p = pos[topo.triangles]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    centre = p.mean(axis=1) - pos.mean(axis=0)
    assert (np.einsum("ij,ij->i", normal, centre) > 0).all()


def test_surface_is_closed_but_for_the_neck(surface):
    _, topo = surface
    t = topo.triangles
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    uniq, count = np.unique(edges, axis=0, return_counts=True)
    assert set(count.tolist()) <= {1, 2}
    boundary = uniq[count == 1]
    # The only open edge loop is the last row (the neck): 2m - 2 edges.
    assert len(boundary) == 2 * 7 - 2
    assert set(topo.row[boundary.ravel()].tolist()) == {7}


def test_mirror_map(surface):
    pos, topo = surface
    assert np.allclose(pos[topo.mirror] * [-1, 1, 1], pos)
    assert (topo.mirror[topo.mirror] == np.arange(topo.n_vertices)).all()
    assert topo.index(3, 0, "R") == topo.index(3, 0, "L")
    assert topo.index(3, 2, "R") == topo.mirror[topo.index(3, 2, "L")]


def test_triangulation_is_mirror_symmetric(surface):
    _, topo = surface
    tris = {tuple(sorted(t)) for t in topo.triangles.tolist()}
    mirrored = {tuple(sorted(topo.mirror[list(t)].tolist())) for t in tris}
    assert tris == mirrored
