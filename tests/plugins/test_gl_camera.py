"""The GL subpackage's pure parts, without GL: cameras and framing, playback, sliders, shader sources,
render settings."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.errors import FacsError
from facs_engine_plugins.gl import shaders
from facs_engine_plugins.gl.camera import FOUR_LAYOUT, VIEWS, Camera, Framing, look_at, preset
from facs_engine_plugins.gl.playback import Playback
from facs_engine_plugins.gl.settings import RenderSettings
from facs_engine_plugins.gl.sliders import Sliders

W, H = 200, 160
# A head-sized box: x -8..8 (x toward the face's left), y -12..11, z -9..10 (toward the front viewer).
LO, HI = np.array([-8.0, -12.0, -9.0]), np.array([8.0, 11.0, 10.0])
CENTRE = (LO + HI) / 2


def _pix(cam: Camera, p) -> np.ndarray:
    return cam.project(np.asarray(p, dtype=float), W, H)[0]


def test_look_at_puts_the_eye_at_the_origin_looking_down_minus_z():
    eye, target = np.array([1.0, 2.0, 30.0]), np.array([1.0, 2.0, 0.0])
    m = look_at(eye, target, np.array([0.0, 1.0, 0.0]))
    assert np.allclose(m[:3, :3] @ m[:3, :3].T, np.eye(3))  # a rotation
    assert np.allclose(m @ np.r_[eye, 1], [0, 0, 0, 1])
    assert np.allclose(m @ np.r_[target, 1], [0, 0, -30, 1])


def test_front_view_shows_the_face_as_its_viewer_sees_it():
    cam = preset("front", LO, HI, W / H)
    c = _pix(cam, CENTRE)
    assert np.allclose(c, [W / 2, H / 2])
    assert _pix(cam, CENTRE + [5, 0, 0])[0] > W / 2  # the face's left is the viewer's right
    assert _pix(cam, CENTRE + [0, 5, 0])[1] < H / 2  # up is up (pixel y grows downward)


def test_top_and_side_views_look_from_above_and_from_the_faces_left():
    top = preset("top", LO, HI, W / H)
    assert _pix(top, CENTRE + [0, 0, 5])[1] > H / 2  # the front of the face at the bottom of the image
    assert _pix(top, CENTRE + [5, 0, 0])[0] > W / 2
    side = preset("side", LO, HI, W / H)
    assert _pix(side, CENTRE + [0, 0, 5])[0] < W / 2  # the nose points left
    assert _pix(side, CENTRE + [0, 5, 0])[1] < H / 2
    assert np.allclose(side.eye()[1:], CENTRE[1:]) and side.eye()[0] > HI[0]


@pytest.mark.parametrize("view", VIEWS)
def test_preset_frames_the_box_with_a_small_margin(view):
    cam = preset(view, LO, HI, W / H)
    corners = np.array([[x, y, z] for x in (LO[0], HI[0]) for y in (LO[1], HI[1]) for z in (LO[2], HI[2])])
    px = cam.project(corners, W, H)
    assert (px >= 0).all() and (px[:, 0] <= W).all() and (px[:, 1] <= H).all()
    # The tight side fills the frame up to the 8 % margin.
    ndc = np.abs(px / [W, H] * 2 - 1)
    assert 0.85 < ndc.max() <= 1 / 1.08 + 1e-9, ndc.max()


def test_preset_rejects_an_unknown_view():
    with pytest.raises(FacsError, match="front"):
        preset("back", LO, HI, 1.0)


def test_projection_maps_the_scene_inside_the_clip_range():
    for view in VIEWS:
        cam = preset(view, LO, HI, 1.0)
        for p in (LO, HI, CENTRE):
            clip = cam.matrix(1.0) @ np.r_[p, 1.0]
            assert -1 < clip[2] / clip[3] < 1, (view, p)


def test_camera_moves():
    cam = preset("front", LO, HI, 1.0)
    assert cam.zoomed(0.5).half_height == pytest.approx(cam.half_height / 2)
    assert cam.orbited(0, 200).pitch == pytest.approx(89.9)  # never over the pole
    assert cam.orbited(370, 0).yaw == pytest.approx(10)
    panned = cam.panned(1.0, 0.0)  # one half-height to the viewer's right
    assert np.allclose(np.asarray(panned.target) - cam.target, [cam.half_height, 0, 0])
    persp = cam.projection_toggled()
    assert not persp.ortho
    # The perspective frame at the target is as tall as the orthographic one was.
    top = np.asarray(cam.target) + [0, cam.half_height, 0]
    assert _pix(cam, top)[1] == pytest.approx(0.0, abs=1e-9)  # the top edge of the image
    assert _pix(persp, top)[1] == pytest.approx(0.0, abs=1e-9)
    assert persp.projection_toggled().ortho


def test_matrices_are_computed_once_and_handed_out_as_copies():
    cam = Camera(target=(0.0, 1.0, 2.0), yaw=30.0, pitch=10.0, distance=50.0, ortho=False)
    fresh = look_at(cam.eye(), np.asarray(cam.target, dtype=np.float64), cam.up())
    first = cam.view()
    np.testing.assert_array_equal(first, fresh)
    first[:] = 0.0  # a caller scribbling on its matrix must not change the camera's
    np.testing.assert_array_equal(cam.view(), fresh)
    np.testing.assert_array_equal(cam.matrix(1.5), cam.projection(1.5) @ fresh)
    assert not np.array_equal(cam.projection(1.5), cam.projection(2.0))  # one memo per aspect
    moved = cam.orbited(10.0, 0.0)  # a new camera: its own matrices
    assert not np.allclose(moved.view(), fresh)
    assert moved == Camera(target=cam.target, yaw=40.0, pitch=10.0, distance=50.0, ortho=False)  # the memo is no field
    assert hash(cam) == hash(Camera(target=(0.0, 1.0, 2.0), yaw=30.0, pitch=10.0, distance=50.0, ortho=False))


def test_four_layout_tiles_the_image():
    framing = Framing(np.array([LO, HI, CENTRE]))
    vps = framing.viewports("four", 201, 161)  # odd sizes: the right/bottom tiles take the extra pixel
    assert [c.ortho for c, _ in vps] == [True, True, True, False]
    cover = np.zeros((161, 201), dtype=int)
    for _, (x, y, w, h) in vps:
        cover[y : y + h, x : x + w] += 1
    assert (cover == 1).all()
    (front, (fx, fy, _, _)), (_, (sx, _, _, _)) = vps[0], vps[1]
    assert [v for v, _, _ in FOUR_LAYOUT][:2] == ["front", "side"] and fx == 0 and fy > 0 and sx > 0  # front top-left
    single = framing.viewports("side", W, H)
    assert len(single) == 1 and single[0][1] == (0, 0, W, H)
    cam = single[0][0]
    assert framing.viewports(cam, W, H) == [(cam, (0, 0, W, H))]


# -- playback and sliders --------------------------------------------------------------------------------
def _frames(n):
    return [(np.zeros((1, 3), np.float32), {"AU12": k / n}) for k in range(n)]


def test_playback_advances_by_wall_time_and_wraps_or_stops():
    p = Playback(_frames(10), fps=10, loop=True, playing=True)
    assert not p.advance(0.0)  # the first call starts the clock
    assert p.advance(0.25) and p.index == 2  # 2.5 frames due: 2 shown, half a frame kept
    assert p.advance(0.35) and p.index == 3
    p.advance(1.05)
    assert p.index == 0  # 10 frames later, round the loop
    p.seek(-1)
    assert p.index == 9
    q = Playback(_frames(10), fps=10, loop=False, playing=True)
    q.advance(0.0)
    q.advance(5.0)
    assert q.index == 9 and not q.playing  # stops on the last frame
    q.seek(-3)
    assert q.index == 0
    assert not Playback(_frames(1), 24, playing=True).playing  # one frame does not play


class _Library:
    expressions = {"smile": None, "empty": None}

    def action_units(self):
        return {6: None, 12: None}

    def expression_aus(self, name):
        from facs_engine.intensity import AURef

        return {AURef(12, ""): 0.8, AURef(6, ""): 0.5} if name == "smile" else {}


def test_sliders_blend_the_live_pose_and_mirror_frames():
    from facs_engine.intensity import AURef

    s = Sliders(_Library())
    assert [sl.key for sl in s] == ["scrub", "AU6", "AU12", "smile"]  # empty expressions get no slider
    s.get("au12").value = 0.6
    s.get("smile").value = 1.0
    live = s.live_intensities()
    assert live == {AURef(12, ""): 1.0, AURef(6, ""): 0.5}  # 0.6 + 0.8, clamped
    s.mirror({"L6": 0.4, "R6": 0.2, "AU12": 0.3})
    assert s.get("AU6").value == pytest.approx(0.3) and s.get("AU12").value == 0.3 and s.get("smile").value == 0
    assert s.get("AU12").letter == "B"
    s.reset()
    assert all(sl.value == 0 for sl in s.of_kind("au"))
    with pytest.raises(FacsError, match="AU99"):
        s.get("AU99")


# -- shader sources and settings ----------------------------------------------------------------------
def test_shader_sources_expand_includes_and_defines(monkeypatch):
    text = shaders.source("gouraud.vert.glsl")
    assert text.startswith("#version 330\n") and "vec3 shade(" in text and "#include" not in text
    resolve = shaders.source("resolve.frag.glsl", SS=3, ENCODE=1)
    assert resolve.splitlines()[:3] == ["#version 330", "#define SS 3", "#define ENCODE 1"]
    fake = {"a.glsl": '#version 330\n#include "b.glsl"\n', "b.glsl": '#include "a.glsl"\n'}
    monkeypatch.setattr(shaders, "_read", fake.__getitem__)
    with pytest.raises(ValueError, match="a.glsl -> b.glsl -> a.glsl"):
        shaders.source("a.glsl")


def test_render_settings_are_one_model_the_back_ends_extend():
    from facs_engine_plugins.headless import HeadlessOptions
    from facs_engine_plugins.viewer import ViewerOptions

    for Options in (HeadlessOptions, ViewerOptions):
        assert set(RenderSettings.model_fields) <= set(Options.model_fields)
    o = HeadlessOptions(width=320, background="#102030", mp4=True)
    rs = o.render_settings()
    assert type(rs) is RenderSettings and rs.width == 320 and rs.background_rgb == (16 / 255, 32 / 255, 48 / 255)
    assert rs.with_(height=100).height == 100 and rs.height == 480
    with pytest.raises(ValueError):
        RenderSettings(background="mauve")
    with pytest.raises(ValueError):
        RenderSettings(gl="egl")  # a back end's option, not a render setting
    assert ViewerOptions().width == 1100 and HeadlessOptions().width == 640
