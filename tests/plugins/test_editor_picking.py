"""The editor's picking and layout: pure numpy, no GL."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine_plugins.editor.layout import Layout, ViewCameras, gl_viewport
from facs_engine_plugins.editor.picking import in_box, nearest, plane_point, project, ray, ray_sphere
from facs_engine_plugins.gl.camera import Camera, Framing

FRONT = Camera((0.0, 0.0, 0.0), 0.0, 0.0, 50.0, True, 10.0)  # 20 cm tall frame
PERSP = Camera((0.0, 0.0, 0.0), 30.0, 10.0, 40.0, False, fov=30.0, radius=10.0)


def test_ray_through_a_projected_point_passes_through_it():
    p = np.array([[2.0, -3.0, 1.5]])
    for cam in (FRONT, PERSP):
        (x, y) = project(cam, p, 400, 300)[0][0]
        o, d = ray(cam, x, y, 400, 300)
        closest = o + ((p[0] - o) @ d) * d
        assert np.linalg.norm(closest - p[0]) < 1e-6


def test_front_view_pixels():
    (x, y) = project(FRONT, np.array([[0.0, 0.0, 0.0]]), 200, 200)[0][0]
    assert (x, y) == pytest.approx((100.0, 100.0))
    (x, y) = project(FRONT, np.array([[5.0, 5.0, 0.0]]), 200, 200)[0][0]
    assert (x, y) == pytest.approx((150.0, 50.0))  # +x right, +y up (pixels: y down)


def test_nearest_prefers_the_surface_seen_then_the_nearest_on_screen():
    pts = np.array([[0.0, 0.0, 5.0], [0.3, 0.0, 4.9], [0.0, 0.0, -5.0], [3.0, 3.0, 5.0]])
    # A click right on the back point's pixel still picks a front point (the back one is hidden).
    (x, y) = project(FRONT, pts[2:3], 200, 200)[0][0]
    assert nearest(FRONT, pts, x, y, 200, 200) == 0
    (x, y) = project(FRONT, pts[1:2], 200, 200)[0][0]
    assert nearest(FRONT, pts, x, y, 200, 200) == 1
    assert nearest(FRONT, pts, 0, 0, 200, 200) is None  # nothing within the radius
    assert nearest(FRONT, pts, x, y, 200, 200, hidden_beyond=40.0) is None  # both behind an eye at 40 cm


def test_box_selects_what_is_drawn_inside():
    pts = np.array([[0.0, 0.0, 0.0], [5.0, 5.0, 0.0], [-5.0, -5.0, 0.0]])
    assert in_box(FRONT, pts, (90, 110, 160, 40), 200, 200).tolist() == [0, 1]


def test_ray_sphere_and_plane():
    o, d = np.array([0.0, 0.0, 10.0]), np.array([0.0, 0.0, -1.0])
    assert ray_sphere(o, d, np.zeros(3), 2.0) == pytest.approx(8.0)
    assert ray_sphere(o, d, np.array([5.0, 0, 0]), 2.0) is None
    hit = plane_point(o, d, np.array([0.0, 0.0, 3.0]), np.array([0.0, 0.0, 1.0]))
    assert hit == pytest.approx([0.0, 0.0, 3.0])


def test_layout_four_views_splitter_and_maximise():
    lay = Layout(area=(100, 20, 800, 600))
    rects = lay.rects()
    assert set(rects) == {"front", "side", "top", "perspective"}
    fx, fy, fw, fh = rects["front"]
    assert (fx, fy) == (100, 20) and rects["side"][0] > fx + fw and rects["top"][1] > fy + fh
    assert lay.view_at(150, 50) == "front" and lay.view_at(850, 600) == "perspective"
    assert lay.on_splitter(500, 200) and not lay.on_splitter(200, 100)
    lay.move_splitter(300, 500)
    assert lay.rects()["front"][2] < fw
    lay.move_splitter(0, 0)
    assert lay.split == (0.15, 0.15)
    lay.toggle_maximised("top")
    assert lay.rects() == {"top": (100, 20, 800, 600)}
    lay.toggle_maximised("top")
    assert len(lay.rects()) == 4
    assert gl_viewport((100, 20, 800, 600), 700) == (100, 80, 800, 600)


def test_cameras_pan_zoom_orbit_only_the_perspective():
    rest = np.random.default_rng(0).normal(size=(200, 3)) * [6, 10, 7]
    cams = ViewCameras(Framing(rest))
    front = cams.cameras["front"]
    cams.orbit("front", 50, 0, (300, 300))
    assert cams.cameras["front"] == front  # the paper's views keep their direction
    cams.orbit("perspective", 50, 0, (300, 300))
    assert cams.cameras["perspective"].yaw != 35.0
    cams.zoom("front", 2)
    assert cams.cameras["front"].half_height == pytest.approx(front.half_height * 0.81)
    cams.pan("front", 10, 0, 300)
    assert cams.cameras["front"].target[0] < front.target[0]  # dragging right moves the picture right
    cams.reset()
    assert cams.cameras["front"] == front
