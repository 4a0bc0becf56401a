"""The editor window: four views of the face being edited, ImGui tool windows, mouse and keys, and the
scripting API (:class:`Editor`) the tests drive.

Mouse in a view: left click picks a lattice crossing (shift adds, ctrl toggles) or a component (an
eye, the teeth); left drag on a picked point moves the selection with the tool (move, scale about
the mirror plane, or the current row's height), on empty space draws a selection box; right drag
orbits the perspective view and pans the others; middle drag pans; the wheel zooms; a double click
maximises the view or brings back all four; dragging the gap between the views resizes them.
Keys: Ctrl+Z / Ctrl+Y undo / redo, Ctrl+S save, Page Up / Page Down the current row, R select the
row, C the column, M maximise the view under the cursor, Esc clear the selection, Ctrl+Q quit.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Sequence

import numpy as np

from facs_engine.errors import DataError, FacsError

from ..gl.camera import Framing
from ..gl.imgui_layer import ImGuiLayer
from ..gl.window import Window
from . import panels, picking
from .document import FaceDocument
from .layout import Layout, ViewCameras, gl_viewport
from .session import CROWN, EditSession, resolve_target

WINDOW_SIZE = (1400, 860)
BACKGROUND = (0.16, 0.17, 0.19)
#: Seconds between looks at the file on disk (reload on change).
DISK_POLL = 0.5
#: The view-plane axes each orthographic view drags in (the perspective view: the camera's plane).
VIEW_AXES = {"front": (0, 1), "top": (0, 2), "side": (2, 1)}


class Editor:
    """The four-view lattice editor on one face file.

    ``path``: the face file (saved there); ``text``: its starting text when the file does not exist
    yet (None: read it). ``library``: the AUs to preview (default: the shipped library).
    """

    def __init__(
        self,
        path: str | Path,
        text: str | None = None,
        *,
        library=None,
        width: int = WINDOW_SIZE[0],
        height: int = WINDOW_SIZE[1],
        visible: bool = True,
        title: str | None = None,
        wireframe: bool = False,
    ):
        from facs_engine.api import default_plugins, load_library

        self.path = Path(path)
        self.kinds = default_plugins().actuator_kinds()
        self.library = library or load_library()
        self._start_text = text
        self.session: EditSession | None = None
        self.load_error: str | None = None
        self.message = ""
        self.tool = "move"
        self.axes = [True, True, True]
        self.wireframe = wireframe
        self.layout = Layout()
        self.cameras: ViewCameras | None = None
        self.grid_anchor = None
        self.grid_origin = None
        self.renderers: dict = {}
        self._mesh_key = None
        self._shown = -1
        self._overlay_key = None
        self._drawn: dict = {}  # view -> (camera, rect, overlay key) it was last rendered with
        self._composite = None  # (layout, framebuffer, texture) the views are presented into
        self._adj = self._adj_key = None
        self._mouse: dict | None = None
        self._last_click = (0.0, None)
        self._disk_check = 0.0
        self._load()
        self.window = Window(width, height, title or f"facs-engine edit - {self.path.name}", visible=visible)
        self.ctx = self.window.ctx
        self.gui = self.overlay = None
        try:
            from .overlay import LatticeOverlay

            self.gui = ImGuiLayer(self.window)
            self.overlay = LatticeOverlay(self.ctx)
            self._install_callbacks()
        except BaseException:
            self.close()
            raise

    @classmethod
    def open(cls, target: str | None = None, *, library=None, from_face: str | None = None, **kwargs) -> "Editor":
        """An editor on ``target`` (see :func:`.session.resolve_target`)."""
        from facs_engine.api import load_library

        library = library or load_library()
        path, text = resolve_target(target, library, from_face)
        return cls(path, text, library=library, **kwargs)

    # -- loading ----------------------------------------------------------------------------------
    def _load(self) -> None:
        try:
            if self._start_text is not None:
                doc = FaceDocument(self._start_text, self.path)
                doc.saved_depth = -1  # not on disk yet: unsaved
            else:
                doc = FaceDocument.open(self.path)
            self.session = EditSession(doc, self.library, self.kinds)
            self.load_error = None
        except (DataError, FacsError) as exc:
            self.session, self.load_error = None, str(exc)
            self._disk_stamp = _stamp(self.path)
            return
        if self.session.rig is not None and self.cameras is None:
            self.cameras = ViewCameras(Framing(self.session.rig.mesh.rest))

    def reload(self) -> None:
        """Read the file again (its undo history is dropped)."""
        self._start_text = None
        self._load()
        self._shown = -1
        self.message = f"reloaded {self.path.name}" if self.session else ""

    def _watch_disk(self) -> None:
        now = time.monotonic()
        if now - self._disk_check < DISK_POLL:
            return
        self._disk_check = now
        s = self.session
        if s is None:
            if _stamp(self.path) != self._disk_stamp:
                self.reload()
        elif s.doc.changed_on_disk() and s.doc.disk_stamp() is not None:
            if s.doc.modified:
                self.message = f"{self.path.name} changed on disk; File > Reload discards your edits"
                s.doc._disk_stamp = s.doc.disk_stamp()
            else:
                self.reload()

    # -- the scripting API ------------------------------------------------------------------------
    def view_rect(self, view: str) -> tuple[int, int, int, int]:
        """(x, y, w, h) of ``view`` in framebuffer pixels, y from the top (after the last draw)."""
        self._layout_area()
        return self.layout.rects()[view]

    def camera(self, view: str):
        x, y, w, h = self.view_rect(view)
        return self.cameras.camera(view, w / h)

    def project(self, view: str, point) -> tuple[float, float]:
        """View pixel (x, y from the view's top-left) of a design point (row, col), the crown, or xyz."""
        s = self.session
        xyz = s.point(tuple(point)) if len(point) == 2 else np.asarray(point, float)
        x, y, w, h = self.view_rect(view)
        px, _ = picking.project(self.camera(view), xyz[None], w, h)
        return float(px[0, 0]), float(px[0, 1])

    def window_pos(self, view: str, x: float, y: float) -> tuple[float, float]:
        """Window coordinates (screen units, as xdotool and glfw's cursor use) of view pixel (x, y)."""
        rx, ry, _, _ = self.view_rect(view)
        s = self.window.scale
        return (rx + x) / s, (ry + y) / s

    def pick(self, view: str, x: float, y: float):
        """What a click at view pixel (x, y) picks: a design point (row, col) (:data:`CROWN` for the
        pole), ``("component", name)``, ``("fibre", k, "bone" | "skin")`` (an end of the selected
        muscle's fibre ``k``), or None; the point is on the designed half even when the click was on
        its mirror image."""
        hit = self._pick(view, x, y)
        if hit is None:
            return None
        return hit[1] if hit[0] == "point" else (hit[:3] if hit[0] == "fibre" else hit[:2])

    def _pick(self, view: str, x: float, y: float):
        s = self.session
        if s is None or s.rig is None:
            return None
        _, _, w, h = self.view_rect(view)
        cam = self.camera(view)
        topo = s.rig.mesh.skin
        skin = self._skin()
        ends = self._fibre_ends()
        if ends:
            k = picking.nearest(cam, np.array([e[3] for e in ends]), x, y, w, h, layer=np.inf)
            if k is not None:  # the selected muscle's fibre ends come first: they sit among crossings
                return ("fibre",) + ends[k][:3]
        o, d = picking.ray(cam, x, y, w, h)
        best = None
        hidden = np.inf
        for part in s.rig.mesh.parts:
            if part.group == "skin":
                continue
            a, b = part.vertices
            verts = s.rig.rest[a:b].astype(np.float64)
            centre = verts.mean(axis=0)
            radius = float(np.linalg.norm(verts - centre, axis=1).max())
            t = picking.ray_sphere(o, d, centre, radius)
            if t is None:
                continue
            if best is None or t < best[0]:
                best = (t, part.name.split(".")[0], part.name.endswith(".R"))
            if part.attach == "eye":  # a sphere, exactly: the crossings behind it (its socket) are hidden
                hidden = min(hidden, float((o + t * d - cam.eye()) @ -cam.direction()) + 0.05)
        i = picking.nearest(cam, skin, x, y, w, h, hidden_beyond=hidden)
        if i is not None:
            if i == topo.crown:
                return ("point", CROWN, False)
            return ("point", (int(topo.row[i]), int(topo.col[i])), bool(topo.side[i] < 0))
        return None if best is None else ("component", best[1], best[2])

    def _fibre_ends(self) -> list[tuple[int, str, bool, np.ndarray]]:
        """(fibre, "bone" or "skin", mirrored, position) of the selected muscle's fibre ends, both sides."""
        s = self.session
        mu = (s.doc.data.get("muscles") or {}).get(s.muscle) if s.muscle else None
        out = []
        for k, f in enumerate((mu or {}).get("fibres") or []):
            for end in ("bone", "skin"):
                p = np.asarray(f[end], dtype=np.float64)
                out += [(k, end, False, p), (k, end, True, p * [-1.0, 1.0, 1.0])]
        return out

    def select(self, points: Sequence | None = None, *, row: int | None = None, col: int | None = None,
               muscle: str | None = "", component: str | None = "", landmark: str | None = "", add: bool = False) -> None:
        """Select design points, a whole row or column, a muscle, a component or a landmark (None clears it)."""
        s = self._need()
        if points is not None:
            s.select([tuple(p) for p in points], add)
        if row is not None:
            s.select_row(row, add)
        if col is not None:
            s.select_column(col, add)
        if muscle != "":
            s.muscle = muscle
            s.preview = {}
        if component != "":
            s.component = component
        if landmark != "":
            s.landmark = landmark
        s.version += 1

    def set(self, path: str | Sequence, value, label: str | None = None) -> None:
        """Set a value of the face file: ``path`` dotted ("muscles.procerus.radius") or a tuple."""
        s = self._need()
        if isinstance(path, str):
            path = tuple(int(k) if k.lstrip("-").isdigit() else k for k in path.split("."))
        s.set(tuple(path), value, label)
        self._after_edit()

    def set_block(self, muscle: str, rows, cols) -> None:
        self._need().set_block(muscle, rows, cols)
        self._after_edit()

    def step_row(self, n: int = 1) -> None:
        s = self._need()
        s.step_row(n)
        s.version += 1

    def preview(self, intensities: dict) -> None:
        """Pose AUs live on the edited face, e.g. ``{"AU12": 0.8}`` (merged with the current preview)."""
        s = self._need()
        merged = {f"AU{r.number}" if not r.side else str(r): v for r, v in s.preview.items()}
        merged.update(intensities)
        s.set_preview(merged)

    def undo(self) -> bool:
        done = self._need().undo() is not None
        self._after_edit()
        return done

    def redo(self) -> bool:
        done = self._need().redo() is not None
        self._after_edit()
        return done

    def save(self, path: str | Path | None = None) -> Path:
        """Save (atomically, keeping a ``.bak``); returns the path written."""
        out = self._need().save(path)
        self.path = out
        self.message = f"saved {out}"
        return out

    def run_action(self, action) -> None:
        """Run a panel action; a user error shows as the panel's message instead of ending the editor."""
        try:
            action()
        except FacsError as exc:
            self.message = str(exc)
        self._after_edit()

    def save_interactive(self) -> None:
        try:
            self.save()
        except (OSError, FacsError) as exc:
            self.message = f"could not save: {exc}"

    def drag(self, view: str, start: Sequence[float], end: Sequence[float], steps: int = 6, button: int = 0,
             shift: bool = False, ctrl: bool = False, draw: bool = True) -> None:
        """Press at view pixel ``start``, move to ``end`` in ``steps``, release: what a mouse drag does
        (``button`` 0 left, 1 right, 2 middle). Goes through the same handlers as the window's events."""
        rx, ry, _, _ = self.view_rect(view)
        (x0, y0), (x1, y1) = start, end
        self._press(button, rx + x0, ry + y0, shift, ctrl)
        for k in range(1, steps + 1):
            t = k / steps
            self._motion(rx + x0 + (x1 - x0) * t, ry + y0 + (y1 - y0) * t)
            if draw:
                self.draw()
        self._release(button, rx + x1, ry + y1)

    def click(self, view: str, x: float, y: float, shift: bool = False, ctrl: bool = False) -> None:
        self.drag(view, (x, y), (x, y), steps=1, shift=shift, ctrl=ctrl, draw=False)

    def screenshot(self, region: str = "window", path: str | Path | None = None) -> np.ndarray:
        """(H, W, 3) uint8 of the whole window or of one view (by name), top row first; with ``path``
        also a PNG. Draws first."""
        self.draw()
        fw, fh = self.window.framebuffer_size
        if region == "window":
            vp = (0, 0, fw, fh)
        else:
            vp = gl_viewport(self.view_rect(region), fh)
        data = self.ctx.screen.read(viewport=vp, components=3, alignment=1)
        img = np.frombuffer(data, dtype=np.uint8).reshape(vp[3], vp[2], 3)[::-1].copy()
        if path is not None:
            from ..png import write_png

            write_png(path, img)
        self.window.swap()
        return img

    def _need(self) -> EditSession:
        if self.session is None:
            raise FacsError(self.load_error or "no face is loaded")
        return self.session

    def _after_edit(self) -> None:
        s = self.session
        if s is not None and s.rig is not None and self.cameras is None:
            self.cameras = ViewCameras(Framing(s.rig.mesh.rest))

    # -- mouse and keys -----------------------------------------------------------------------------
    def _install_callbacks(self) -> None:
        glfw, h = self.window.glfw, self.window.handle
        glfw.set_key_callback(h, self._on_key)
        glfw.set_char_callback(h, lambda w, c: self.gui.on_char(c))
        glfw.set_mouse_button_callback(h, self._on_button)
        glfw.set_cursor_pos_callback(h, self._on_cursor)
        glfw.set_scroll_callback(h, self._on_scroll)

    def _fb(self, x: float, y: float) -> tuple[float, float]:
        s = self.window.scale
        return x * s, y * s

    def _on_button(self, window, button, action, mods) -> None:
        glfw = self.window.glfw
        x, y = self._fb(*glfw.get_cursor_pos(window))
        pressed = action == glfw.PRESS
        self.gui.on_button(button, pressed)
        if pressed:
            if self.gui.wants_mouse and self._mouse is None:
                return
            self._press(button, x, y, bool(mods & glfw.MOD_SHIFT), bool(mods & glfw.MOD_CONTROL))
        else:
            self._release(button, x, y)

    def _on_cursor(self, window, cx, cy) -> None:
        self.gui.on_cursor(cx, cy)
        self._motion(*self._fb(cx, cy))

    def _on_scroll(self, window, dx, dy) -> None:
        self.gui.on_scroll(dx, dy)
        if self.gui.wants_mouse or self.cameras is None:
            return
        x, y = self._fb(*self.window.glfw.get_cursor_pos(window))
        view = self.layout.view_at(x, y)
        if view:
            self.cameras.zoom(view, float(dy))

    def _on_key(self, window, key, scancode, action, mods) -> None:
        glfw = self.window.glfw
        self.gui.on_key(key, action, mods)
        if action == glfw.RELEASE or self.gui.wants_keyboard:
            return
        self.key(key, mods)

    def key(self, key: int, mods: int = 0) -> None:
        """Handle a glfw key code (as the key callback does)."""
        glfw = self.window.glfw
        ctrl = bool(mods & glfw.MOD_CONTROL)
        s = self.session
        if ctrl and key == glfw.KEY_Q:
            self.window.request_close()
        elif s is None:
            return
        elif ctrl and key == glfw.KEY_Z:
            self.redo() if mods & glfw.MOD_SHIFT else self.undo()
        elif ctrl and key == glfw.KEY_Y:
            self.redo()
        elif ctrl and key == glfw.KEY_S:
            self.save_interactive()
        elif key in (glfw.KEY_PAGE_DOWN, glfw.KEY_RIGHT_BRACKET):
            self.step_row(1)
        elif key in (glfw.KEY_PAGE_UP, glfw.KEY_LEFT_BRACKET):
            self.step_row(-1)
        elif key == glfw.KEY_R:
            self.select(row=s.row)
        elif key == glfw.KEY_C and s.selection and s.selection[-1][0] >= 0:
            self.select(col=s.selection[-1][1])
        elif key == glfw.KEY_ESCAPE:
            self.select(points=[])
        elif key == glfw.KEY_M:
            x, y = self._fb(*glfw.get_cursor_pos(self.window.handle))
            view = self.layout.view_at(x, y) or self.layout.maximised or "front"
            self.layout.toggle_maximised(view)
        elif key == glfw.KEY_HOME and self.cameras is not None:
            self.cameras.reset()

    def _press(self, button: int, x: float, y: float, shift: bool = False, ctrl: bool = False) -> None:
        """A mouse button went down at framebuffer pixel (x, y) (y from the top)."""
        self._layout_area()
        if self.layout.on_splitter(x, y) and button == 0:
            self._mouse = {"kind": "split"}
            return
        view = self.layout.view_at(x, y)
        s = self.session
        if view is None or s is None or s.rig is None or self.cameras is None:
            return
        rx, ry, w, h = self.layout.rects()[view]
        vx, vy = x - rx, y - ry
        now = time.monotonic()
        if button == 0 and now - self._last_click[0] < 0.3 and self._last_click[1] == (view, round(vx), round(vy)):
            self.layout.toggle_maximised(view)  # a double click
            self._last_click = (0.0, None)
            return
        self._last_click = (now, (view, round(vx), round(vy)))
        cam = self.cameras.camera(view, w / h)
        base = {"view": view, "x0": x, "y0": y, "cam": cam, "size": (w, h), "moved": False}
        if button in (1, 2):
            kind = "orbit" if button == 1 and not cam.ortho else "pan"
            self._mouse = {**base, "kind": kind, "start": self.cameras.cameras[view]}
            return
        hit = self._pick(view, vx, vy)
        if self.tool == "scale" and s.selection and not (shift or ctrl):
            # The scale tool scales the selection from a drag anywhere in the view (shift/ctrl: select).
            self._begin_point_drag(base, list(s.selection), s.pivot(), False, "scale")
            return
        if self.tool == "height" and view in ("front", "side"):
            pts = [(s.row, c) for c in range(s.shape[1])]
            self._begin_point_drag(base, pts, s.point(pts[0]), False, "row height")
            return
        if hit is None:
            self._mouse = {**base, "kind": "box", "x1": x, "y1": y, "add": shift or ctrl}
            return
        if hit[0] == "fibre":
            _, k, end, mirrored = hit
            start = np.asarray(s.doc.get(("muscles", s.muscle, "fibres", k, end)), float)
            o, d = picking.ray(cam, vx, vy, w, h)
            s.doc.begin(f"{s.muscle} fibre {k} {end}")
            self._mouse = {**base, "kind": "fibre", "path": ("muscles", s.muscle, "fibres", k, end), "mirrored": mirrored,
                           "start": start, "anchor": picking.plane_point(o, d, start * ([-1, 1, 1] if mirrored else 1), cam.direction())}
            return
        if hit[0] == "component":
            s.component = hit[1]
            s.version += 1
            place = (s.doc.get(("components", hit[1])).get("place") or {})
            start = np.asarray(place.get("translate", [0, 0, 0]), float)
            o, d = picking.ray(cam, vx, vy, w, h)
            part = next(p for p in s.rig.mesh.parts if p.name.split(".")[0] == hit[1] and p.name.endswith(".R") == hit[2])
            centre = s.rig.rest[part.vertices[0] : part.vertices[1]].mean(axis=0)
            s.doc.begin(f"move {hit[1]}")
            self._mouse = {**base, "kind": "component", "name": hit[1], "mirrored": hit[2], "start": start,
                           "anchor": picking.plane_point(o, d, np.asarray(centre, float), cam.direction())}
            return
        _, p, mirrored = hit
        if ctrl:
            sel = [q for q in s.selection if q != p] if p in s.selection else s.selection + [p]
            s.select(sel)
        elif shift:
            s.select([p], add=True)
        elif p not in s.selection:
            s.select([p])
        s.version += 1
        self._begin_point_drag(base, list(s.selection), s.point(p) * ([-1, 1, 1] if mirrored else 1), mirrored, self.tool)

    def _begin_point_drag(self, base: dict, pts, anchor_xyz, mirrored: bool, label: str) -> None:
        s = self.session
        cam, (w, h) = base["cam"], base["size"]
        rx, ry, _, _ = self.layout.rects()[base["view"]]
        o, d = picking.ray(cam, base["x0"] - rx, base["y0"] - ry, w, h)
        anchor = picking.plane_point(o, d, np.asarray(anchor_xyz, float), cam.direction())
        s.begin_drag(f"{label} ({len(pts)} point{'s' if len(pts) != 1 else ''})", pts)
        self._mouse = {**base, "kind": "points", "mirrored": mirrored, "anchor": anchor, "pivot": s.pivot(pts), "tool": label}

    def _motion(self, x: float, y: float) -> None:
        m = self._mouse
        if m is None:
            return
        if m["kind"] == "split":
            self.layout.move_splitter(x, y)
            return
        m["moved"] = m["moved"] or abs(x - m["x0"]) + abs(y - m["y0"]) > 2
        view, (w, h) = m["view"], m["size"]
        if m["kind"] == "pan":
            self.cameras.cameras[view] = m["start"]
            self.cameras.pan(view, x - m["x0"], y - m["y0"], h)
        elif m["kind"] == "orbit":
            self.cameras.cameras[view] = m["start"]
            self.cameras.orbit(view, x - m["x0"], y - m["y0"], (w, h))
        elif m["kind"] == "box":
            m["x1"], m["y1"] = x, y
        elif m["kind"] in ("points", "component", "fibre") and m["moved"]:
            rx, ry, _, _ = self.layout.rects()[view]
            cam = m["cam"]
            o, d = picking.ray(cam, x - rx, y - ry, w, h)
            delta = picking.plane_point(o, d, m["anchor"], cam.direction()) - m["anchor"]
            if m["mirrored"]:
                delta[0] = -delta[0]
            if m["kind"] == "component":
                self.session.set(("components", m["name"], "place", "translate"), m["start"] + delta * self._mask())
                self._after_edit()
            elif m["kind"] == "fibre":  # recompiles this muscle alone
                self.session.set(m["path"], m["start"] + delta * self._mask())
            else:
                self._drag_points(m, delta, x - m["x0"], y - m["y0"])

    def _mask(self) -> np.ndarray:
        return np.array([1.0 if a else 0.0 for a in self.axes])

    def _drag_points(self, m: dict, delta: np.ndarray, dx_px: float, dy_px: float) -> None:
        s = self.session
        tool = m["tool"]
        if tool == "row height":
            dy = delta[1]
            s.drag(lambda p: p + np.array([0.0, dy, 0.0]))
        elif tool == "scale":
            f = float(np.exp((dx_px - dy_px) / 200.0))
            axes = VIEW_AXES.get(m["view"], (0, 1, 2))
            factors = np.ones(3)
            for a in axes:
                factors[a] = f
            factors = np.where(self._mask() > 0, factors, 1.0)
            c = m["pivot"]
            s.drag(lambda p: c + (p - c) * factors)
        else:
            step = delta * self._mask()
            s.drag(lambda p: p + step)

    def _release(self, button: int, x: float, y: float) -> None:
        m, self._mouse = self._mouse, None
        if m is None:
            return
        s = self.session
        if m["kind"] == "box":
            view = m["view"]
            rx, ry, w, h = self.layout.rects()[view]
            box = (m["x0"] - rx, m["y0"] - ry, x - rx, y - ry)
            if abs(box[2] - box[0]) + abs(box[3] - box[1]) < 3:
                if not m["add"]:
                    s.select([])  # a click on nothing clears
            else:
                topo = s.rig.mesh.skin
                idx = picking.in_box(m["cam"], self._skin(), box, w, h)
                pts = {(int(topo.row[i]), int(topo.col[i])) if i != topo.crown else CROWN for i in idx}
                s.select(sorted(pts), add=m["add"])
            s.version += 1
        elif m["kind"] == "points":
            s.end_drag()
        elif m["kind"] in ("component", "fibre"):
            s.doc.commit()
            s.validate()

    def box_rect(self):
        m = self._mouse
        if m is None or m["kind"] != "box":
            return None
        return m["x0"], m["y0"], m["x1"], m["y1"]

    # -- drawing ------------------------------------------------------------------------------------
    def _layout_area(self) -> None:
        fw, fh = self.window.framebuffer_size
        scale = self.window.scale
        top = int(round(getattr(self, "_menu_h", 20.0) * scale))
        left = int(round(panels.PANEL_WIDTH * scale))
        self.layout.area = (left, top, max(fw - left, 32), max(fh - top, 32))

    def _skin(self) -> np.ndarray:
        s = self.session
        v = s.vertices()
        return np.asarray(v[: s.rig.mesh.n_skin], dtype=np.float64)

    def _fit_renderers(self, rects: dict) -> None:
        from ..gl.scene import SceneRenderer

        s = self.session
        mesh = s.rig.mesh
        creases = tuple(s.rig.face.lattice.creases)
        # New renderers only when the topology, materials or crease rows changed (not for moved points).
        key = (mesh.rest.shape, mesh.triangles.shape, creases, tuple((p.name, p.vertices, p.triangles, p.materials) for p in mesh.parts))
        if key != self._mesh_key:
            for r in self.renderers.values():
                r.release()
            self.renderers = {}
            self._mesh_key = key
            self._shown = -1
            self._drawn = {}
        for view, (x, y, w, h) in rects.items():
            r = self.renderers.get(view)
            if r is not None and (r.width, r.height) == (w, h):
                continue
            if r is not None:
                r.release()
            self._drawn.pop(view, None)
            r = SceneRenderer(mesh, width=w, height=h, samples=0, occlusion=0.0, background=BACKGROUND,
                              creases=creases, context=self.window.glc)  # fmt: skip
            r.set_vertices(s.vertices())
            self.renderers[view] = r

    def draw(self) -> None:
        """Draw the views and the tool windows into the back buffer (not shown until swapped)."""
        t0 = time.perf_counter()
        self.window.make_current()
        imgui = self.gui.imgui
        self.gui.new_frame()
        self._menu_h = panels.menu_bar(self, imgui) or 20.0
        ww, wh = self.window.size
        panels.tool_panel(self, imgui, self._menu_h, wh - self._menu_h)
        self._layout_area()
        rects = self.layout.rects()
        if self.session is None or self.session.rig is None:
            panels.load_error(self, imgui, ww, wh)
        else:
            panels.view_labels(self, imgui, rects)
            panels.muscle_window(self, imgui, ww, self._menu_h)
        ctx = self.ctx
        fw, fh = self.window.framebuffer_size
        ctx.screen.use()
        ctx.screen.viewport = (0, 0, fw, fh)
        s = self.session
        if s is not None and s.rig is not None and self.cameras is not None:
            self._fit_renderers(rects)
            t1 = time.perf_counter()
            composite = self._fit_composite((fw, fh), rects)
            self._draw_views(s, rects, fh, composite)
            ctx.copy_framebuffer(ctx.screen, composite)
            s.timings["views"] = time.perf_counter() - t1
        else:
            ctx.clear(*BACKGROUND, 1.0)
        ctx.screen.use()
        self.gui.render(ctx.screen)
        if s is not None:
            s.timings["draw"] = time.perf_counter() - t0

    def _fit_composite(self, size: tuple[int, int], rects: dict):
        """The window-sized image the views are presented into (kept between frames, so a frame
        copies it to the window and re-presents only what changed); cleared when the layout changes."""
        layout = (size, tuple(sorted(rects.items())))
        if self._composite is None or self._composite[0] != layout:
            if self._composite is not None:
                for obj in self._composite[1:]:
                    obj.release()
            tex = self.ctx.texture(size, 4)
            fbo = self.ctx.framebuffer([tex])
            fbo.clear(*BACKGROUND, 1.0)
            self._composite = (layout, fbo, tex)
            self._drawn = {}
        return self._composite[1]

    def _draw_views(self, s: EditSession, rects: dict, fh: int, composite) -> None:
        """Render each view into its renderer's image and present it into ``composite``. A view is
        rendered again only when something it shows changed; when only some vertices moved (a drag),
        only the rectangle they cover (before and after, with their neighbours, whose normals change)
        is rendered and presented."""
        ctx = self.ctx
        verts = s.vertices()
        geometry = s.version != self._shown
        # What the overlay shows besides the geometry: a change there redraws the views whole.
        key = (tuple(s.selection), s.row, s.muscle, s.landmark, s.component, len(s.doc.undo_stack),
               len(s.doc.redo_stack), id(s.rig), self.wireframe)  # fmt: skip
        same_marks = key == self._overlay_key
        if geometry or not same_marks:
            self.overlay.build(s, verts[: s.rig.mesh.n_skin])
            self._overlay_key = key
            self._shown = s.version
        normals = None  # the views share one mesh and its crease rows: their normals are computed once
        for view, rect in rects.items():
            r = self.renderers[view]
            cam = self.cameras.camera(view, rect[2] / rect[3])
            state = (cam, rect, key)
            dirty = None  # None: the whole view
            if self._drawn.get(view) == state:
                moved = np.flatnonzero(np.any(r.vertices != verts, axis=1))
                if not len(moved):
                    dirty = ()  # nothing changed: present the image as it is
                else:
                    dirty = self._dirty_rect(cam, r, verts, moved, rect[2], rect[3])
            if dirty == ():
                continue
            if normals is None:
                normals = r.vertex_normals(verts).copy()
            r.set_vertices(verts, normals)
            vx, vy, vw, vh = gl_viewport(rect, fh)
            for d in [None] if dirty is None else dirty:
                r.fbo_scene.scissor = d  # the scene's clear and draws, and the overlay, stay inside
                r.render(cam, wireframe=self.wireframe)
                self.overlay.draw(r.fbo_scene, cam, (rect[2], rect[3]))
                r.fbo_scene.scissor = None
                composite.scissor = (vx, vy, vw, vh) if d is None else (vx + d[0], vy + d[1], d[2], d[3])
                r.present(composite, origin=(vx, vy))
                composite.scissor = None
            self._drawn[view] = state

    def _dirty_rect(self, cam, r, verts: np.ndarray, moved: np.ndarray, w: int, h: int, pad: int = 10):
        """GL rectangles (x, y, w, h; y from the bottom) of a view covering the ``moved`` vertices and
        their neighbours at their old and new places -- one per half of the face, as a point and its
        mirror image move together --, or None when that is most of the view."""
        near = np.flatnonzero(self._adjacency()[moved].sum(axis=0).A1 > 0)
        out = []
        for half in (r.vertices[near, 0] >= 0, r.vertices[near, 0] < 0):
            idx = near[half]
            if not len(idx):
                continue
            pts = np.concatenate([r.vertices[idx], verts[idx]]).astype(np.float64)
            px, _ = picking.project(cam, pts, w, h)
            x0, y0 = np.floor(px.min(axis=0)) - pad
            x1, y1 = np.ceil(px.max(axis=0)) + pad
            x0, y0, x1, y1 = max(int(x0), 0), max(int(y0), 0), min(int(x1), w), min(int(y1), h)
            if x1 > x0 and y1 > y0:
                out.append((x0, y0, x1, y1))
        if len(out) == 2:
            # One rectangle when it is not much bigger than the two: each costs a pass over the mesh.
            (a0, b0, a1, b1), (c0, d0, c1, d1) = out
            both = (min(a0, c0), min(b0, d0), max(a1, c1), max(b1, d1))
            if _area(both) <= 2 * (_area(out[0]) + _area(out[1])):
                out = [both]
        if sum(_area(r) for r in out) > 0.6 * w * h:
            return None
        return [(x0, h - y1, x1 - x0, y1 - y0) for x0, y0, x1, y1 in out] or [(0, 0, 1, 1)]

    def _adjacency(self):
        """(V, V) sparse: vertices sharing a triangle (and each vertex itself), of the current mesh."""
        mesh = self.session.rig.mesh
        if self._adj_key != self._mesh_key or self._adj is None:
            import scipy.sparse as sp

            t = mesh.triangles
            V = len(mesh.rest)
            rows = np.concatenate([t[:, a] for a in range(3) for _ in range(3)] + [np.arange(V)])
            cols = np.concatenate([t[:, b] for _ in range(3) for b in range(3)] + [np.arange(V)])
            self._adj = sp.csr_matrix((np.ones(len(rows), np.int8), (rows, cols)), shape=(V, V))
            self._adj_key = self._mesh_key
        return self._adj

    def tick(self) -> None:
        """One pass of the loop: look at the file on disk, draw, swap, handle events."""
        self._watch_disk()
        self.draw()
        self.window.swap()
        self.window.poll()

    def run(self, max_frames: int | None = None) -> None:
        """The interactive loop until the window closes (or ``max_frames`` were drawn)."""
        count = 0
        while not self.window.should_close():
            t0 = time.perf_counter()
            self.tick()
            count += 1
            if max_frames is not None and count >= max_frames:
                break
            spare = 1 / 60 - (time.perf_counter() - t0)
            if spare > 0 and self._mouse is None:
                self.window.wait(spare)

    def close(self) -> None:
        if getattr(self, "window", None) is None or self.window.handle is None:
            return
        self.window.make_current()
        for r in self.renderers.values():
            r.release()
        self.renderers = {}
        if self._composite is not None:
            for obj in self._composite[1:]:
                obj.release()
            self._composite = None
        for part in (self.overlay, self.gui):
            if part is not None:
                part.release()
        self.window.close()

    def __enter__(self) -> "Editor":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _area(r) -> int:
    return (r[2] - r[0]) * (r[3] - r[1])


def _stamp(path: Path):
    try:
        st = path.stat()
    except OSError:
        return None
    return st.st_mtime_ns, st.st_size
