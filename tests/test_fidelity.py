"""Fidelity of the default face at intensity E: each AU shows the FACS manual's appearance changes.

Magnitudes are fractions of the inter-ocular distance IOD (the distance between the pupils' lid
landmarks, left and right, about 6.3 cm), as face-analysis work states them, so a detector or a coder
sees them on a face of any size. These are floors (issue 9, item 4): do not loosen them to pass.
The image tests (marked gl) count the pixels of each material in a front render where geometry
alone cannot say what a viewer sees (closed lids, the red of the lips, the teeth).
"""

from __future__ import annotations

import numpy as np
import pytest



# ``lib`` and ``rig`` (the shipped library, the default face's rig) come from conftest.py.


@pytest.fixture(scope="module")
def iod(rig):
    return float(np.linalg.norm(rig.landmark(rig.rest, "upper_lid_centre.L") - rig.landmark(rig.rest, "upper_lid_centre.R")))


_poses: dict = {}


def posed(rig, aus):
    if aus not in _poses:
        _poses[aus] = rig.pose(aus).vertices.astype(np.float64) if aus else rig.rest.astype(np.float64)
    return _poses[aus]


def move(rig, aus, name):
    """Motion of a landmark from rest, cm (x toward the face's left, y up, z forward)."""
    return rig.landmark(posed(rig, aus), name) - rig.landmark(rig.rest, name)


def mouth_width(rig, aus=None):
    v = posed(rig, aus)
    return float(rig.landmark(v, "mouth_corner.L")[0] - rig.landmark(v, "mouth_corner.R")[0])


def margin_gaps(rig, aus=None):
    """(x, gap) of the lip margins in each mouth column on the left: x of the column, vertical gap cm."""
    sk, v = rig.mesh.skin, posed(rig, aus)
    ul, ll = rig.face.landmarks["upper_lip_centre"], rig.face.landmarks["lower_lip_centre"]
    corner = rig.face.landmarks["mouth_corner"].col
    rows_up, rows_lo = ul.row + 1, ll.row - 1  # the margin rows next to the mouth fold
    out = []
    for c in range(corner + 1):
        a, b = v[sk.index(rows_up, c)], v[sk.index(rows_lo, c)]
        out.append((float((a[0] + b[0]) / 2), float(a[1] - b[1])))
    return out


def lips_forward(rig, aus):
    return float(min(move(rig, aus, "upper_lip_centre")[2], move(rig, aus, "lower_lip_centre")[2]))


# -- brows -----------------------------------------------------------------------------------------
def test_au1_raises_the_inner_brow(rig, iod):
    assert move(rig, "AU1", "inner_brow.L")[1] >= 0.12 * iod


def test_au2_raises_the_outer_brow(rig, iod):
    assert move(rig, "AU2", "outer_brow.L")[1] >= 0.12 * iod


def test_au1_plus_2_raises_both_parts_at_least_as_much_as_each_alone(rig):
    both = "AU1+AU2"
    assert move(rig, both, "inner_brow.L")[1] >= move(rig, "AU1", "inner_brow.L")[1]
    assert move(rig, both, "outer_brow.L")[1] >= move(rig, "AU2", "outer_brow.L")[1]
    assert move(rig, both, "mid_brow.L")[1] >= max(move(rig, "AU1", "mid_brow.L")[1], move(rig, "AU2", "mid_brow.L")[1])


def test_au4_lowers_the_brow_and_draws_the_brows_together(rig, iod):
    assert -move(rig, "AU4", "inner_brow.L")[1] >= 0.08 * iod
    v, r = posed(rig, "AU4"), rig.rest
    gap = lambda p: rig.landmark(p, "inner_brow.L")[0] - rig.landmark(p, "inner_brow.R")[0]  # noqa: E731
    assert gap(r) - gap(v) >= 0.06 * iod


# -- eyes ------------------------------------------------------------------------------------------
def _eye(rig):
    eye = next(c for c in rig.face.components.values() if c.kind == "eye")
    return np.asarray(eye.place.translate, float), float(eye.radius), float(eye.iris_radius)


def test_au5_shows_sclera_above_the_iris(rig):
    c, r, ri = _eye(rig)
    iris_top = c[1] + r * ri / r  # the iris disc's upper edge (the cornea faces +z)
    assert rig.landmark(rig.rest, "upper_lid_centre.L")[1] < iris_top  # at rest the lid covers it
    assert rig.landmark(posed(rig, "AU5"), "upper_lid_centre.L")[1] > iris_top + 0.05


@pytest.mark.parametrize("aus, sign", [("AU63", 1), ("AU64", -1)])
def test_au63_au64_move_the_iris_and_the_upper_lid_follows(rig, aus, sign):
    _, _, ri = _eye(rig)
    part = next(p for p in rig.mesh.parts if p.attach == "eye")
    s, e = part.vertices
    front = rig.rest[s:e, 2] > np.percentile(rig.rest[s:e, 2], 97)  # the cornea's cap: moves with the iris
    dy = float((posed(rig, aus)[s:e][front, 1] - rig.rest[s:e][front, 1]).mean())
    assert sign * dy >= 0.30 * 2 * ri
    lid = sign * move(rig, aus, "upper_lid_centre.L")[1]
    assert lid >= 0.5 * sign * dy  # the upper lid follows the gaze, as real lids do


# -- mouth -----------------------------------------------------------------------------------------
def test_au25_parts_the_lips(rig):
    gap = dict(margin_gaps(rig, "AU25"))
    assert max(gap.values()) >= 0.10 * mouth_width(rig)


@pytest.mark.parametrize("aus", ["AU26", "AU27", "AU25+AU26"])
def test_open_mouth_is_an_oval_with_the_corners_together(rig, aus):
    """A dropped jaw opens an oval, not a box: the lip corners stay together as a point (their margins
    within 2 mm vertically), the opening is tallest near the midline and lowers steadily toward the
    corners, and at 70 % of the half width it is clearly lower than at the midline (an ellipse: 71 %;
    a box cut into the face: ~100 %)."""
    gaps = margin_gaps(rig, aus)
    x, h = np.array([g[0] for g in gaps]), np.array([g[1] for g in gaps])
    assert h[-1] <= 0.2, f"{aus}: the corner's margins are {10 * h[-1]:.1f} mm apart"
    top = int(np.argmax(h))
    assert x[top] <= 0.3 * x[-1] and (np.diff(h[top:]) <= 0).all(), f"{aus}: gaps {np.round(10 * h, 1)} mm"
    assert np.interp(0.7 * x[-1], x, h) <= 0.8 * h[0]


def test_au18_puckers_narrow_and_forward(rig):
    assert mouth_width(rig, "AU18") <= 0.75 * mouth_width(rig)
    assert lips_forward(rig, "AU18") >= 0.6


def test_au22_funnels_forward_with_a_round_opening(rig):
    assert lips_forward(rig, "AU22") >= 0.5
    gaps = margin_gaps(rig, "AU22")
    height = max(g for _, g in gaps)  # the opening's tallest point
    rest = dict(margin_gaps(rig))
    # the opening reaches out to where the lips part by more than at rest plus 1 mm
    open_x = [x for (x, g), g0 in zip(gaps, rest.values()) if g > g0 + 0.1]
    assert open_x, "AU22 must open the lips"
    width = 2 * max(open_x)
    assert height > 0 and width / height <= 2.0


def test_neutral_is_neutral(rig):
    """The rest face neither presses nor parts its lips noticeably, and its lids show the iris."""
    gaps = [g for _, g in margin_gaps(rig)]
    assert 0.0 < gaps[0] < 0.2
    c, r, ri = _eye(rig)
    up = rig.landmark(rig.rest, "upper_lid_centre.L")[1] - c[1]
    lo = c[1] - rig.landmark(rig.rest, "lower_lid_centre.L")[1]
    assert up > 0.6 * ri and lo > 0.6 * ri  # not squinting: most of the iris is visible


# -- images: what a viewer sees ----------------------------------------------------------------------
def _classes(img: np.ndarray) -> dict[str, np.ndarray]:
    """Boolean masks of the materials by their colour in an sRGB render (H, W, 3) uint8."""
    f = img.astype(np.float64) / 255.0
    R, G, B = f[..., 0], f[..., 1], f[..., 2]
    hi, lo = f.max(-1), f.min(-1)
    return {
        "iris": (G > R + 0.06) & (G > B + 0.06),
        "sclera": (hi - lo < 0.09) & (hi > 0.7),
        "lips": (R > 0.25) & ((R - G) / np.maximum(R, 1e-6) > 0.33) & (B < R),
        "teeth": (hi - lo < 0.2) & (hi > 0.55) & (R >= B) & ~((hi - lo < 0.09) & (B > R - 0.01)),
    }


@pytest.fixture(scope="module")
def renderer(rig):
    pytest.importorskip("moderngl")
    from facs_engine_plugins.gl import camera, scene

    gl = type("gl", (), {"SceneRenderer": scene.SceneRenderer, "Camera": camera.Camera})
    try:
        r = gl.SceneRenderer(rig.mesh, width=320, height=320, samples=0, supersample=1, creases=rig.face.lattice.creases)
    except Exception as exc:  # no GL on this machine
        pytest.skip(f"no headless GL: {exc}")
    yield gl, r
    r.release()


def _shot(rig, renderer, aus, target, half_height):
    gl, r = renderer
    cam = gl.Camera(target, 0.0, 0.0, 60.0, True, half_height, 30.0, 20.0)
    return _classes(r.image(posed(rig, aus), cam))


@pytest.mark.gl
@pytest.mark.parametrize("aus", ["AU43", "AU45"])
def test_closed_lids_hide_all_of_the_eye(rig, renderer, aus):
    c, _, _ = _eye(rig)
    rest = _shot(rig, renderer, None, (0.0, float(c[1]), 8.0), 4.0)
    assert rest["iris"].sum() > 200 and rest["sclera"].sum() > 100  # the classifier sees an open eye
    shut = _shot(rig, renderer, aus, (0.0, float(c[1]), 8.0), 4.0)
    assert shut["iris"].sum() == 0 and shut["sclera"].sum() == 0


@pytest.mark.gl
def test_au28_rolls_the_red_of_the_lips_in(rig, renderer):
    y = float(rig.landmark(rig.rest, "upper_lip_centre")[1])
    rest = _shot(rig, renderer, None, (0.0, y, 8.0), 3.0)["lips"].sum()
    assert rest > 500
    assert _shot(rig, renderer, "AU28", (0.0, y, 8.0), 3.0)["lips"].sum() <= 0.4 * rest


@pytest.mark.gl
@pytest.mark.parametrize("aus", [None, "AU23", "AU24"])
def test_closed_lips_show_no_teeth(rig, renderer, aus):
    """At rest (and pressed or tightened) the lips meet: no line of teeth between them in a front render."""
    y = float(rig.landmark(rig.rest, "upper_lip_centre")[1])
    shot = _shot(rig, renderer, aus, (0.0, y, 8.0), 3.0)
    assert shot["lips"].sum() > 500  # the classifier sees the lips
    assert shot["teeth"].sum() == 0


@pytest.mark.gl
def test_au25_shows_the_teeth(rig, renderer):
    y = float(rig.landmark(rig.rest, "upper_lip_centre")[1])
    rest = _shot(rig, renderer, None, (0.0, y, 8.0), 3.0)["teeth"].sum()
    parted = _shot(rig, renderer, "AU25", (0.0, y, 8.0), 3.0)["teeth"].sum()
    assert parted > rest + 150


def _visible_teeth(rig, renderer, aus, part: str) -> np.ndarray:
    """(H, W) bool: teeth pixels of a front render of the mouth that change when ``part`` is taken away,
    i.e. what a viewer sees of that row of teeth (not hidden by the lips or the other row)."""
    gl, r = renderer
    y = float(rig.landmark(rig.rest, "upper_lip_centre")[1])
    cam = gl.Camera((0.0, y, 8.0), 0.0, 0.0, 60.0, True, 3.0, 30.0, 20.0)
    v = posed(rig, aus)
    s, e = rig.mesh.part(part).vertices
    away = v.copy()
    away[s:e, 2] -= 100.0  # behind the far clip plane
    img, bare = r.image(v, cam), r.image(away, cam)
    return _classes(img)["teeth"] & (np.abs(img.astype(np.int16) - bare).sum(-1) > 30)


@pytest.mark.gl
@pytest.mark.parametrize("aus", [None, "AU23", "AU24"])
def test_closed_lips_hide_the_upper_incisors(rig, renderer, aus):
    """Their edges lie below the lip line, behind the lower lip: at rest nothing of them shows."""
    assert _visible_teeth(rig, renderer, aus, "upper_teeth").sum() == 0


@pytest.mark.gl
@pytest.mark.parametrize("aus", ["AU26", "AU25+AU26", "AU27"])
def test_open_mouth_shows_the_upper_incisors(rig, renderer, aus):
    """Lips parted or jaw dropped: the edges of the upper incisors show below the upper lip, as a person's
    do (a band of teeth at least 1.5 mm tall across the front teeth, at least 2 cm wide), while the lower
    lip covers most of the lower ones in a jaw drop (AU26) without parted lips."""
    cm = 6.0 / 320  # per pixel: half height 3 cm over 320 px
    up = _visible_teeth(rig, renderer, aus, "upper_teeth")
    cols = np.nonzero(up.any(0))[0]
    assert len(cols), f"{aus}: no upper teeth in sight"
    assert (cols[-1] - cols[0] + 1) * cm >= 2.0
    front = up[:, 160 - 27 : 160 + 27].sum(0)  # the central incisors, 1 cm either side of the midline
    assert np.median(front) * cm >= 0.15
    if aus == "AU26":
        assert _visible_teeth(rig, renderer, aus, "lower_teeth").sum() < up.sum()


@pytest.fixture(scope="module")
def mapped(rig, renderer):
    """A renderer with the face's colour and wrinkle maps (the painted eyebrows)."""
    from facs_engine_plugins.gl.skin_maps import SkinMaps

    gl, _ = renderer
    r = gl.SceneRenderer(rig.mesh, width=320, height=320, samples=0, supersample=1,
                         creases=rig.face.lattice.creases, maps=SkinMaps.from_rig(rig))
    yield gl, r
    r.release()


def _brow_rows(rig, mapped, aus):
    """Mean image row (px, down) of the face's left painted eyebrow, medial and lateral thirds."""
    gl, r = mapped
    eye_top = float(_eye(rig)[0][1]) + 0.55
    cam = gl.Camera((0.0, 2.0, 8.0), 0.0, 0.0, 60.0, True, 4.0, 30.0, 20.0)
    from facs_engine.intensity import parse_au_list

    it = {} if aus is None else parse_au_list(aus)
    img = r.image(posed(rig, aus), cam, intensities=it).astype(np.float64) / 255.0
    R, B = img[..., 0], img[..., 2]
    row_of_eye_top = 160 + (2.0 - eye_top) / 4.0 * 160
    hair = (img.sum(-1) < 1.5) & (R - B > 0.3 * R) & (np.arange(320)[:, None] < row_of_eye_top)
    ys, xs = np.nonzero(hair[:, 160:])
    lo, hi = np.percentile(xs, [33, 67])
    return float(ys[xs < lo].mean()), float(ys[xs > hi].mean())


@pytest.mark.gl
def test_au1_plus_2_raises_the_painted_brows_at_least_as_much_as_each_alone(rig, mapped):
    """What a viewer sees: the eyebrows' hair, medial and lateral, rises at least as far with AU1+2."""
    rest = _brow_rows(rig, mapped, None)
    au1, au2, both = (_brow_rows(rig, mapped, a) for a in ("AU1", "AU2", "AU1+AU2"))
    up = lambda p: (rest[0] - p[0], rest[1] - p[1])  # noqa: E731  (pixels up)
    assert up(au1)[0] > 10 and up(au2)[1] > 10  # each raises its own part visibly
    assert up(both)[0] >= up(au1)[0] and up(both)[1] >= up(au2)[1]
    assert min(up(both)) >= max(up(au1)[1], up(au2)[0])  # the whole brow: no part left behind
    au4 = _brow_rows(rig, mapped, "AU4")
    assert au4[0] - rest[0] > 8  # AU4 visibly lowers the inner brow


# -- emotions (EMFACS prototypes at apex) --------------------------------------------------------------
def _expr(rig, lib, name):
    key = f"expr:{name}"
    if key not in _poses:
        _poses[key] = rig.pose(lib.expression_aus(name)).vertices.astype(np.float64)
    return _poses[key]


def _emove(rig, lib, name, lm):
    return rig.landmark(_expr(rig, lib, name), lm) - rig.landmark(rig.rest, lm)


def test_sadness_raises_the_inner_brows_and_draws_them_together(rig, lib, iod):
    assert _emove(rig, lib, "sadness", "inner_brow.L")[1] >= 0.06 * iod
    assert _emove(rig, lib, "sadness", "inner_brow.L")[0] < 0  # toward the midline
    assert _emove(rig, lib, "sadness", "mouth_corner.L")[1] <= -0.04 * iod


@pytest.mark.parametrize("name", ["surprise", "fear"])
def test_surprise_and_fear_widen_the_eyes(rig, lib, name):
    c, r, ri = _eye(rig)
    v = _expr(rig, lib, name)
    assert rig.landmark(v, "upper_lid_centre.L")[1] > c[1] + ri  # sclera above the iris
    assert _emove(rig, lib, name, "lower_lid_centre.L")[1] <= 0.02  # the lower lid does not rise: no squint


def test_disgust_wrinkles_the_nose_and_raises_the_upper_lip(rig, lib, iod):
    assert _emove(rig, lib, "disgust", "nostril_wing.L")[1] >= 0.06 * iod
    assert _emove(rig, lib, "disgust", "upper_lip_centre")[1] >= 0.06 * iod


def test_contempt_is_a_visible_one_sided_smirk_and_the_trace_is_kept(rig, lib, iod):
    right, left = _emove(rig, lib, "contempt", "mouth_corner.R"), _emove(rig, lib, "contempt", "mouth_corner.L")
    assert np.linalg.norm(right) >= 0.06 * iod and np.linalg.norm(left) < 1e-4
    trace = _emove(rig, lib, "contempt_trace", "mouth_corner.R")
    assert 0 < np.linalg.norm(trace) < 0.5 * np.linalg.norm(right)
