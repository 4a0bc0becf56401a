"""Waters' elliptical sphincter: the field against hand-computed values, and on a compiled rig."""

import math

import numpy as np
import pytest

from conftest import tiny_face_dict
from facs_engine.actuators.sphincter import SphincterParams, sphincter_field
from facs_engine.models.action_unit import ActionUnit
from facs_engine.models.face import FaceRig
from facs_engine.plugins import Plugins
from facs_engine.rig import load_rig


def test_field_hand_computed():
    p = SphincterParams(semi_axes=(2.0, 1.0, 1.0), gain=(0.5, 0.5, 0.0), push=(0.1, 0.0, 0.3))
    centre = np.zeros(3)
    pts = np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0], [0.0, 0.5, 0]])
    d = sphincter_field(pts, centre, p)
    assert d[0] == pytest.approx([-0.1, 0, -0.3])  # at the centre: only the push (per unit c)
    w = math.cos(math.pi / 4)  # rho = 1/2
    assert d[1] == pytest.approx([-w * (0.5 * -1.0 + 0.1), 0, -w * 0.3])
    assert d[2].tolist() == [0, 0, 0]  # on the ellipsoid's surface: outside the falloff
    assert d[3] == pytest.approx([-w * 0.1, w * 0.5 * 0.5, -w * 0.3])
    mirrored = sphincter_field(pts, centre, p, mirror_x=True)
    assert mirrored[0] == pytest.approx([0.1, 0, -0.3])  # the .R side pushes toward -x


def test_a_contracting_ring_draws_points_toward_its_centre_never_past_it():
    d = tiny_face_dict()
    centre = d["lattice"]["rows"][4][0]
    d["muscles"]["ring"] = {
        "kind": "sphincter", "side": "midline", "fibres": [{"bone": [0.0, centre[1], centre[2] - 2], "skin": centre}],
        "radius": 1.0, "block": {"rows": [2, 6], "cols": [0, 4]},
        "params": {"semi_axes": [7.0, 7.0, 7.0], "gain": [0.5, 0.5, 0.5]},
    }  # fmt: skip
    rig = load_rig(FaceRig.model_validate(d), aus={1: ActionUnit(au=1, name="Ring", muscles={"ring": -1.0})},
                   plugins=Plugins(entry_points=False))  # fmt: skip
    rest = rig.rest[: rig.mesh.n_skin]
    posed = rig.pose("AU1").vertices[: rig.mesh.n_skin]
    r0 = np.linalg.norm(rest - centre, axis=1)
    r1 = np.linalg.norm(posed - centre, axis=1)
    w = np.where(r0 < 7.0, np.cos(np.minimum(r0 / 7.0, 1.0) * np.pi / 2), 0.0)
    inside = np.flatnonzero(w > 0)
    topo = rig.mesh.skin
    block = np.union1d(topo.block_vertices((2, 6), (0, 4), "L"), topo.block_vertices((2, 6), (0, 4), "R"))
    moved = np.intersect1d(inside, block)
    assert len(moved) > 4
    # Each point goes w * gain of the way to the centre (the midline's halves add up to one).
    assert r1[moved] == pytest.approx(r0[moved] * (1 - 0.5 * w[moved]), abs=1e-5)
    still = np.setdiff1d(np.arange(len(rest)), moved)
    assert np.array_equal(posed[still], rest[still])
