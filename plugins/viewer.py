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
from facs_engine.hookspecs import hookimpl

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
        lighting=args.lighting, screenshot_dir=args.screenshot_dir,
    )  # fmt: skip
    if args.listen:  # live input drives the AU sliders (facs_engine.capture.live)
        from facs_engine.capture.live import follow

        v.run = lambda max_frames=None: follow(v, args.listen, max_frames=max_frames)  # type: ignore[method-assign]
    return run_and_close(v, args.frames, args.screenshot)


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
    p.add_argument("--lighting", default="default", metavar="PRESET", help="lighting preset (default, lab, studio) or a preset .yaml file")
    p.add_argument("--no-panel", action="store_true", help="hide the AU panel")
    p.add_argument("--paused", action="store_true", help="start paused")
    p.add_argument("--frames", type=int, metavar="N", help="close by itself after N drawn frames (scripting)")
    p.add_argument("--screenshot", metavar="PNG", help="write the window to PNG before closing")
    p.add_argument("--listen", metavar="URL", help="follow live AU input: udp://127.0.0.1:5000, tcp://..., zmq://...")
    p.add_argument("--screenshot-dir", default=".", help="folder of the S-key screenshots (default: .)")
    p.set_defaults(run=_view_command)
