"""The ``facs-engine edit`` command: the paper's four-view interactive lattice editor (§1.1).

Registered through the ``register_commands`` hook like any third-party command; the editor itself
is :mod:`facs_engine_plugins.editor` (its GL and GUI packages are imported when the command runs).
"""

from __future__ import annotations

from pathlib import Path

from facs_engine.hookspecs import hookimpl


def _edit_command(args) -> int:
    from facs_engine.api import default_plugins
    from facs_engine.errors import FacsError
    from facs_engine.library import Library

    from .gl import VIEWER_PACKAGES, unavailable_reason
    from .gl.window import have_display, require_glfw, run_and_close
    from .editor.app import Editor

    why = unavailable_reason(VIEWER_PACKAGES)
    if why:
        raise FacsError(f"edit: {why}")
    require_glfw()
    if not have_display():
        raise FacsError("edit needs a display (DISPLAY is not set): run it under X11, or xvfb-run -a facs-engine edit ...")
    lib = Library.load([Path(p) for p in args.library], actuator_kinds=default_plugins().actuator_kinds())
    ed = Editor.open(args.face, library=lib, from_face=args.from_face, width=args.width, height=args.height)
    if args.out:
        ed.path = Path(args.out)
        if ed.session is not None:
            ed.session.doc.path = ed.path
    return run_and_close(ed, args.frames, args.screenshot)


@hookimpl
def register_commands(subparsers):
    p = subparsers.add_parser(
        "edit",
        help="design or edit a face in four views (front, top, side, perspective) and save a face file",
        description="The paper's interactive lattice editor. FACE is a face file (one that does not exist yet "
        "starts as a copy of --from) or a face name (its file is copied to ./NAME.yaml). Mouse: click a crossing, "
        "drag to move (the mirror follows), drag on empty space to box-select, right-drag orbit/pan, wheel zoom, "
        "double-click a view to maximise it. Keys: PgUp/PgDn row, R row, C column, Ctrl+Z/Y undo/redo, Ctrl+S save.",
    )
    p.add_argument("face", nargs="?", help="a face file (.yaml) or a face name (default: the default face)")
    p.add_argument("--from", dest="from_face", metavar="FACE", help="the face a new file starts from (default: the default face)")
    p.add_argument("-o", "--out", metavar="PATH", help="save to PATH instead of the face's own file")
    p.add_argument("--library", action="append", default=[], metavar="PATH", help="extra data files or folders (AUs to preview)")
    p.add_argument("--width", type=int, default=1400)
    p.add_argument("--height", type=int, default=860)
    p.add_argument("--frames", type=int, metavar="N", help="close by itself after N drawn frames (scripting)")
    p.add_argument("--screenshot", metavar="PNG", help="write the window to PNG before closing")
    p.set_defaults(run=_edit_command)
