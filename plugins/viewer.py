"""The ``viewer`` back end and the ``facs-engine view`` command: a real window on the animated face.

The window (:class:`facs_engine_plugins.gl.viewer.Viewer`) shows the face with the same renderer as
the headless back end, plus a side panel in Dear ImGui (imgui-bundle):

* the timeline: frame counter, play/pause state, loop flag, a scrub bar;
* a slider per AU of the library (0..1, shown with its FACS letter A-E), and a slider per expression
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
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pydantic import Field

from facs_engine.backend import Backend
from facs_engine.errors import FacsError
from facs_engine.frame import Frame, SequenceInfo

from .gl import VIEWER_PACKAGES, unavailable_reason
from .gl.settings import RenderSettings
from .gl.viewer import Viewer
from .gl.window import have_display, require_glfw, run_and_close

__all__ = ["Viewer", "ViewerBackend", "ViewerOptions"]


# -- the back end -------------------------------------------------------------------------------------
class ViewerOptions(RenderSettings):
    """The render settings (``width`` x ``height``: the window) plus the window's behaviour."""

    width: int = Field(1100, ge=200, le=8192, description="window width")
    height: int = Field(760, ge=200, le=8192, description="window height")
    panel: bool = Field(True, description="show the AU panel")
    loop: bool = Field(True, description="loop the timeline")
    play: bool = Field(True, description="start playing")
    close_after: int = Field(0, ge=0, description="close by itself after this many drawn frames (0: when the window is closed)")
    screenshot: str = Field("", description="write the window to this PNG when closing")


class ViewerBackend(Backend):
    """Collects the frames, then opens a window playing them (with live AU sliders when the face's rig loads)."""

    name = "viewer"
    description = unavailable_reason(VIEWER_PACKAGES) or (
        "interactive window (glfw): play/scrub/step the frames, orbit/zoom, four views, live AU sliders"
    )
    Options = ViewerOptions

    def start(self, info: SequenceInfo) -> None:
        require_glfw()
        if not have_display():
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
            settings=o.render_settings(), panel=o.panel, loop=o.loop, playing=o.play,
        )  # fmt: skip
        try:
            v.run(max_frames=o.close_after or None)
            if o.screenshot:
                v.screenshot("window", path=o.screenshot)
        finally:
            v.close()


# -- the `view` command ---------------------------------------------------------------------------------
def view_command(args) -> int:
    """Run ``facs-engine view`` (its arguments: :mod:`facs_engine_plugins.hooks.viewer`)."""
    from facs_engine.library import load_library
    from facs_engine.targets import data_files, resolve_face

    # Files named as target or face join the library, as for `render`; Viewer.open resolves the target.
    lib = load_library([*args.library, *data_files(args.target, args.face)])
    face = resolve_face(args.face, lib).face  # Viewer.open takes a face name
    v = Viewer.open(
        args.target, library=lib, face=face, fps=args.fps, width=args.width, height=args.height,
        panel=not args.no_panel, camera=args.camera, playing=not args.paused, shading=args.shading,
        lighting=args.lighting,
        screenshot_dir=args.screenshot_dir,
    )  # fmt: skip
    run = None
    if args.listen:  # live input drives the AU sliders (facs_engine.capture.live)
        from facs_engine.capture.live import follow

        def run(max_frames=None):
            follow(v, args.listen, max_frames=max_frames)

    return run_and_close(v, args.frames, args.screenshot, run)
