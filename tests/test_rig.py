"""The compiled rig: operator equals the formula, symmetry, sides, clamping, jaw, eyes."""

import numpy as np
import pytest

from facs_engine.actuators.muscle import displacement
from facs_engine.intensity import AURef
from facs_engine.models.action_unit import ActionUnit
from facs_engine.plugins import Plugins
from facs_engine.rig import load_rig


BUILTIN = Plugins(entry_points=False)
AUS = {
    1: ActionUnit(au=1, name="Cheek", muscles={"cheek_puller": -0.6}),
    2: ActionUnit(au=2, name="Stretch", muscles={"cheek_puller": 0.5}),
    4: ActionUnit(au=4, name="Brow", muscles={"brow_midline": -0.8}),
    26: ActionUnit(au=26, name="Jaw Drop", rotations={"jaw": 20}),
    61: ActionUnit(au=61, name="Eyes Left", rotations={"eyes_yaw": 30}),
}


@pytest.fixture
def rig(tiny_face):
    return load_rig(tiny_face, aus=AUS, plugins=BUILTIN)


def skin(rig, v):
    return v[: rig.mesh.n_skin]


def test_operator_matches_formula(rig, tiny_face):
    mu = tiny_face.muscles["cheek_puller"]
    pose = rig.pose({AURef(1, "L"): 1.0})
    topo = rig.mesh.skin
    verts = topo.block_vertices(mu.block.rows, mu.block.cols, "L")
    rest = rig.mesh.rest[: topo.n_vertices]
    bone = np.array([f.bone for f in mu.fibres])
    sk = np.array([f.skin for f in mu.fibres])
    expected = rest.copy()
    expected[verts] += displacement(rest[verts], bone, sk, mu.radius, -0.6)
    assert np.abs(skin(rig, pose.vertices) - expected).max() < 1e-5


def test_point_outside_block_never_moves(rig, tiny_face):
    mu = tiny_face.muscles["cheek_puller"]
    pose = rig.pose({AURef(1): 1.0, AURef(4): 1.0})
    moved = np.linalg.norm(skin(rig, pose.vertices) - skin(rig, rig.rest), axis=1) > 0
    topo = rig.mesh.skin
    inside = np.zeros(topo.n_vertices, bool)
    for side in "LR":
        inside[topo.block_vertices(mu.block.rows, mu.block.cols, side)] = True
        b = tiny_face.muscles["brow_midline"].block
        inside[topo.block_vertices(b.rows, b.cols, side)] = True
    assert moved.any()
    assert not moved[~inside].any()


def test_bilateral_au_keeps_symmetry(rig):
    v = skin(rig, rig.pose("AU1+AU4").vertices).astype(np.float64)
    mirror = rig.mesh.skin.mirror
    assert np.abs(v[mirror] * [-1, 1, 1] - v).max() < 1e-6
    assert np.abs(v - skin(rig, rig.rest)).max() > 0.1


def test_unilateral_au_moves_one_side_only(rig):
    v = skin(rig, rig.pose("L1").vertices)
    moved = np.linalg.norm(v - skin(rig, rig.rest), axis=1) > 0
    side = rig.mesh.skin.side
    assert moved[side == 1].any()
    assert not moved[side == -1].any()


def test_contraction_and_extension_limits(rig):
    rest = skin(rig, rig.rest)
    k = rig.actuators.index("cheek_puller.L")
    full = np.zeros(len(rig.actuators), np.float32)
    full[k] = -1.0
    contracted = skin(rig, rig.deform(full)) - rest
    full[k] = 0.5  # d
    extended = skin(rig, rig.deform(full)) - rest
    assert np.allclose(extended, -0.5 * contracted, atol=1e-5)


def test_summed_coefficients_clamp(rig):
    # AU1 gives -0.6 and AU2 +0.5 on the same muscle: they sum to -0.1, no clamp.
    pose = rig.pose("AU1+AU2")
    k = rig.actuators.index("cheek_puller.L")
    assert pose.coefficients[k] == pytest.approx(-0.1)
    assert pose.clamped == ()
    # Two AU2s at full on one side (bilateral + L) ask for c = 1.0 > d = 0.5: clamped and reported.
    pose = rig.pose({AURef(2): 1.0, AURef(2, "L"): 1.0})
    assert pose.coefficients[k] == pytest.approx(0.5)
    assert pose.clamped == ("cheek_puller.L",)


def test_midline_muscle_is_two_halves_sharing_the_midline(rig, tiny_face):
    k = rig.actuators.index("brow_midline.L")
    assert rig.pose("AU4").coefficients[k] == pytest.approx(-0.8)
    assert rig.pose("R4").coefficients[k] == 0.0
    rest = skin(rig, rig.rest)
    both = skin(rig, rig.pose("AU4").vertices) - rest
    left = skin(rig, rig.pose("L4").vertices) - rest
    side = rig.mesh.skin.side
    assert np.allclose(left[side == 1], both[side == 1], atol=1e-6)
    assert np.allclose(left[side == 0], both[side == 0] / 2, atol=1e-6)
    assert not left[side == -1].any()
    # The midline muscle alone moves the midline: its full field equals the plain formula there.
    mu = tiny_face.muscles["brow_midline"]
    top = rig.mesh.skin.index(1, 0)
    from facs_engine.actuators.muscle import displacement

    expected = displacement(rest[[top]].astype(float), np.array([mu.fibres[0].bone]), np.array([mu.fibres[0].skin]), mu.radius, -0.8)
    assert np.allclose(both[top], expected[0], atol=1e-5)


def test_jaw_opens_block_and_clamps(rig, tiny_face):
    v = skin(rig, rig.pose("AU26").vertices)
    rest = skin(rig, rig.rest)
    chin = rig.mesh.skin.index(tiny_face.landmarks["chin"].row, 0)
    assert v[chin, 1] < rest[chin, 1] - 0.5  # the chin drops
    jaw = rig.jaw
    outside = np.setdiff1d(np.arange(len(rest)), jaw.vertices)
    assert np.array_equal(v[outside], rest[outside])
    # Distance to the jaw axis is kept (it is a rotation).
    d0 = np.linalg.norm(np.cross(rest[jaw.vertices] - jaw.pivot, jaw.axis), axis=1)
    d1 = np.linalg.norm(np.cross(v[jaw.vertices] - jaw.pivot, jaw.axis), axis=1)
    assert np.allclose(d0, d1, atol=1e-4)
    huge = load_rig(tiny_face, aus={26: ActionUnit(au=26, name="j", rotations={"jaw": 80})}, plugins=BUILTIN)
    assert huge.pose("AU26").rotations["jaw"] == tiny_face.jaw.max_open_deg


def test_eyes_rotate_about_their_centres(rig):
    pose = rig.pose("AU61")
    for name in ("eye.L", "eye.R"):
        part = rig.mesh.part(name)
        s, e = part.vertices
        before = rig.rest[s:e]
        after = pose.vertices[s:e]
        r0 = np.linalg.norm(before - part.pivot, axis=1)
        r1 = np.linalg.norm(after - part.pivot, axis=1)
        assert np.allclose(r0, r1, atol=1e-4)
        front = np.argmax(before[:, 2])
        assert after[front, 0] > before[front, 0] + 0.3  # looks toward the face's left (+x)


def test_same_inputs_same_bytes(rig):
    a = rig.pose("AU1C+L2:0.3+AU26").vertices
    b = rig.pose("AU1C+L2:0.3+AU26").vertices
    assert a.tobytes() == b.tobytes()


def test_unknown_au_is_a_user_error(rig):
    from facs_engine.errors import FacsError

    with pytest.raises(FacsError, match="AU3"):
        rig.pose("AU3")


def test_au_naming_a_missing_muscle(tiny_face):
    from facs_engine.errors import FacsError

    rig = load_rig(tiny_face, aus={9: ActionUnit(au=9, name="x", muscles={"nope": -1}), **AUS}, plugins=BUILTIN)
    rig.pose("AU1")  # the other AUs still work on this face
    with pytest.raises(FacsError, match="nope"):
        rig.pose("AU9")


def test_jaw_edge_ramp():
    from facs_engine.jaw import edge_ramp

    w = edge_ramp(np.arange(0, 12), first=2, last=9, fade_first=1, fade_last=3)
    assert w.tolist() == [0, 0, 0.5, 1, 1, 1, 1, 0.75, 0.5, 0.25, 0, 0]


def test_jaw_corner_blend():
    from facs_engine.jaw import corner_blend

    rows = np.array([3, 4, 5, 6, 7, 8, 9, 5, 5, 6, 7, 4])
    cols = np.array([2, 2, 2, 2, 2, 2, 2, 0, 9, 1, 1, 1])
    g = corner_blend(rows, cols, (5, 7), 1, [0.0, 0.4, 1.0], fold_col_factors=[0.0, 0.0, 1.0],
                     upper_col_factors=[0.0, 0.2, 1.0])
    # fading over 1 row above and below the corner rows; 0 past the list's end; the fold row 6 and the
    # upper rows 4-5 read their own lists
    assert g.tolist() == pytest.approx([0.0, 0.5, 1.0, 1.0, 1.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.4, 0.1])


def test_jaw_lip_corner_turns_both_margins_alike(tiny_face):
    """With a lip_corner blend the corner column's rows all get the shared weight; elsewhere the block's."""
    from facs_engine.jaw import JawRig
    from facs_engine.lattice import build_topology
    from facs_engine.models.face import JawCorner

    jaw = tiny_face.jaw.model_copy(update={"lip_corner": JawCorner(rows=(2, 4), col_factors=[0.0, 1.0])})
    n, m = tiny_face.lattice.shape[:2]
    topo = build_topology(n, m)
    plain, blended = JawRig.compile(tiny_face.jaw, topo), JawRig.compile(jaw, topo)
    w0 = dict(zip(plain.vertices.tolist(), plain.weights.tolist()))
    w1 = dict(zip(blended.vertices.tolist(), blended.weights.tolist()))
    for r in (2, 3, 4):
        assert w1[topo.index(r, 1)] == pytest.approx(0.5)
    assert w1.get(topo.index(3, 0), 0.0) == pytest.approx(w0.get(topo.index(3, 0), 0.0))  # factor 0: unchanged


def test_jaw_lip_corner_outside_the_lattice_is_reported(tiny_face):
    from facs_engine.checks import face_findings
    from facs_engine.models.face import JawCorner

    n = tiny_face.lattice.shape[0]
    jaw = tiny_face.jaw.model_copy(update={"lip_corner": JawCorner(rows=(2, n), col_factors=[1.0])})
    found = dict(face_findings(tiny_face.model_copy(update={"jaw": jaw})))
    assert f"outside rows 0..{n - 1}" in found[("jaw", "lip_corner", "rows", 1)]


def test_face_file_subdivision_is_applied_at_compile(tiny_face):
    refined = type(tiny_face).model_validate({**tiny_face.model_dump(), "subdivision": [{"rows": [1, 6], "levels": 1}]})
    coarse_rig = load_rig(tiny_face, aus=AUS, plugins=BUILTIN)
    fine_rig = load_rig(refined, aus=AUS, plugins=BUILTIN)
    assert fine_rig.face.lattice.shape[0] > coarse_rig.face.lattice.shape[0]
    assert fine_rig.face.subdivision == []
    a = coarse_rig.landmark(coarse_rig.pose("AU1").vertices, "cheek.L") - coarse_rig.landmark(coarse_rig.rest, "cheek.L")
    b = fine_rig.landmark(fine_rig.pose("AU1").vertices, "cheek.L") - fine_rig.landmark(fine_rig.rest, "cheek.L")
    assert np.linalg.norm(a) > 0.1 and np.linalg.norm(a - b) < 0.25 * np.linalg.norm(a)
