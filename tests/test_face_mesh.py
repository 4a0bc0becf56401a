"""The assembled head mesh: skin material regions (e.g. the lips) by lattice block, on both halves."""

import numpy as np

from facs_engine.face_mesh import build_face_mesh
from facs_engine.models.face import FaceRig
from facs_engine.subdivision import refine_face

from conftest import tiny_face_dict


def face_with_lips(**extra):
    d = tiny_face_dict()
    d["skin_materials"] = {"lips": [{"rows": [4, 6], "cols": [0, 2]}]}
    d.update(extra)
    return FaceRig.model_validate(d)


def lip_triangles(mesh):
    skin = mesh.part("skin")
    return np.concatenate([np.arange(a, b) for m, a, b in skin.materials if m == "lips"])


def test_quads_inside_a_block_take_its_material_on_both_halves():
    mesh = build_face_mesh(face_with_lips())
    skin = mesh.part("skin")
    # The runs cover the skin's triangles exactly once, in order.
    assert skin.materials[0][1] == 0 and skin.materials[-1][2] == skin.triangles[1]
    assert all(a[2] == b[1] for a, b in zip(skin.materials, skin.materials[1:]))
    tris = lip_triangles(mesh)
    corners = mesh.triangles[tris]
    rows, cols, side = mesh.skin.row[corners], mesh.skin.col[corners], mesh.skin.side[corners]
    assert ((rows >= 4) & (rows <= 6) & (cols <= 2)).all()
    # 2 cell rows x (2 quads on each half) x 2 triangles, mirror-symmetric.
    assert len(tris) == 2 * 4 * 2
    assert (side == 1).any() and (side == -1).any()


def test_material_blocks_follow_subdivision():
    coarse = face_with_lips()
    fine = refine_face(coarse, [{"rows": [2, 7], "levels": 1}])
    a, b = build_face_mesh(coarse), build_face_mesh(fine)
    area = lambda m, t: np.linalg.norm(np.cross(*(m.rest[m.triangles[t]][:, k] - m.rest[m.triangles[t]][:, 0] for k in (1, 2))), axis=1).sum() / 2  # noqa: E731
    ratio = area(b, lip_triangles(b)) / area(a, lip_triangles(a))
    assert 0.75 < ratio < 1.3  # the same part of the surface, give or take the B-spline's smoothing
