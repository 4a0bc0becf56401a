"""``facs-engine edit`` in a real window under Xvfb: X events from xdotool, the scripting API, the
saved file, its round trip, and screenshots of the four views against goldens.

As in test_viewer.py, the window runs in a child process (this file run as a script) on the test's
own Xvfb. The child performs the README's workflow -- from the shipped head: move the nose tip, widen
the mouth row, move an eye, change a muscle's block, save -- mostly with real mouse and key events,
and records what it saw; the assertions run here. Goldens are the tiny fixture face's four views
(stable while the shipped face is tuned); rewrite them with FACS_REGENERATE_GOLDENS=1 and look at
tests/plugins/goldens/editor_*.png before committing them.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytestmark = [pytest.mark.gl, pytest.mark.slow]

HERE = Path(__file__).resolve()
GOLDENS = HERE.parent / "goldens"
REGENERATE = bool(os.environ.get("FACS_REGENERATE_GOLDENS"))
VIEWS = ("front", "top", "side", "perspective")
NOSE, MOUTH_ROW, MOUTH_CORNER = (27, 0), 35, (35, 7)


# -- the child: drives the editor ---------------------------------------------------------------------
def _child(out: Path, tiny_file: Path) -> None:
    from facs_engine_plugins.editor.app import Editor

    state: dict = {}
    with Editor.open(str(out / "mine.yaml"), width=1200, height=760) as ed:
        s = ed.session
        glfw = ed.window.glfw
        wid = str(glfw.get_x11_window(ed.window.handle))
        ed.run(3)

        def xdo(*args) -> None:
            subprocess.run(["xdotool", *map(str, args)], check=True)

        def pump(n: int = 3) -> None:
            for _ in range(n):
                ed.tick()

        def at(view: str, point) -> tuple[int, int]:
            return tuple(int(round(v)) for v in ed.window_pos(view, *ed.project(view, point)))

        def mouse_drag(view: str, start: tuple[int, int], dx: int, dy: int, steps: int = 6) -> None:
            xdo("mousemove", "--window", wid, *start)
            pump(2)
            xdo("mousedown", 1)
            pump(1)
            for k in range(1, steps + 1):
                xdo("mousemove", "--window", wid, start[0] + dx * k // steps, start[1] + dy * k // steps)
                pump(1)
            xdo("mouseup", 1)
            pump(2)

        state["nose_before"] = s.point(NOSE).tolist()
        state["pick_nose"] = list(ed.pick("side", *ed.project("side", NOSE)))
        # 1. The nose tip, 0.6 cm forward: in the side view the face looks left (-x of the screen is +z).
        px_per_cm = _px_per_cm(ed, "side")
        mouse_drag("side", at("side", NOSE), -int(round(0.6 * px_per_cm)), 0)
        state["nose_after"] = s.point(NOSE).tolist()
        # A drag re-renders only the rectangle the moved points cover: the same picture as a full redraw.
        partial = ed.screenshot("window")
        ed._drawn.clear()
        state["partial_vs_full"] = int(np.abs(partial.astype(int) - ed.screenshot("window")).max())
        state["selection_after_nose"] = [list(p) for p in s.selection]
        # 2. Widen the mouth row: click a point of it, R selects the row, the scale tool, drag right.
        mouse_drag("front", at("front", MOUTH_CORNER), 0, 0, steps=1)
        xdo("key", "--window", wid, "r")
        pump()
        state["row_selected"] = len(s.selection)
        state["mouth_row_before"] = s.half[MOUTH_ROW, :, 0].tolist()
        ed.tool, ed.axes = "scale", [True, False, False]
        mouse_drag("top", at("top", MOUTH_CORNER), 30, 0)
        state["mouth_row_after"] = s.half[MOUTH_ROW, :, 0].tolist()
        ed.tool, ed.axes = "move", [True, True, True]
        # 3. Move the left eye 0.5 cm up: drag it in the front view.
        eye0 = list(s.doc.get(("components", "eye", "place", "translate")))
        state["eye_before"] = eye0
        eye_px = at("front", tuple(eye0))
        xdo("key", "--window", wid, "Escape")
        pump()
        mouse_drag("front", eye_px, 0, -int(round(0.5 * _px_per_cm(ed, "front"))))
        state["eye_after"] = list(s.doc.get(("components", "eye", "place", "translate")))
        state["component"] = s.component
        # 4. A muscle's block, re-picked by dragging over the (row, col) grid of the tool panel.
        ed.select(muscle="zygomaticus_major")
        pump()
        gx, gy = ed.grid_origin
        from facs_engine_plugins.editor.panels import GRID_CELL as c

        xdo("mousemove", "--window", wid, int(gx + 1 * c + 2), int(gy + 24 * c + 2))
        pump(2)
        xdo("mousedown", 1)
        pump(1)
        for k in range(1, 5):
            xdo("mousemove", "--window", wid, int(gx + (1 + 12 * k / 4) * c + 2), int(gy + (24 + 20 * k / 4) * c + 2))
            pump(1)
        xdo("mouseup", 1)
        pump(2)
        state["block"] = s.doc.get(("muscles", "zygomaticus_major", "block"))
        ed.preview({"AU12": 1.0})
        ed.screenshot("window", out / "muscle.png")
        # Undo / redo with keys: the block comes back, then goes again.
        xdo("key", "--window", wid, "ctrl+z")
        pump()
        state["block_undone"] = s.doc.get(("muscles", "zygomaticus_major", "block"))
        xdo("key", "--window", wid, "ctrl+y")
        pump()
        state["block_redone"] = s.doc.get(("muscles", "zygomaticus_major", "block"))
        state["undo_labels"] = [ch.label for ch in s.doc.undo_stack]
        # 5. Save with Ctrl+S.
        xdo("key", "--window", wid, "ctrl+s")
        pump()
        state["message"] = ed.message
        shutil.copy(out / "mine.yaml", out / "saved.yaml")  # as Ctrl+S wrote it (the reload test edits it)
        state["problems"] = [str(p) for p in s.problems]
        # Maximise a view with a double click, back with another.
        ed.click("perspective", 50, 50)
        ed.click("perspective", 50, 50)
        state["maximised"] = ed.layout.maximised
        ed.click("perspective", 50, 50)
        ed.click("perspective", 50, 50)
        state["maximised_after"] = ed.layout.maximised
        # Reload on change on disk.
        text = (out / "mine.yaml").read_text()
        (out / "mine.yaml").write_text(text.replace("max_stretch: 0.3\n", "max_stretch: 0.25\n", 1))
        import time

        time.sleep(0.6)
        pump(2)
        state["reloaded"] = s is not ed.session and ed.session.doc.get(("muscles", "frontalis_medial", "max_stretch"))
        # A fibre's end, dragged in the front view (the selected muscle's ends are picked first).
        s = ed.session
        ed.select(muscle="zygomaticus_major")
        bone = tuple(s.doc.get(("muscles", "zygomaticus_major", "fibres", 0, "bone")))
        x, y = ed.project("front", bone)
        state["fibre_pick"] = list(ed.pick("front", x, y))
        ed.drag("front", (x, y), (x + 0.5 * _px_per_cm(ed, "front"), y))
        state["fibre_moved"] = [a - b for a, b in zip(s.doc.get(("muscles", "zygomaticus_major", "fibres", 0, "bone")), bone)]

    # A face that cannot be loaded: a message in the window, no crash; it loads once fixed.
    bad = out / "broken.yaml"
    bad.write_text(tiny_file.read_text().replace("radius: 4.0", "radius: -4.0"))
    with Editor.open(str(bad), width=800, height=600) as ed:
        ed.run(2)
        state["load_error"] = ed.load_error or ed.session.error
        ed.screenshot("window", out / "broken.png")
        bad.write_text(tiny_file.read_text())
        import time

        time.sleep(0.6)
        ed.run(2)
        state["fixed"] = ed.session is not None and ed.session.rig is not None and ed.load_error is None

    # Goldens: the four views of the tiny face, each view alone.
    with Editor.open(str(tiny_file), width=900, height=620) as ed:
        ed.select(row=3)
        for view in VIEWS:
            np.save(out / f"view_{view}.npy", ed.screenshot(view))
    (out / "state.json").write_text(json.dumps(state))


def _px_per_cm(ed, view: str) -> float:
    a = np.array(ed.project(view, (0.0, 0.0, 0.0)))
    b = np.array(ed.project(view, (0.0, 1.0, 0.0)))
    return float(np.linalg.norm(a - b))


# -- the tests ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def driven(xvfb, tmp_path_factory):
    if shutil.which("xdotool") is None:
        pytest.fail("xdotool is not installed (apt-get install xdotool; scripts/bootstrap.sh does it as root)")
    from conftest import tiny_face_dict
    from ruamel.yaml import YAML

    out = tmp_path_factory.mktemp("editor")
    face = tiny_face_dict()
    face["components"]["eye"]["place"]["translate"] = [3.0, 2.0, 7.8]
    tiny = out / "tiny.yaml"
    with open(tiny, "w") as fh:
        YAML().dump(face, fh)
    env = dict(os.environ, DISPLAY=xvfb)
    res = subprocess.run([sys.executable, str(HERE), str(out), str(tiny)], env=env, capture_output=True, text=True, timeout=600, cwd=out)
    if res.returncode != 0:
        pytest.fail(f"editor child failed ({res.returncode}):\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}")
    return out, json.loads((out / "state.json").read_text())


def test_mouse_edits_move_the_nose_widen_the_mouth_and_move_the_eye(driven):
    _, st = driven
    assert st["pick_nose"] == list(NOSE)
    before, after = np.array(st["nose_before"]), np.array(st["nose_after"])
    assert after[0] == 0.0  # still on the midline
    assert 0.4 < after[2] - before[2] < 0.8, (before, after)
    assert abs(after[1] - before[1]) < 0.05
    assert st["partial_vs_full"] <= 2
    assert st["row_selected"] == 34
    x0, x1 = np.array(st["mouth_row_before"]), np.array(st["mouth_row_after"])
    ratio = x1[1:-1] / x0[1:-1]
    assert np.all(ratio > 1.05) and np.ptp(ratio) < 1e-3, ratio  # one factor about the mirror plane
    assert np.all(x1[[0, -1]] == 0.0)
    e0, e1 = np.array(st["eye_before"]), np.array(st["eye_after"])
    assert st["component"] == "eye"
    assert 0.4 < e1[1] - e0[1] < 0.6 and abs(e1[0] - e0[0]) < 0.05, (e0, e1)


def test_block_grid_undo_redo_and_save(driven):
    out, st = driven
    assert st["block"] == {"rows": [24, 44], "cols": [1, 13]}
    assert st["block_undone"] == {"rows": [25, 44], "cols": [1, 16]}
    assert st["block_redone"] == st["block"]
    assert len(st["undo_labels"]) == 4, st["undo_labels"]
    assert st["message"].startswith("saved ") and st["problems"] == []
    assert st["maximised"] == "perspective" and st["maximised_after"] is None
    assert st["reloaded"] == 0.25
    assert st["fibre_pick"] == ["fibre", 0, "bone"]
    assert st["fibre_moved"] == pytest.approx([0.5, 0.0, 0.0], abs=0.06)


def test_saved_file_keeps_the_shipped_layout_and_round_trips(driven):
    from facs_engine.library import shipped_library_path
    from facs_engine_plugins.editor.document import FaceDocument

    out, st = driven
    saved = (out / "saved.yaml").read_text()
    shipped = (shipped_library_path() / "faces" / "default.yaml").read_text()
    a, b = shipped.splitlines(), saved.splitlines()
    assert len(a) == len(b)
    changed = [k for k in range(len(a)) if a[k] != b[k]]
    # face name, the nose tip's row, the mouth row, the eye and the block: nothing else moved.
    assert len(changed) == 5, [b[k][:80] for k in changed]
    stripped = [x.strip() for x in b]
    assert "face: mine" in stripped
    # The block's new value, its comment kept (the spacing before it is the emitter's).
    assert any(x.startswith("block: {rows: [24, 44], cols: [1, 13]}") and x.endswith("# rows cheek..mentolabial") for x in stripped)
    assert f"    place: {{translate: {st['eye_after']}}}".replace("'", "") in b
    assert [x for x in a if x.lstrip().startswith("#")] == [x for x in b if x.lstrip().startswith("#")]
    doc = FaceDocument.open(out / "saved.yaml")
    assert doc.dumps() == saved
    assert doc.face().lattice.rows[NOSE[0]][0][2] == pytest.approx(st["nose_after"][2], abs=1e-4)


def test_render_smile_on_the_saved_face(driven):
    out, _ = driven
    res = subprocess.run(
        [sys.executable, "-m", "facs_engine", "render", "smile", "--face", str(out / "mine.yaml"), "--backend", "obj",
         "--out", str(out / "smile_obj"), "--quiet"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert len(list((out / "smile_obj").glob("*.obj"))) > 10


def test_a_face_that_cannot_be_loaded_shows_its_problem(driven):
    from PIL import Image

    out, st = driven
    assert "broken.yaml:" in st["load_error"] and "muscles.cheek_puller.radius" in st["load_error"]
    assert st["fixed"] is True
    with Image.open(out / "broken.png") as im:
        assert np.asarray(im).std() > 5


def _compare(img: np.ndarray, path: Path) -> None:
    from PIL import Image

    if REGENERATE:
        path.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(img).save(path, optimize=True)
        return
    if not path.is_file():
        pytest.fail(f"no golden {path}: run FACS_REGENERATE_GOLDENS=1 pytest {HERE.name}")
    with Image.open(path) as im:
        want = np.asarray(im.convert("RGB"))
    assert want.shape == img.shape
    diff = np.abs(want.astype(int) - img.astype(int))
    # Tolerant: another Mesa build rounds differently and draws 1-pixel lines a pixel aside.
    assert diff.mean() < 2.0, (path.name, diff.mean())
    assert (diff.max(axis=2) > 60).mean() < 0.02, (path.name, (diff.max(axis=2) > 60).mean())


@pytest.mark.parametrize("view", VIEWS)
def test_four_views_match_goldens(driven, view):
    out, _ = driven
    _compare(np.load(out / f"view_{view}.npy"), GOLDENS / f"editor_{view}.png")


def test_views_differ_and_a_muscle_shows_its_block(driven):
    from PIL import Image

    out, _ = driven
    views = [np.load(out / f"view_{v}.npy").astype(int) for v in VIEWS]
    h, w = min(v.shape[0] for v in views), min(v.shape[1] for v in views)
    for k in range(1, 4):
        assert np.abs(views[0][:h, :w] - views[k][:h, :w]).mean() > 3
    with Image.open(out / "muscle.png") as im:
        shot = np.asarray(im).astype(int)
    orange = (shot[..., 0] > 200) & (shot[..., 1] > 90) & (shot[..., 1] < 170) & (shot[..., 2] < 80)
    assert orange.sum() > 200  # the block's lines and the grid's block


def test_edit_command_is_registered():
    res = subprocess.run([sys.executable, "-m", "facs_engine", "edit", "--help"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "--screenshot" in res.stdout and "--frames" in res.stdout and "--from" in res.stdout


if __name__ == "__main__":
    _child(Path(sys.argv[1]), Path(sys.argv[2]))
