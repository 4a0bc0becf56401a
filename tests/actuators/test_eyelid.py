"""The eyelid kind: a lid block turns about the eye centre, and closing stops at ``gap`` of the other lid."""

import numpy as np
import pytest

from conftest import tiny_face_dict
from facs_engine.models.action_unit import ActionUnit
from facs_engine.models.face import FaceRig
from facs_engine.plugins import Plugins
from facs_engine.rig import load_rig

CENTRE = (3.0, 0.0, 0.0)  # the lid rows 1-3 and the lower margin (row 4) of the tiny head surround it


def lid_rig(**params):
    d = tiny_face_dict()
    d["muscles"]["lid"] = {
        "kind": "eyelid", "fibres": [{"bone": [3.0, 1.0, 0.0], "skin": [3.0, 1.0, 1.0]}], "radius": 1.0,
        "block": {"rows": [1, 3], "cols": [1, 3]},
        "params": {"lid": "upper", "margin": 3, "opposite": 4, "row_weights": [0.0, 0.5, 1.0], "centre": list(CENTRE),
                   **params},
    }  # fmt: skip
    aus = {1: ActionUnit(au=1, name="Close", muscles={"lid": -1.0}), 2: ActionUnit(au=2, name="Half", muscles={"lid": -0.5})}
    return load_rig(FaceRig.model_validate(d), aus=aus, plugins=Plugins(entry_points=False))


def angles(v, cy, cz):
    return np.arctan2(v[..., 1] - cy, v[..., 2] - cz), np.hypot(v[..., 1] - cy, v[..., 2] - cz)


@pytest.mark.parametrize("side", ["L", "R"])
def test_closing_turns_the_margin_to_gap_of_the_other_lid(side):
    rig = lid_rig(gap=0.05)
    topo = rig.mesh.skin
    posed = rig.pose("AU1").vertices
    cy, cz = CENTRE[1], CENTRE[2]
    for col in (1, 2, 3):
        m, o = topo.index(3, col, side), topo.index(4, col, side)
        phi_m, rho_m = angles(posed[m], cy, cz)
        phi_o, _ = angles(posed[o], cy, cz)
        assert phi_m - phi_o == pytest.approx(0.05 / rho_m, abs=1e-5)  # closed to the gap, not through
        assert np.array_equal(posed[o], rig.rest[o])  # the other lid is outside the block


def test_lid_points_keep_their_distance_to_the_eye_and_rows_follow_their_weights():
    rig = lid_rig()
    topo = rig.mesh.skin
    rest, half = rig.rest, rig.pose("AU2").vertices
    cy, cz = CENTRE[1], CENTRE[2]
    verts = topo.block_vertices((1, 3), (1, 3), "L")
    _, r0 = angles(rest[verts], cy, cz)
    _, r1 = angles(half[verts], cy, cz)
    assert r1 == pytest.approx(r0, abs=1e-5)  # a rotation about the x axis through the centre
    assert half[verts, 0] == pytest.approx(rest[verts, 0])
    turn = {}
    for row in (1, 2, 3):
        v = topo.index(row, 2, "L")
        turn[row] = angles(rest[v], cy, cz)[0] - angles(half[v], cy, cz)[0]
    assert turn[1] == pytest.approx(0.0, abs=1e-7) and turn[3] > 0.05
    assert turn[2] == pytest.approx(0.5 * turn[3], rel=1e-4)  # row weight 0.5 of the margin's turn


def test_angle_mode_opens_by_the_angle():
    rig = lid_rig(mode="angle", angle_deg=10.0)
    v = rig.mesh.skin.index(3, 2, "L")
    cy, cz = CENTRE[1], CENTRE[2]
    opened = angles(rig.pose("AU1").vertices[v], cy, cz)[0] - angles(rig.rest[v], cy, cz)[0]
    assert opened == pytest.approx(np.radians(10.0), abs=1e-6)  # c = -1 opens (upward) by angle_deg
