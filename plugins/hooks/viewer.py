"""Entry point ``viewer``: the ``viewer`` back end and the ``facs-engine view`` command (:mod:`facs_engine_plugins.viewer`)."""

from facs_engine.hookspecs import hookimpl


@hookimpl
def register_backends(register):
    register("facs_engine_plugins.viewer:ViewerBackend", name="viewer")  # imported when used


def _view(args) -> int:
    from ..viewer import view_command  # the window, GL and the library: only when the command runs

    return view_command(args)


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
    p.set_defaults(run=_view)
