"""The ``viewer`` back end and the ``facs-engine view`` command: a real window on the animated face.

A glfw window (the glfw wheel bundles libglfw; under X11 or Xvfb, with Mesa's llvmpipe when there is
no GPU) shows the face with the same renderer as the headless back end (:mod:`.gl_scene`), plus a
small control panel drawn in GL by this module (a 5x7 bitmap font and rectangles, no GUI toolkit):

* the timeline: frame counter, play/pause state, loop flag, a scrub bar;
* a slider per AU of the library (0..1, ticks at the FACS letters A-E), and a slider per expression
  (its weight to blend in). Moving a slider switches from timeline playback to the live pose
  ``clamp(AU sliders + sum of weight * expression AUs, 0, 1)`` posed by the rig.

Mouse: left-drag orbits, right- or middle-drag (or shift + left) pans, the wheel zooms; in the
panel, click or drag a slider. Keys::

    space  play / pause          left / right  step one frame back / forward (pauses)
    home / end  first / last     L  loop on/off                 F  four views on/off
    1 2 3 4  front, top, side, perspective camera              O  orthographic / perspective
    R  reset the camera          W  wireframe overlay           G  Gouraud / Phong shading
    P  panel on/off              Z  zero all sliders (back to the timeline)
    S or F12  screenshot (viewer_NNNN.png in the current folder)      Esc or Q  quit

The :class:`Viewer` class is also a Python API (open, ``set_au``/``set_expression``, ``step``, ``seek``,
``screenshot`` to a numpy array), which the tests use to drive a window under Xvfb.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal, Sequence

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from facs_engine.backend import Backend
from facs_engine.errors import FacsError
from facs_engine.frame import Frame, SequenceInfo
from facs_engine.hookspecs import hookimpl

PANEL_WIDTH = 300
LETTERS = "ABCDE"

# -- a 5x7 bitmap font (upper case; lower case is shown upper case) ---------------------------------------
_FONT_ROWS = {
    "A": ".###.|#...#|#...#|#####|#...#|#...#|#...#", "B": "####.|#...#|#...#|####.|#...#|#...#|####.",
    "C": ".###.|#...#|#....|#....|#....|#...#|.###.", "D": "####.|#...#|#...#|#...#|#...#|#...#|####.",
    "E": "#####|#....|#....|####.|#....|#....|#####", "F": "#####|#....|#....|####.|#....|#....|#....",
    "G": ".###.|#...#|#....|#.###|#...#|#...#|.####", "H": "#...#|#...#|#...#|#####|#...#|#...#|#...#",
    "I": ".###.|..#..|..#..|..#..|..#..|..#..|.###.", "J": "..###|...#.|...#.|...#.|...#.|#..#.|.##..",
    "K": "#...#|#..#.|#.#..|##...|#.#..|#..#.|#...#", "L": "#....|#....|#....|#....|#....|#....|#####",
    "M": "#...#|##.##|#.#.#|#.#.#|#...#|#...#|#...#", "N": "#...#|#...#|##..#|#.#.#|#..##|#...#|#...#",
    "O": ".###.|#...#|#...#|#...#|#...#|#...#|.###.", "P": "####.|#...#|#...#|####.|#....|#....|#....",
    "Q": ".###.|#...#|#...#|#...#|#.#.#|#..#.|.##.#", "R": "####.|#...#|#...#|####.|#.#..|#..#.|#...#",
    "S": ".####|#....|#....|.###.|....#|....#|####.", "T": "#####|..#..|..#..|..#..|..#..|..#..|..#..",
    "U": "#...#|#...#|#...#|#...#|#...#|#...#|.###.", "V": "#...#|#...#|#...#|#...#|#...#|.#.#.|..#..",
    "W": "#...#|#...#|#...#|#.#.#|#.#.#|#.#.#|.#.#.", "X": "#...#|#...#|.#.#.|..#..|.#.#.|#...#|#...#",
    "Y": "#...#|#...#|.#.#.|..#..|..#..|..#..|..#..", "Z": "#####|....#|...#.|..#..|.#...|#....|#####",
    "0": ".###.|#...#|#..##|#.#.#|##..#|#...#|.###.", "1": "..#..|.##..|..#..|..#..|..#..|..#..|.###.",
    "2": ".###.|#...#|....#|...#.|..#..|.#...|#####", "3": "#####|...#.|..#..|...#.|....#|#...#|.###.",
    "4": "...#.|..##.|.#.#.|#..#.|#####|...#.|...#.", "5": "#####|#....|####.|....#|....#|#...#|.###.",
    "6": "..##.|.#...|#....|####.|#...#|#...#|.###.", "7": "#####|....#|...#.|..#..|.#...|.#...|.#...",
    "8": ".###.|#...#|#...#|.###.|#...#|#...#|.###.", "9": ".###.|#...#|#...#|.####|....#|...#.|.##..",
    ".": ".....|.....|.....|.....|.....|.##..|.##..", ":": ".....|.##..|.##..|.....|.##..|.##..|.....",
    "/": ".....|....#|...#.|..#..|.#...|#....|.....", "-": ".....|.....|.....|#####|.....|.....|.....",
    "+": ".....|..#..|..#..|#####|..#..|..#..|.....", "_": ".....|.....|.....|.....|.....|.....|#####",
    "%": "##...|##..#|...#.|..#..|.#...|#..##|...##", "(": "...#.|..#..|.#...|.#...|.#...|..#..|...#.",
    ")": ".#...|..#..|...#.|...#.|...#.|..#..|.#...", "=": ".....|.....|#####|.....|#####|.....|.....",
    "<": "...#.|..#..|.#...|#....|.#...|..#..|...#.", ">": ".#...|..#..|...#.|....#|...#.|..#..|.#...",
    ",": ".....|.....|.....|.....|.##..|..#..|.#...", "?": ".###.|#...#|....#|...#.|..#..|.....|..#..",
    "|": "..#..|..#..|..#..|..#..|..#..|..#..|..#..", "'": "..#..|..#..|.....|.....|.....|.....|.....",
    " ": ".....|.....|.....|.....|.....|.....|.....",
}  # fmt: skip
GLYPHS = "".join(_FONT_ROWS)


def font_atlas() -> np.ndarray:
    """(7, 6 * len(GLYPHS)) uint8 atlas, one 6-pixel cell per glyph (5 columns + 1 blank), 255 = ink."""
    atlas = np.zeros((7, 6 * len(GLYPHS)), dtype=np.uint8)
    for k, ch in enumerate(GLYPHS):
        for r, line in enumerate(_FONT_ROWS[ch].split("|")):
            for c, px in enumerate(line):
                if px == "#":
                    atlas[r, 6 * k + c] = 255
    return atlas


PANEL_VS = """#version 330
uniform vec2 u_size;
in vec2 in_pos;
in vec2 in_uv;
in vec4 in_color;
out vec2 v_uv;
out vec4 v_color;
void main() {
    v_uv = in_uv;
    v_color = in_color;
    gl_Position = vec4(in_pos.x / u_size.x * 2.0 - 1.0, 1.0 - in_pos.y / u_size.y * 2.0, 0.0, 1.0);
}
"""

PANEL_FS = """#version 330
uniform sampler2D u_font;
in vec2 v_uv;
in vec4 v_color;
out vec4 f_color;
void main() {
    float ink = v_uv.x < 0.0 ? 1.0 : texelFetch(u_font, ivec2(v_uv), 0).r;
    f_color = vec4(v_color.rgb, v_color.a * ink);
}
"""

# Colours of the panel, sRGB (the window framebuffer is written as is).
_PANEL_BG = (0.16, 0.17, 0.19, 1.0)
_TEXT = (0.90, 0.91, 0.93, 1.0)
_DIM = (0.55, 0.57, 0.62, 1.0)
_TRACK = (0.30, 0.32, 0.36, 1.0)
_FILL = (0.35, 0.60, 0.90, 1.0)
_FILL_LIVE = (0.95, 0.62, 0.25, 1.0)
_KNOB = (0.95, 0.95, 0.97, 1.0)


class Panel:
    """Immediate-mode 2-D drawing in window pixels (y down): rectangles and text, one draw call."""

    MAX_QUADS = 16384
    SCALE = 2  # font pixels per glyph pixel

    def __init__(self, ctx):
        self.ctx = ctx
        self.prog = ctx.program(vertex_shader=PANEL_VS, fragment_shader=PANEL_FS)
        atlas = font_atlas()
        self.font = ctx.texture((atlas.shape[1], atlas.shape[0]), 1, atlas.tobytes(), alignment=1)
        self.vbo = ctx.buffer(reserve=self.MAX_QUADS * 6 * 8 * 4, dynamic=True)
        self.vao = ctx.vertex_array(self.prog, [(self.vbo, "2f 2f 4f", "in_pos", "in_uv", "in_color")])
        self._quads: list[np.ndarray] = []
        self._n = 0
        self._index = {ch: k for k, ch in enumerate(GLYPHS)}

    def begin(self) -> None:
        self._quads = []
        self._n = 0

    def _add(self, x0, y0, x1, y1, u0, v0, u1, v1, color) -> None:
        if self._n >= self.MAX_QUADS:
            return
        c = tuple(color)
        self._quads.append(np.array([
            [x0, y0, u0, v0, *c], [x1, y0, u1, v0, *c], [x1, y1, u1, v1, *c],
            [x0, y0, u0, v0, *c], [x1, y1, u1, v1, *c], [x0, y1, u0, v1, *c],
        ], dtype=np.float32))  # fmt: skip
        self._n += 1

    def rect(self, x: float, y: float, w: float, h: float, color) -> None:
        self._add(x, y, x + w, y + h, -1, -1, -1, -1, color)

    def text(self, x: float, y: float, s: str, color=_TEXT, scale: int | None = None) -> float:
        """Draw ``s`` with its top-left at (x, y); returns the x after it."""
        k = scale or self.SCALE
        for ch in s.upper():
            g = self._index.get(ch, self._index["?"])
            # texelFetch coordinates: the cell's texels, v from the top row (row 0 of the atlas).
            self._add(x, y, x + 5 * k, y + 7 * k, 6 * g, 0, 6 * g + 5, 7, color)
            x += 6 * k
        return x

    @staticmethod
    def text_width(s: str, scale: int = SCALE) -> int:
        return 6 * scale * len(s)

    def end(self, width: int, height: int) -> None:
        if not self._quads:
            return
        data = np.concatenate(self._quads)
        self.vbo.write(data.tobytes())
        ctx = self.ctx
        ctx.enable(ctx.BLEND)
        ctx.blend_func = ctx.SRC_ALPHA, ctx.ONE_MINUS_SRC_ALPHA
        ctx.disable(ctx.DEPTH_TEST)
        self.font.use(0)
        self.prog["u_font"].value = 0
        self.prog["u_size"].value = (float(width), float(height))
        self.vao.render(ctx.TRIANGLES, vertices=len(data))
        ctx.disable(ctx.BLEND)

    def release(self) -> None:
        for o in (self.vao, self.vbo, self.font, self.prog):
            o.release()


@dataclass
class Slider:
    """A panel slider: its key, label, value 0..1 and its track rectangle in window pixels."""

    key: str
    label: str
    value: float = 0.0
    rect: tuple[float, float, float, float] = (0, 0, 0, 0)
    kind: str = "au"  # "au", "expression" or "scrub"


def _glfw():
    try:
        import glfw
    except ImportError:
        raise FacsError("the viewer needs the Python package glfw: pip install -e '.[render]'") from None
    return glfw


class _GlfwLoader:
    """moderngl's loader protocol over glfw: GL entry points from glfwGetProcAddress (GLX or EGL alike)."""

    def __init__(self, glfw, window):
        self.glfw, self.window = glfw, window

    def load_opengl_function(self, name: str) -> int:
        return self.glfw.get_proc_address(name) or 0

    def load(self, name: str) -> int:
        return self.load_opengl_function(name)

    def __enter__(self):
        self.glfw.make_context_current(self.window)
        return self

    def __exit__(self, *args) -> None:
        pass

    def release(self) -> None:
        pass


class Viewer:
    """A window on a face, playing a list of frames and/or posing AUs live with a rig.

    ``frames``: a sequence of (vertices (V, 3), intensities {"AU12": 0.8, ...}) to play at ``fps``.
    ``rig`` and ``library``: enable the live AU and expression sliders. At least a mesh is needed:
    ``mesh`` or ``rig.mesh``.
    """

    def __init__(
        self,
        *,
        mesh=None,
        frames: Sequence[tuple[np.ndarray, dict[str, float]]] = (),
        fps: float = 24.0,
        rig=None,
        library=None,
        creases: Sequence[int] | None = None,
        title: str = "facs-engine",
        width: int = 1100,
        height: int = 760,
        panel: bool = True,
        camera: str = "front",
        samples: int = 4,
        shading: str = "gouraud",
        loop: bool = True,
        playing: bool = False,
        visible: bool = True,
        screenshot_dir: str | Path = ".",
    ):
        if mesh is None:
            if rig is None:
                raise FacsError("viewer: give a mesh or a rig")
            mesh = rig.mesh
        if creases is None:
            creases = tuple(rig.face.lattice.creases) if rig is not None else ()
        self.mesh = mesh
        self.rig = rig
        self.library = library
        self.frames = [(np.asarray(v, dtype=np.float32), dict(i)) for v, i in frames]
        if not self.frames:
            rest = rig.rest if rig is not None else np.asarray(mesh.rest, dtype=np.float32)
            self.frames = [(rest, {})]
        self.fps = float(fps) or 24.0
        self.title = title
        self.panel_on = panel
        self.loop = loop
        self.playing = playing and len(self.frames) > 1
        self.index = 0
        self.wireframe = False
        self.four = camera == "four"
        self.view_name = "front" if camera == "four" else camera
        self.shading = shading
        self.live = False
        self.screenshot_dir = Path(screenshot_dir)
        self._shots = 0
        self._clock = 0.0
        self._last_time: float | None = None
        self._drag: tuple[str, float, float, Any] | None = None
        self._dirty_pose = True
        self._panel_scroll = 0.0
        self._list_view = (0.0, 0.0, 0.0, 0)

        glfw = _glfw()
        if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            raise FacsError("the viewer needs a display (DISPLAY is not set): run it under X11, or xvfb-run -a facs-engine view ...")
        if not glfw.init():
            raise FacsError("glfw could not initialise (no usable display?); try xvfb-run -a")
        self._glfw = glfw
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        glfw.window_hint(glfw.VISIBLE, bool(visible))
        glfw.window_hint(glfw.SAMPLES, 0)
        self.window = glfw.create_window(int(width), int(height), title, None, None)
        if not self.window:
            glfw.terminate()
            raise FacsError("glfw could not open an OpenGL 3.3 core window")
        glfw.make_context_current(self.window)
        glfw.swap_interval(0)
        from .gl_context import GLContext
        from .gl_scene import SceneRenderer

        import moderngl

        self.glc = GLContext(moderngl.create_context(context=_GlfwLoader(glfw, self.window), require=330), "window")
        self.ctx = self.glc.ctx
        self.panel = Panel(self.ctx)
        self._renderer_args = dict(samples=samples, shading=shading, creases=creases)
        self._SceneRenderer = SceneRenderer
        self.renderer = None
        self._make_renderer()
        self.camera = None
        self.reset_camera()
        self.sliders = self._make_sliders()
        self._install_callbacks()
        self._apply_pose()

    # -- construction helpers ---------------------------------------------------------------------
    @classmethod
    def open(cls, target: str | None = None, *, library=None, face: str | None = None, fps: float | None = None, **kwargs) -> "Viewer":
        """A viewer on ``target`` (timeline, expression, inline AUs or None) of the shipped/default library."""
        from facs_engine.api import default_plugins, load_library, resolve_target
        from facs_engine.rig import Rig
        from facs_engine.scheduler import Scheduler

        plugins = default_plugins()
        library = library or load_library(plugins=plugins)
        rig = Rig(library.face(face), library.action_units(), plugins.actuator_kinds())
        t = resolve_target(target, library, fps)
        frames = [(f.vertices, f.intensities) for f in Scheduler(rig, library).frames(t.states, t.fps)]
        kwargs.setdefault("title", f"facs-engine - {t.name}")
        return cls(frames=frames, fps=t.fps, rig=rig, library=library, **kwargs)

    def _view_rect(self) -> tuple[int, int, int, int]:
        """(x, y, w, h) of the 3-D view in framebuffer pixels, y from the bottom."""
        fw, fh = self._glfw.get_framebuffer_size(self.window)
        px = self._panel_px() if self.panel_on else 0
        return px, 0, max(fw - px, 16), max(fh, 16)

    def _panel_px(self) -> int:
        fw, _ = self._glfw.get_framebuffer_size(self.window)
        ww, _ = self._glfw.get_window_size(self.window)
        return int(round(PANEL_WIDTH * (fw / ww if ww else 1.0)))

    def _make_renderer(self) -> None:
        _, _, w, h = self._view_rect()
        if self.renderer is not None and (self.renderer.width, self.renderer.height) == (w, h):
            return
        old = self.renderer
        verts = old.vertices.copy() if old is not None else None
        if old is not None:
            old.release()
        self.renderer = self._SceneRenderer(self.mesh, width=w, height=h, context=self.glc, **self._renderer_args)
        if verts is not None:
            self.renderer.set_vertices(verts)

    def _make_sliders(self) -> list[Slider]:
        sliders = [Slider("scrub", "FRAME", 0.0, kind="scrub")]
        if self.rig is not None and self.library is not None:
            for n, au in self.library.action_units().items():
                sliders.append(Slider(f"AU{n}", f"AU{n}", 0.0, kind="au"))
            for name in sorted(self.library.expressions):
                if self.library.expression_aus(name):
                    sliders.append(Slider(name, name, 0.0, kind="expression"))
        return sliders

    # -- the Python API --------------------------------------------------------------------------------
    @property
    def frame_count(self) -> int:
        return len(self.frames)

    def slider(self, key: str) -> Slider:
        for s in self.sliders:
            if s.key.upper() == key.upper():
                return s
        raise FacsError(f"viewer: no slider {key!r} (sliders: {', '.join(s.key for s in self.sliders)})")

    def set_au(self, au: str, value: float) -> None:
        """Set an AU slider ("AU12" or "12"), 0..1; switches to the live pose."""
        from facs_engine.intensity import parse_au_ref

        if self.rig is None:
            raise FacsError("viewer: live AUs need a rig (open the viewer with a library)")
        ref, _ = parse_au_ref(au)
        s = self.slider(f"AU{ref.number}")
        s.value = float(np.clip(value, 0.0, 1.0))
        self.scroll_to(s.key)
        self._go_live()

    def set_aus(self, values: dict[str, float]) -> None:
        for k, v in values.items():
            self.set_au(k, v)

    def set_expression(self, name: str, weight: float) -> None:
        """Blend expression ``name`` in with ``weight`` 0..1; switches to the live pose."""
        if self.rig is None:
            raise FacsError("viewer: expressions need a rig (open the viewer with a library)")
        s = self.slider(name)
        if s.kind != "expression":
            raise FacsError(f"viewer: {name!r} is not an expression")
        s.value = float(np.clip(weight, 0.0, 1.0))
        self.scroll_to(s.key)
        self._go_live()

    def reset_sliders(self) -> None:
        for s in self.sliders:
            if s.kind != "scrub":
                s.value = 0.0
        self.live = False
        self._dirty_pose = True

    def live_intensities(self):
        """The live pose's AU intensities {AURef: value}: AU sliders plus weighted expressions, clamped."""
        from facs_engine.intensity import AURef

        out: dict = {}
        for s in self.sliders:
            if s.kind == "au" and s.value > 0:
                ref = AURef(int(s.key[2:]), "")
                out[ref] = out.get(ref, 0.0) + s.value
            elif s.kind == "expression" and s.value > 0:
                for ref, v in self.library.expression_aus(s.key).items():
                    out[ref] = out.get(ref, 0.0) + s.value * v
        return {k: float(np.clip(v, 0.0, 1.0)) for k, v in out.items()}

    def _go_live(self) -> None:
        self.live = True
        self.playing = False
        self._dirty_pose = True

    def play(self) -> None:
        self.live = False
        self.playing = len(self.frames) > 1
        self._last_time = None
        self._dirty_pose = True

    def pause(self) -> None:
        self.playing = False

    def seek(self, index: int) -> None:
        """Show frame ``index`` of the timeline (leaves the live pose)."""
        n = len(self.frames)
        self.index = int(index) % n if self.loop else int(np.clip(index, 0, n - 1))
        self.live = False
        self._dirty_pose = True

    def step(self, n: int = 1, draw: bool = True) -> None:
        """Advance ``n`` frames (negative: back), pause, and draw (and show) the result."""
        self.playing = False
        self.seek(self.index + n)
        if draw:
            self.refresh()

    def set_camera(self, name: str) -> None:
        """"front", "top", "side", "perspective" (framed presets) or "four" (the 2x2 layout)."""
        if name == "four":
            self.four = True
        else:
            self.four = False
            self.view_name = name
            self.camera = self.renderer.camera(name)

    def reset_camera(self) -> None:
        self.camera = self.renderer.camera(self.view_name)

    def _apply_pose(self) -> None:
        if not self._dirty_pose:
            return
        if self.live and self.rig is not None:
            verts = self.rig.pose(self.live_intensities()).vertices
        else:
            verts, intensities = self.frames[self.index]
            for s in self.sliders:  # the sliders mirror the frame's AUs while the timeline plays
                if s.kind == "au":
                    n = s.key[2:]
                    vals = [intensities.get(f"AU{n}"), intensities.get(f"L{n}"), intensities.get(f"R{n}")]
                    both = vals[0] or 0.0
                    s.value = float(both + ((vals[1] or 0.0) + (vals[2] or 0.0)) / 2)
                elif s.kind == "expression":
                    s.value = 0.0
        self.slider("scrub").value = self.index / max(len(self.frames) - 1, 1)
        self.renderer.set_vertices(verts)
        self._dirty_pose = False

    def draw(self) -> None:
        """Render the scene and the panel into the window's back buffer (not shown until swapped)."""
        glfw = self._glfw
        glfw.make_context_current(self.window)
        self._make_renderer()
        self._apply_pose()
        r = self.renderer
        r.render("four" if self.four else self.camera, wireframe=self.wireframe, shading=self.shading)
        ctx = self.ctx
        screen = ctx.screen
        fw, fh = glfw.get_framebuffer_size(self.window)
        screen.use()
        screen.viewport = (0, 0, fw, fh)
        ctx.clear(*_PANEL_BG[:3], 1.0)
        x, y, w, h = self._view_rect()
        r.present(screen, origin=(x, y))
        if self.panel_on:
            screen.viewport = (0, 0, fw, fh)
            self._draw_panel(fw, fh)

    def refresh(self) -> None:
        """Draw, show (swap buffers) and handle pending window events."""
        self.draw()
        self._glfw.swap_buffers(self.window)
        self._glfw.poll_events()

    def screenshot(self, region: Literal["view", "window"] = "view", path: str | Path | None = None) -> np.ndarray:
        """(H, W, 3) uint8 of what the window shows (the 3-D view, or the whole window), top row first.

        Draws first, then reads the back buffer before it is swapped. With ``path`` also writes a PNG.
        """
        self.draw()
        if region == "view":
            x, y, w, h = self._view_rect()
        else:
            x, y = 0, 0
            w, h = self._glfw.get_framebuffer_size(self.window)
        data = self.ctx.screen.read(viewport=(x, y, w, h), components=3, alignment=1)
        img = np.frombuffer(data, dtype=np.uint8).reshape(h, w, 3)[::-1].copy()
        if path is not None:
            from .png import write_png

            write_png(path, img)
        self._glfw.swap_buffers(self.window)
        return img

    def should_close(self) -> bool:
        return bool(self._glfw.window_should_close(self.window))

    def tick(self) -> None:
        """One pass of the main loop: advance the clock when playing, draw, swap, poll events."""
        now = time.perf_counter()
        if self.playing:
            if self._last_time is not None:
                self._clock += now - self._last_time
            step = int(self._clock * self.fps)
            if step:
                self._clock -= step / self.fps
                nxt = self.index + step
                if nxt >= len(self.frames) and not self.loop:
                    nxt = len(self.frames) - 1
                    self.playing = False
                self.seek(nxt)
        self._last_time = now
        self.refresh()

    def run(self, max_frames: int | None = None) -> None:
        """The interactive loop, until the window is closed (or ``max_frames`` passes)."""
        count = 0
        while not self.should_close():
            t0 = time.perf_counter()
            self.tick()
            count += 1
            if max_frames is not None and count >= max_frames:
                break
            spare = 1 / 60 - (time.perf_counter() - t0)
            if spare > 0 and not self.playing and self._drag is None:
                self._glfw.wait_events_timeout(spare)

    def close(self) -> None:
        if getattr(self, "window", None) is None:
            return
        glfw = self._glfw
        glfw.make_context_current(self.window)
        self.panel.release()
        self.renderer.release()
        self.ctx.release()
        glfw.destroy_window(self.window)
        self.window = None
        glfw.terminate()

    def __enter__(self) -> "Viewer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- panel ----------------------------------------------------------------------------------------
    def _draw_panel(self, fw: int, fh: int) -> None:
        """Header (title, state, scrub bar), a scrolling list of one-line sliders, key help at the bottom."""
        glfw = self._glfw
        ww, _ = glfw.get_window_size(self.window)
        s = fw / ww if ww else 1.0  # window -> framebuffer pixels
        p = self.panel
        p.begin()
        k = max(1, int(round(Panel.SCALE * s)))
        lh = 9 * k  # text line height
        pad = 10 * s
        width = PANEL_WIDTH * s
        th = 6 * s  # track height
        p.rect(0, 0, width, fh, _PANEL_BG)
        for sl in self.sliders:
            sl.rect = (0, 0, 0, 0)
        y = pad
        p.text(pad, y, self.title.replace("facs-engine - ", "")[:22], _TEXT, k)
        y += lh + 2 * s
        state = "LIVE" if self.live else ("PLAY" if self.playing else "PAUSE")
        p.text(pad, y, f"{state}  {self.index + 1}/{len(self.frames)}  {'LOOP' if self.loop else ''}", _DIM, k)
        y += lh + 2 * s
        self._draw_track(self.slider("scrub"), pad, y, width - 2 * pad, th, s)
        y += th + 10 * s

        small = max(1, k // 2 + (1 if k > 2 else 0))
        help_lines = ["SPACE PLAY  </> STEP  L LOOP", "1-4 VIEW  F FOUR  W WIRE", "S SHOT  Z ZERO  P PANEL  Q QUIT"]
        help_top = fh - pad - (7 * small + 4 * s) * len(help_lines)
        # The list: section headings and one row per slider (label left, track right), scrolled.
        rows: list[tuple[str, Slider | None]] = []
        for kind, heading in (("au", "ACTION UNITS (WHEEL SCROLLS)"), ("expression", "EXPRESSIONS")):
            items = [sl for sl in self.sliders if sl.kind == kind]
            if items:
                rows.append((heading, None))
                rows += [("", sl) for sl in items]
        row_h = lh + 5 * s
        top, bottom = y, help_top - 4 * s
        self._list_view = (top, bottom, row_h, len(rows))
        max_scroll = max(0.0, len(rows) * row_h - (bottom - top))
        self._panel_scroll = float(np.clip(self._panel_scroll, 0.0, max_scroll))
        label_w = Panel.text_width("AU00 0.00 E", k) + 8 * s
        for n, (heading, sl) in enumerate(rows):
            ry = top + n * row_h - self._panel_scroll
            if ry < top - 0.5 or ry + row_h > bottom + 0.5:
                continue
            if sl is None:
                p.text(pad, ry + 2 * s, heading, _DIM, small if len(heading) > 20 else k)
                continue
            if sl.kind == "au":
                letter = LETTERS[min(int(round(sl.value * 5)) - 1, 4)] if sl.value >= 0.1 else "-"
                label = f"{sl.label:<4s} {sl.value:4.2f} {letter}"
            else:
                label = f"{sl.label[:9].upper():<9s}"
            p.text(pad, ry, label, _TEXT, k)
            self._draw_track(sl, pad + label_w, ry + (lh - th) / 2 - s, width - 2 * pad - label_w, th, s)
        if max_scroll > 0:  # a scroll bar
            frac = (bottom - top) / (len(rows) * row_h)
            bar_h = max(12 * s, (bottom - top) * frac)
            bar_y = top + (bottom - top - bar_h) * (self._panel_scroll / max_scroll)
            p.rect(width - 4 * s, bar_y, 3 * s, bar_h, _TRACK)
        hy = help_top
        for line in help_lines:
            p.text(pad, hy, line, _DIM, small)
            hy += 7 * small + 4 * s
        p.end(fw, fh)

    def _draw_track(self, sl: Slider, x: float, y: float, w: float, th: float, s: float) -> None:
        p = self.panel
        sl.rect = (x, y, w, th)
        p.rect(x, y, w, th, _TRACK)
        fill = _FILL_LIVE if (self.live and sl.kind != "scrub") else _FILL
        p.rect(x, y, w * sl.value, th, fill)
        if sl.kind == "au":
            for t in range(1, 6):  # ticks at the FACS letters A..E (0.2 .. 1.0)
                p.rect(x + w * t / 5 - s, y + th, 2 * s, 3 * s, _DIM)
        p.rect(x + w * sl.value - 2 * s, y - 3 * s, 4 * s, th + 6 * s, _KNOB)

    def scroll_to(self, key: str) -> None:
        """Scroll the panel's list so the slider ``key`` is in view (the next draw shows it)."""
        top, bottom, row_h, n_rows = getattr(self, "_list_view", (0, 0, 0, 0))
        if not row_h:
            return
        rows = []
        for kind in ("au", "expression"):
            items = [sl.key for sl in self.sliders if sl.kind == kind]
            if items:
                rows += [None] + items
        if key not in rows:
            return
        y = rows.index(key) * row_h
        if y < self._panel_scroll:
            self._panel_scroll = y
        elif y + row_h > self._panel_scroll + (bottom - top):
            self._panel_scroll = y + row_h - (bottom - top)

    def _slider_at(self, x: float, y: float) -> Slider | None:
        for sl in self.sliders:
            rx, ry, rw, rh = sl.rect
            if rw and rx - 6 <= x <= rx + rw + 6 and ry - 8 <= y <= ry + rh + 8:
                return sl
        return None

    def _set_slider_from_x(self, sl: Slider, x: float) -> None:
        rx, _, rw, _ = sl.rect
        v = float(np.clip((x - rx) / rw, 0.0, 1.0))
        if sl.kind == "scrub":
            self.seek(int(round(v * (len(self.frames) - 1))))
            self.playing = False
        else:
            sl.value = v
            self._go_live()

    # -- input ----------------------------------------------------------------------------------------
    def _install_callbacks(self) -> None:
        glfw = self._glfw
        glfw.set_key_callback(self.window, self._on_key)
        glfw.set_mouse_button_callback(self.window, self._on_button)
        glfw.set_cursor_pos_callback(self.window, self._on_cursor)
        glfw.set_scroll_callback(self.window, self._on_scroll)

    def _fb_pos(self, x: float, y: float) -> tuple[float, float]:
        fw, _ = self._glfw.get_framebuffer_size(self.window)
        ww, _ = self._glfw.get_window_size(self.window)
        s = fw / ww if ww else 1.0
        return x * s, y * s

    def _on_key(self, window, key, scancode, action, mods) -> None:
        glfw = self._glfw
        if action not in (glfw.PRESS, glfw.REPEAT):
            return
        self.key(key, mods)

    def key(self, key: int, mods: int = 0) -> None:
        """Handle a glfw key code (the key callback; also for tests)."""
        glfw = self._glfw
        if key in (glfw.KEY_ESCAPE, glfw.KEY_Q):
            glfw.set_window_should_close(self.window, True)
        elif key == glfw.KEY_SPACE:
            self.pause() if self.playing else self.play()
        elif key == glfw.KEY_RIGHT:
            self.step(1, draw=False)
        elif key == glfw.KEY_LEFT:
            self.step(-1, draw=False)
        elif key == glfw.KEY_HOME:
            self.seek(0)
        elif key == glfw.KEY_END:
            self.seek(len(self.frames) - 1)
        elif key == glfw.KEY_L:
            self.loop = not self.loop
        elif key == glfw.KEY_F:
            self.four = not self.four
        elif key == glfw.KEY_W:
            self.wireframe = not self.wireframe
        elif key == glfw.KEY_G:
            self.shading = "phong" if self.shading == "gouraud" else "gouraud"
        elif key == glfw.KEY_P:
            self.panel_on = not self.panel_on
        elif key == glfw.KEY_Z:
            self.reset_sliders()
        elif key == glfw.KEY_R:
            self.reset_camera()
        elif key == glfw.KEY_O:
            self.camera = replace(self.camera, ortho=not self.camera.ortho)
            if not self.camera.ortho:
                d = self.camera.half_height / math.tan(math.radians(self.camera.fov) / 2)
                self.camera = replace(self.camera, distance=d)
        elif key in (glfw.KEY_1, glfw.KEY_2, glfw.KEY_3, glfw.KEY_4):
            self.set_camera(("front", "top", "side", "perspective")[key - glfw.KEY_1])
        elif key in (glfw.KEY_S, glfw.KEY_F12):
            self.save_screenshot()

    def save_screenshot(self) -> Path:
        """Write the whole window to viewer_NNNN.png in ``screenshot_dir``; returns the path."""
        self.screenshot_dir.mkdir(parents=True, exist_ok=True)
        while True:
            path = self.screenshot_dir / f"viewer_{self._shots:04d}.png"
            self._shots += 1
            if not path.exists():
                break
        self.screenshot("window", path=path)
        print(f"screenshot {path}")
        return path

    def _on_button(self, window, button, action, mods) -> None:
        glfw = self._glfw
        x, y = self._fb_pos(*glfw.get_cursor_pos(window))
        if action == glfw.RELEASE:
            self._drag = None
            return
        if self.panel_on and x < self._panel_px():
            sl = self._slider_at(x, y)
            if sl is not None and button == glfw.MOUSE_BUTTON_LEFT:
                self._drag = ("slider", x, y, sl)
                self._set_slider_from_x(sl, x)
            return
        if button == glfw.MOUSE_BUTTON_LEFT and not (mods & glfw.MOD_SHIFT):
            self._drag = ("orbit", x, y, self.camera)
        else:
            self._drag = ("pan", x, y, self.camera)
        self.four = False

    def _on_cursor(self, window, cx, cy) -> None:
        if self._drag is None:
            return
        x, y = self._fb_pos(cx, cy)
        kind, x0, y0, start = self._drag
        if kind == "slider":
            self._set_slider_from_x(start, x)
            return
        _, _, w, h = self._view_rect()
        if kind == "orbit":
            self.camera = start.orbited(-(x - x0) * 180.0 / w, (y - y0) * 180.0 / h)
        else:
            self.camera = start.panned(-(x - x0) * 2.0 / h, (y - y0) * 2.0 / h)

    def _on_scroll(self, window, dx, dy) -> None:
        x, _ = self._fb_pos(*self._glfw.get_cursor_pos(window))
        if self.panel_on and x < self._panel_px():
            self._panel_scroll -= float(dy) * self._list_view[2] * 2
            return
        self.camera = self.camera.zoomed(0.9 ** float(dy))
        self.four = False


# -- the back end -------------------------------------------------------------------------------------
class ViewerOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")

    width: int = Field(1100, ge=200, le=8192, description="window width")
    height: int = Field(760, ge=200, le=8192, description="window height")
    camera: Literal["front", "top", "side", "perspective", "four"] = "front"
    shading: Literal["gouraud", "phong"] = "gouraud"
    samples: int = Field(4, ge=0, le=16, description="MSAA samples")
    panel: bool = Field(True, description="show the AU panel")
    loop: bool = Field(True, description="loop the timeline")
    play: bool = Field(True, description="start playing")
    close_after: int = Field(0, ge=0, description="close by itself after this many drawn frames (0: when the window is closed)")
    screenshot: str = Field("", description="write the window to this PNG when closing")


class ViewerBackend(Backend):
    """Collects the frames, then opens a window playing them (with live AU sliders when the face's rig loads)."""

    name = "viewer"
    description = "interactive window (glfw): play/scrub/step the frames, orbit/zoom, four views, live AU sliders"
    Options = ViewerOptions

    def start(self, info: SequenceInfo) -> None:
        _glfw()
        if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            raise FacsError("backend viewer needs a display (DISPLAY is not set): try xvfb-run -a, or --backend headless")
        self.info = info
        self.frames: list[tuple[np.ndarray, dict[str, float]]] = []

    def frame(self, frame: Frame) -> None:
        self.frames.append((np.array(frame.vertices, dtype=np.float32), dict(frame.intensities)))

    def finish(self, error: BaseException | None) -> None:
        if error is not None or not hasattr(self, "info"):
            return
        # Live sliders pose the very rig and library that made the frames (a user's own face included).
        rig, library = self.info.rig, self.info.library
        o = self.options
        v = Viewer(
            mesh=self.info.mesh, frames=self.frames, fps=self.info.fps, rig=rig, library=library,
            creases=self.info.creases, title=f"facs-engine - {self.info.name}",
            width=o.width, height=o.height, panel=o.panel, camera=o.camera, samples=o.samples,
            shading=o.shading, loop=o.loop, playing=o.play,
        )  # fmt: skip
        try:
            v.run(max_frames=o.close_after or None)
            if o.screenshot:
                v.screenshot("window", path=o.screenshot)
        finally:
            v.close()


@hookimpl
def register_backends(register):
    register(ViewerBackend)


# -- the `view` command ---------------------------------------------------------------------------------
def _view_command(args) -> int:
    from facs_engine.library import load_library
    from facs_engine.targets import data_files, resolve_face

    # Files named as target or face join the library, as for `render`; Viewer.open resolves the target.
    lib = load_library([*args.library, *data_files(args.target, args.face)])
    face = resolve_face(args.face, lib).face  # Viewer.open takes a face name
    v = Viewer.open(
        args.target, library=lib, face=face, fps=args.fps, width=args.width, height=args.height,
        panel=not args.no_panel, camera=args.camera, playing=not args.paused, shading=args.shading,
        screenshot_dir=args.screenshot_dir,
    )  # fmt: skip
    try:
        v.run(max_frames=args.frames)
        if args.screenshot:
            v.screenshot("window", path=args.screenshot)
            print(args.screenshot)
    finally:
        v.close()
    return 0


@hookimpl
def register_commands(subparsers):
    p = subparsers.add_parser(
        "view",
        help="open a window on a timeline, an expression or inline AUs (live AU sliders, four views)",
        description="Interactive viewer. Keys: space play/pause, left/right step, 1-4 views, F four views, "
        "W wireframe, S screenshot, Z zero sliders, P panel, Q quit. Mouse: drag to orbit, right-drag to pan, wheel to zoom.",
    )
    p.add_argument("target", nargs="?", help="timeline or expression name, a .yaml file, or AUs like 'AU6+AU12C' (default: neutral)")
    p.add_argument("--face", help="face name (default: the default face)")
    p.add_argument("--library", action="append", default=[], metavar="PATH", help="extra data files or folders")
    p.add_argument("--fps", type=float, help="frames per second (default: the timeline's)")
    p.add_argument("--width", type=int, default=1100)
    p.add_argument("--height", type=int, default=760)
    p.add_argument("--camera", choices=["front", "top", "side", "perspective", "four"], default="front")
    p.add_argument("--shading", choices=["gouraud", "phong"], default="gouraud")
    p.add_argument("--no-panel", action="store_true", help="hide the AU panel")
    p.add_argument("--paused", action="store_true", help="start paused")
    p.add_argument("--frames", type=int, metavar="N", help="close by itself after N drawn frames (scripting)")
    p.add_argument("--screenshot", metavar="PNG", help="write the window to PNG before closing")
    p.add_argument("--screenshot-dir", default=".", help="folder of the S-key screenshots (default: .)")
    p.set_defaults(run=_view_command)
