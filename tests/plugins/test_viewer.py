"""The viewer: a real glfw window under Xvfb, driven through its Python API.

The test starts its own Xvfb and drives the window in a child process (this file run as a script):
Mesa cannot reliably make a GLX window context current in a process that already made an EGL
context, which the headless tests in this pytest process do. The child saves screenshots and state;
the assertions run here, against headless renders of the same frames.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.gl

HERE = Path(__file__).resolve()


# -- the child: drives the viewer ---------------------------------------------------------------------
def _child(out: Path) -> None:
    import glfw

    from facs_engine.api import render
    from facs_engine_plugins.viewer import Viewer

    state: dict = {}
    with Viewer.open(None, width=256, height=256, panel=False) as v:
        np.save(out / "neutral.npy", v.screenshot("view"))
        v.set_expression("happiness", 1.0)
        np.save(out / "happiness.npy", v.screenshot("view"))
        state["live"] = v.live

    with Viewer.open("smile", width=640, height=400, panel=True, playing=False) as v:
        state["frame_count"] = v.frame_count
        np.save(out / "smile_first.npy", v.screenshot("view"))
        v.step(5)
        state["after_step5"] = v.index
        v.key(glfw.KEY_RIGHT)
        state["after_right"] = v.index
        v.key(glfw.KEY_LEFT)
        v.key(glfw.KEY_LEFT)
        state["after_left2"] = v.index
        v.key(glfw.KEY_END)
        np.save(out / "smile_last.npy", v.screenshot("view"))
        state["last_index"] = v.index
        v.key(glfw.KEY_SPACE)
        state["playing_after_space"] = v.playing
        t0 = time.perf_counter()
        while time.perf_counter() - t0 < 0.5:  # loops past the end while playing
            v.tick()
        state["index_after_play"] = v.index
        v.key(glfw.KEY_SPACE)
        state["playing_after_space2"] = v.playing
        v.key(glfw.KEY_F)
        np.save(out / "four.npy", v.screenshot("view"))
        v.key(glfw.KEY_F)
        v.key(glfw.KEY_W)
        np.save(out / "wire.npy", v.screenshot("view"))
        v.key(glfw.KEY_W)
        v.seek(0)
        np.save(out / "panel_before.npy", v.screenshot("window"))
        v.set_au("AU12", 0.8)
        np.save(out / "panel_after.npy", v.screenshot("window"))
        state["au12_rect"] = list(v.slider("AU12").rect)
        state["live_aus"] = {str(k): val for k, val in v.live_intensities().items()}
        v.screenshot_dir = out
        v.key(glfw.KEY_S)
        # Orbit and zoom through the mouse handlers' camera maths.
        cam0 = v.camera
        v.camera = cam0.orbited(30, 10).zoomed(0.8)
        state["orbit_changed"] = v.screenshot("view").tobytes() != np.load(out / "panel_after.npy").tobytes()

    render(
        "happiness", backend="viewer", out=out / "be", progress=False,
        options={"width": 320, "height": 240, "close_after": 2, "screenshot": str(out / "backend.png")},
    )  # fmt: skip
    (out / "state.json").write_text(json.dumps(state))


# -- the tests ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def driven(xvfb, tmp_path_factory):
    out = tmp_path_factory.mktemp("viewer")
    env = dict(os.environ, DISPLAY=xvfb)
    res = subprocess.run([sys.executable, str(HERE), str(out)], env=env, capture_output=True, text=True, timeout=300)
    if res.returncode != 0:
        pytest.fail(f"viewer child failed ({res.returncode}):\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}")
    return out, json.loads((out / "state.json").read_text())


@pytest.fixture(scope="module")
def shipped():
    from facs_engine.api import load_library, load_rig

    lib = load_library()
    if "smile" not in lib.timelines or "happiness" not in lib.expressions:
        pytest.skip("the shipped library has no smile / happiness yet")
    return lib, load_rig(library=lib)


def _headless(rig, vertices, size=(256, 256), intensities=None) -> np.ndarray:
    from facs_engine_plugins.gl.scene import SceneRenderer
    from facs_engine_plugins.gl.skin_maps import SkinMaps

    maps = SkinMaps.from_rig(rig)  # the viewer shows the rig's colour map and wrinkles too
    r = SceneRenderer(rig.mesh, width=size[0], height=size[1], creases=rig.face.lattice.creases, maps=maps)
    try:
        return r.image(vertices, "front", intensities=intensities or {})
    finally:
        r.release()


def _close(a: np.ndarray, b: np.ndarray) -> None:
    assert a.shape == b.shape
    d = np.abs(a.astype(int) - b.astype(int))
    assert d.mean() < 1.0, d.mean()
    assert (d.max(axis=2) > 40).mean() < 0.005


def test_window_screenshot_matches_the_headless_render(driven, shipped):
    out, state = driven
    lib, rig = shipped
    _close(np.load(out / "neutral.npy"), _headless(rig, rig.rest))
    happy = lib.expression_aus("happiness")
    _close(np.load(out / "happiness.npy"), _headless(rig, rig.pose(happy).vertices, intensities=happy))
    assert state["live"] is True


def test_stepping_and_playing_the_timeline(driven, shipped):
    out, state = driven
    lib, rig = shipped
    n = state["frame_count"]
    assert n > 10
    assert state["after_step5"] == 5
    assert state["after_right"] == 6
    assert state["after_left2"] == 4
    assert state["last_index"] == n - 1
    assert state["playing_after_space"] is True and state["playing_after_space2"] is False
    assert state["index_after_play"] != n - 1  # it looped round and went on
    first, last = np.load(out / "smile_first.npy"), np.load(out / "smile_last.npy")
    assert first.shape == (400, 340, 3)  # the 3-D view beside the 300-pixel panel
    assert np.abs(first.astype(int) - last).max(axis=2).astype(bool).mean() > 0.002  # the face moved


def test_four_view_and_wireframe_change_the_picture(driven):
    out, _ = driven
    base = np.load(out / "smile_last.npy").astype(int)
    for name in ("four", "wire"):
        img = np.load(out / f"{name}.npy").astype(int)
        assert (np.abs(img - base).max(axis=2) > 30).mean() > 0.05, name


def test_au_slider_moves_in_the_panel(driven):
    out, state = driven
    before, after = np.load(out / "panel_before.npy"), np.load(out / "panel_after.npy")
    x, y, w, h = state["au12_rect"]
    assert x < 300 and w > 100  # inside the panel
    row = int(y + h / 2)
    band = slice(int(x + 0.74 * w), int(x + 0.86 * w))  # the ImGui slider's grab sits at 0.8 after, not before
    assert np.abs(after[row, band].astype(int) - before[row, band]).max() > 60
    assert state["live_aus"]["AU12"] == 0.8  # the other AUs keep the frame's values
    # The face changed too (live pose).
    assert np.abs(after[:, 300:].astype(int) - before[:, 300:]).max() > 40
    assert state["orbit_changed"]


def test_screenshot_key_and_viewer_backend_write_pngs(driven):
    from PIL import Image

    def read_png(path):
        with Image.open(path) as im:
            return np.asarray(im)

    out, _ = driven
    shot = read_png(out / "viewer_0000.png")
    assert shot.shape == (400, 640, 3)
    be = read_png(out / "backend.png")
    assert be.shape == (240, 320, 3)
    assert be[:, 300:].std() > 5  # a face in the view, not an empty window


def test_view_command_is_registered():
    res = subprocess.run([sys.executable, "-m", "facs_engine", "view", "--help"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "--screenshot" in res.stdout and "TARGET" in res.stdout.upper()


def test_viewer_without_display_is_a_user_error(monkeypatch):
    from facs_engine.errors import FacsError
    from facs_engine_plugins.viewer import Viewer

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    from facs_engine.api import load_rig

    with pytest.raises(FacsError, match="display"):
        Viewer(rig=load_rig())


if __name__ == "__main__":
    _child(Path(sys.argv[1]))
