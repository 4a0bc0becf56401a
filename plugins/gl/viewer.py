"""The viewer window: a face played from frames and/or posed live from AU sliders.

:class:`Viewer` composes a :class:`.window.Window`, the shared :class:`.scene.SceneRenderer` (resized
with the window), :class:`.playback.Playback`, the :class:`.sliders.Sliders` and their
:class:`.panel.SliderPanel` (Dear ImGui), and :class:`.input.Input`. It is also a Python API (open, ``set_au`` /
``set_expression``, ``step``, ``seek``, ``key``, ``screenshot`` to a numpy array), which the tests use
to drive a window under Xvfb.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Literal, Sequence

import numpy as np

from facs_engine.errors import FacsError

from .input import Input
from .panel import PANEL_BG, PANEL_WIDTH, SliderPanel
from .playback import PlayFrame, Playback
from .settings import RenderSettings
from .sliders import Slider, Sliders
from .window import Window

#: The window size when neither ``settings`` nor keywords give one.
WINDOW_SIZE = (1100, 760)


class Viewer:
    """A window on a face, playing a list of frames and/or posing AUs live with a rig.

    ``frames``: a sequence of (vertices (V, 3), intensities {"AU12": 0.8, ...}) to play at ``fps``.
    ``rig`` and ``library``: enable the live AU and expression sliders. At least a mesh is needed:
    ``mesh`` or ``rig.mesh``. ``settings`` (a :class:`RenderSettings`; ``width`` x ``height`` is the
    window) and any of its fields as keywords (which win) set the look and the initial camera.
    """

    def __init__(
        self,
        *,
        mesh=None,
        frames: Sequence[PlayFrame] = (),
        fps: float = 24.0,
        rig=None,
        library=None,
        creases: Sequence[int] | None = None,
        title: str = "facs-engine",
        settings: RenderSettings | None = None,
        panel: bool = True,
        loop: bool = True,
        playing: bool = False,
        visible: bool = True,
        screenshot_dir: str | Path = ".",
        **render,
    ):
        if mesh is None:
            if rig is None:
                raise FacsError("viewer: give a mesh or a rig")
            mesh = rig.mesh
        if creases is None:
            creases = tuple(rig.face.lattice.creases) if rig is not None else ()
        base = settings.model_dump() if settings is not None else dict(zip(("width", "height"), WINDOW_SIZE))
        self.settings = RenderSettings.model_validate({**base, **render})
        self.mesh = mesh
        self.rig = rig
        self.library = library
        self.creases = tuple(creases)
        played = [(np.asarray(v, dtype=np.float32), dict(i)) for v, i in frames]
        if not played:
            played = [(rig.rest if rig is not None else np.asarray(mesh.rest, dtype=np.float32), {})]
        self.playback = Playback(played, fps, loop=loop, playing=playing)
        self.title = title
        self.panel_on = panel
        self.wireframe = self.settings.wireframe
        self.four = self.settings.camera == "four"
        self.view_name = "front" if self.four else self.settings.camera
        self.shading = self.settings.shading or self.settings.lighting_preset.shading
        # The face's colour map and wrinkles (baked once per rig), for every renderer the window makes.
        self.maps = None
        if rig is not None and self.settings.appearance:
            from .skin_maps import SkinMaps

            self.maps = SkinMaps.from_rig(rig)
        self.live = False
        self.screenshot_dir = Path(screenshot_dir)
        self._shots = 0
        self._dirty_pose = True

        self.window = Window(self.settings.width, self.settings.height, title, visible=visible)
        self.ctx = self.window.ctx
        self.sliders = Sliders(library if rig is not None else None)
        self.panel = self.renderer = None
        try:
            self.panel = SliderPanel(self.window, self.sliders, self._on_slider)
            self._fit_renderer()
            self.camera = self.renderer.camera(self.view_name)
            self.input = Input(self)
            self._apply_pose()
        except BaseException:
            self.close()
            raise

    @classmethod
    def open(cls, target: str | None = None, *, library=None, face: str | None = None, fps: float | None = None, **kwargs) -> "Viewer":
        """A viewer on ``target`` (timeline, expression, inline AUs or None) of ``library`` (default: shipped)."""
        from facs_engine.api import load_library, load_rig, resolve_target
        from facs_engine.scheduler import Scheduler

        library = library or load_library()
        rig = load_rig(face, library=library)
        t = resolve_target(target, library, fps)
        frames = [(f.vertices, f.intensities) for f in Scheduler(rig, library).frames(t.states, t.fps)]
        kwargs.setdefault("title", f"facs-engine - {t.name}")
        return cls(frames=frames, fps=t.fps, rig=rig, library=library, **kwargs)

    # -- layout ---------------------------------------------------------------------------------------
    def panel_px(self) -> int:
        """The panel's width in framebuffer pixels."""
        return int(round(PANEL_WIDTH * self.window.scale))

    def view_rect(self) -> tuple[int, int, int, int]:
        """(x, y, w, h) of the 3-D view in framebuffer pixels, y from the bottom."""
        fw, fh = self.window.framebuffer_size
        px = self.panel_px() if self.panel_on else 0
        return px, 0, max(fw - px, 16), max(fh, 16)

    def _fit_renderer(self) -> None:
        """A renderer of the view's size (a new one when the window or the panel changed it)."""
        from .scene import SceneRenderer

        _, _, w, h = self.view_rect()
        if self.renderer is not None and (self.renderer.width, self.renderer.height) == (w, h):
            return
        old = self.renderer
        verts = old.vertices.copy() if old is not None else None
        if old is not None:
            old.release()
        self.renderer = SceneRenderer(
            self.mesh, self.settings.with_(width=w, height=h), creases=self.creases, context=self.window.glc, maps=self.maps
        )
        if verts is not None:
            self.renderer.set_vertices(verts)
            self._dirty_pose = True  # the new renderer has no wrinkle weights yet

    # -- playback -------------------------------------------------------------------------------------
    @property
    def frame_count(self) -> int:
        return self.playback.frame_count

    @property
    def index(self) -> int:
        return self.playback.index

    @property
    def playing(self) -> bool:
        return self.playback.playing

    @property
    def loop(self) -> bool:
        return self.playback.loop

    @loop.setter
    def loop(self, value: bool) -> None:
        self.playback.loop = bool(value)

    def play(self) -> None:
        self.live = False
        self.playback.play()
        self._dirty_pose = True

    def pause(self) -> None:
        self.playback.pause()

    def seek(self, index: int) -> None:
        """Show frame ``index`` of the timeline (leaves the live pose)."""
        self.playback.seek(index)
        self.live = False
        self._dirty_pose = True

    def step(self, n: int = 1, draw: bool = True) -> None:
        """Advance ``n`` frames (negative: back), pause, and draw (and show) the result."""
        self.pause()
        self.seek(self.index + n)
        if draw:
            self.refresh()

    # -- live pose ------------------------------------------------------------------------------------
    def slider(self, key: str) -> Slider:
        return self.sliders.get(key)

    def set_au(self, au: str, value: float) -> None:
        """Set an AU slider ("AU12" or "12"), 0..1; switches to the live pose."""
        from facs_engine.intensity import parse_au_ref

        if self.rig is None:
            raise FacsError("viewer: live AUs need a rig (open the viewer with a library)")
        ref, _ = parse_au_ref(au)
        s = self.slider(f"AU{ref.number}")
        s.value = float(np.clip(value, 0.0, 1.0))
        self.panel.scroll_to(s.key)
        self.go_live()

    def set_expression(self, name: str, weight: float) -> None:
        """Blend expression ``name`` in with ``weight`` 0..1; switches to the live pose."""
        if self.rig is None:
            raise FacsError("viewer: expressions need a rig (open the viewer with a library)")
        s = self.slider(name)
        if s.kind != "expression":
            raise FacsError(f"viewer: {name!r} is not an expression")
        s.value = float(np.clip(weight, 0.0, 1.0))
        self.panel.scroll_to(s.key)
        self.go_live()

    def _on_slider(self, sl: Slider, value: float) -> None:
        """The user moved a panel slider: the scrub bar seeks, the others pose live."""
        if sl.kind == "scrub":
            self.seek(int(round(value * (self.frame_count - 1))))
            self.pause()
        else:
            sl.value = value
            self.go_live()

    def reset_sliders(self) -> None:
        """Zero the AU and expression sliders and go back to the timeline."""
        self.sliders.reset()
        self.live = False
        self._dirty_pose = True

    def live_intensities(self):
        """The live pose's AU intensities {AURef: value} (see :meth:`.sliders.Sliders.live_intensities`)."""
        return self.sliders.live_intensities()

    def go_live(self) -> None:
        """Show the sliders' pose instead of the timeline (pauses it)."""
        self.live = True
        self.pause()
        self._dirty_pose = True

    def _apply_pose(self) -> None:
        if not self._dirty_pose:
            return
        if self.live and self.rig is not None:
            intensities = self.live_intensities()
            verts = self.rig.pose(intensities).vertices
        else:
            verts, intensities = self.playback.current
            self.sliders.mirror(intensities)  # the sliders follow the frame's AUs while the timeline plays
        self.slider("scrub").value = self.index / max(self.frame_count - 1, 1)
        self.renderer.set_vertices(verts)
        self.renderer.set_intensities(intensities)
        self._dirty_pose = False

    # -- cameras --------------------------------------------------------------------------------------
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

    # -- drawing and the loop -------------------------------------------------------------------------
    def key(self, key: int, mods: int = 0) -> None:
        """Handle a glfw key code (as the key callback does; for tests and scripts)."""
        self.input.key(key, mods)

    def draw(self) -> None:
        """Render the scene and the panel into the window's back buffer (not shown until swapped)."""
        self.window.make_current()
        self._fit_renderer()
        self._apply_pose()
        r = self.renderer
        r.render("four" if self.four else self.camera, wireframe=self.wireframe, shading=self.shading)
        ctx = self.ctx
        screen = ctx.screen
        fw, fh = self.window.framebuffer_size
        screen.use()
        screen.viewport = (0, 0, fw, fh)
        ctx.clear(*PANEL_BG[:3], 1.0)
        x, y, w, h = self.view_rect()
        r.present(screen, origin=(x, y))
        screen.viewport = (0, 0, fw, fh)
        state = "live" if self.live else ("playing" if self.playing else "paused")
        status = f"{state}  frame {self.index + 1}/{self.frame_count}{'  loop' if self.loop else ''}"
        title = self.title.replace("facs-engine - ", "")
        self.panel.draw(title, status, self.live, visible=self.panel_on)

    def refresh(self) -> None:
        """Draw, show (swap buffers) and handle pending window events."""
        self.draw()
        self.window.swap()
        self.window.poll()

    def screenshot(self, region: Literal["view", "window"] = "view", path: str | Path | None = None) -> np.ndarray:
        """(H, W, 3) uint8 of what the window shows (the 3-D view, or the whole window), top row first.

        Draws first, then reads the back buffer before it is swapped. With ``path`` also writes a PNG.
        """
        self.draw()
        if region == "view":
            x, y, w, h = self.view_rect()
        else:
            x, y = 0, 0
            w, h = self.window.framebuffer_size
        data = self.ctx.screen.read(viewport=(x, y, w, h), components=3, alignment=1)
        img = np.frombuffer(data, dtype=np.uint8).reshape(h, w, 3)[::-1].copy()
        if path is not None:
            from ..png import write_png

            write_png(path, img)
        self.window.swap()
        return img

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

    def should_close(self) -> bool:
        return self.window.should_close()

    def tick(self) -> None:
        """One pass of the main loop: advance the clock when playing, draw, swap, poll events."""
        if self.playback.advance(time.perf_counter()):
            self.live = False
            self._dirty_pose = True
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
            if spare > 0 and not self.playing and not self.input.dragging:
                self.window.wait(spare)

    def close(self) -> None:
        if getattr(self, "window", None) is None or self.window.handle is None:
            return
        self.window.make_current()
        for part in (self.panel, self.renderer):
            if part is not None:
                part.release()
        self.window.close()

    def __enter__(self) -> "Viewer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
