"""Rig.recompile_muscles / set_skin_rest / muscles_at: an editor's partial recompile equals a full build."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.api import default_plugins, load_library
from facs_engine.errors import FacsError
from facs_engine.lattice import lattice_positions
from facs_engine.rig import Rig


@pytest.fixture(scope="module")
def lib():
    return load_library()


def _moved_face(face, row, col, delta):
    rows = [list(r) for r in face.lattice.rows]
    rows[row][col] = tuple(float(a + b) for a, b in zip(rows[row][col], delta))
    return face.model_copy(update={"lattice": face.lattice.model_copy(update={"rows": rows})})


def _dense(rig):
    return rig.operator.matrix.toarray()


def test_partial_recompile_after_moving_a_point_equals_a_full_build(lib):
    kinds = default_plugins().actuator_kinds()
    face = lib.face()
    rig = Rig(face, lib.action_units(), kinds)
    row, col = 36, 4  # inside the mouth's muscles' blocks
    moved = _moved_face(face, row, col, (0.3, -0.2, 0.4))
    v = rig.mesh.skin.index(row, col)
    names = rig.muscles_at([v, rig.mesh.skin.mirror[v]])
    assert "zygomaticus_major" in names and "frontalis_medial" not in names
    before = _dense(rig)
    rig.set_skin_rest(lattice_positions(moved.lattice))
    rig.recompile_muscles(names)
    full = Rig(moved, lib.action_units(), kinds)
    np.testing.assert_allclose(_dense(rig), _dense(full), atol=1e-6)
    assert np.abs(_dense(rig) - before).max() > 1e-4  # the moved point's weights changed
    np.testing.assert_allclose(rig.pose("AU12").vertices, full.pose("AU12").vertices, atol=1e-5)


def test_recompile_with_a_new_block_and_radius(lib):
    kinds = default_plugins().actuator_kinds()
    face = lib.face()
    rig = Rig(face, lib.action_units(), kinds)
    mu = face.muscles["zygomaticus_major"]
    new_mu = mu.model_copy(update={"radius": 2.6, "max_stretch": 0.25, "block": mu.block.model_copy(update={"cols": (1, 12)})})
    edited = face.model_copy(update={"muscles": {**face.muscles, "zygomaticus_major": new_mu}})
    rig.recompile_muscles(["zygomaticus_major"], face=edited)
    full = Rig(edited, lib.action_units(), kinds)
    np.testing.assert_allclose(_dense(rig), _dense(full), atol=1e-6)
    np.testing.assert_array_equal(rig.upper, full.upper)


def test_recompile_refuses_a_changed_muscle_set(lib):
    face = lib.face()
    rig = Rig(face, lib.action_units())
    fewer = face.model_copy(update={"muscles": dict(list(face.muscles.items())[1:])})
    with pytest.raises(FacsError, match="build a new Rig"):
        rig.recompile_muscles([], face=fewer)
