"""skin_uv: the lattice's (col, row) normalised over the design lattice, shared by both halves."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.face_mesh import build_face_mesh
from facs_engine.lattice import LEFT, RIGHT, build_topology
from facs_engine.uv import skin_uv


def test_corners_midlines_and_mirror(tiny_face):
    mesh = build_face_mesh(tiny_face)
    topo = mesh.skin
    uv = skin_uv(mesh)
    n, m = topo.n_rows, topo.n_cols
    assert uv.shape == (mesh.n_skin, 2) and uv.dtype == np.float32
    assert uv[topo.index(0, 0)].tolist() == [0.0, 0.0]  # top row, front midline
    assert uv[topo.index(n - 1, m - 1)].tolist() == [1.0, 1.0]  # bottom row, back midline
    np.testing.assert_array_equal(uv, uv[topo.mirror])  # the mirrored half shares the map
    r, c = 2, 1
    assert uv[topo.index(r, c, RIGHT)] == pytest.approx([c / (m - 1), r / (n - 1)])
    assert uv[topo.index(r, c, LEFT)] == pytest.approx([c / (m - 1), r / (n - 1)])
    assert uv[topo.crown].tolist() == [0.5, 0.0]
    assert ((uv >= 0) & (uv <= 1)).all()


def test_refined_rows_keep_design_coordinates():
    topo = build_topology(5, 3)  # a lattice refined from 3 design rows: params 0, .25, .75, 1.75, 2
    uv = skin_uv(topo, row_params=np.array([0, 0.25, 0.75, 1.75, 2.0]))
    assert uv[topo.index(2, 0), 1] == pytest.approx(0.75 / 2)
    with pytest.raises(ValueError, match="do not fit"):
        skin_uv(topo, row_params=np.arange(4.0))
