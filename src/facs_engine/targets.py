"""What a user names, as what the engine poses: faces and render targets.

A *target* is a timeline name, an expression name, inline AUs (``"AU6+AU12C"``), a data file (an
expression or timeline ``.yaml``), or None (the neutral face). A *face* is a face name, a face
``.yaml`` file, or None (the library's default face). The CLI, the Python API, ``subdivide`` and the
viewer all resolve what they are given here, so the four accept the same things.

A name that ends in a file suffix is a file. Target files are read by :data:`TARGET_FILE_READERS`,
one reader per suffix (capture tables join it with theirs). A file need not be part of the library it
is resolved against: it is then loaded with it, so it may name the library's expressions and AUs.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from .errors import FacsError
from .intensity import looks_like_au_list, parse_au_list
from .suggest import did_you_mean

from .timebase import DEFAULT_FPS

if TYPE_CHECKING:
    from .library import Library
    from .models.face import FaceRig
    from .plan import Plan

#: Suffixes of the library's data files (faces, AUs, expressions, timelines).
DATA_FILE_SUFFIXES = (".yaml", ".yml")


@dataclass(frozen=True)
class Target:
    """What to render.

    name : names the output (``out/<name>``); plan : its frames (key states, frame 0 at t = 0; a
    sequence of each frame's {AURef: intensity 0..1}); fps : frames per second;
    kind : "timeline", "expression" or "aus" (a file reader may add its own: "table");
    warnings : what reading it gated, dropped or ignored (capture tables), reported after the render.
    """

    name: str
    plan: Plan
    fps: float
    kind: str
    warnings: tuple[str, ...] = ()

    @property
    def states(self) -> Plan:
        """The old name of :attr:`plan` (a sequence of each frame's AU intensities)."""
        return self.plan


#: reader(path, library, fps, options) -> Target of one kind of target file; the path exists when it is
#: called; options are the reader's own (``--capture KEY=VALUE`` for capture tables), or None.
TargetFileReader = Callable[[Path, "Library", "float | None", "dict | None"], Target]


def names_file(spec: str | Path | None) -> bool:
    """Whether a face or target argument names a file: a Path, or text ending in a known suffix."""
    if spec is None:
        return False
    if isinstance(spec, Path):
        return True
    suffix = Path(spec).suffix.lower()
    return suffix in DATA_FILE_SUFFIXES or suffix in TARGET_FILE_READERS


def data_files(*specs: str | Path | None) -> list[Path]:
    """The library data files among face and target arguments, each checked to exist.

    Loading them with the library (before resolving) lets the library's cross-checks see them, e.g.
    user AU files that drive the muscles of a user's face file.
    """
    out = []
    for spec in specs:
        if names_file(spec) and Path(spec).suffix.lower() in DATA_FILE_SUFFIXES:
            out.append(_existing(spec))
    return out


def resolve_face(face: str | Path | None, library: Library) -> FaceRig:
    """The face named by a face name of ``library``, a face file, or None (the default face)."""
    if not names_file(face):
        return library.face(face)  # type: ignore[arg-type]
    path = _existing(face)  # type: ignore[arg-type]
    library = with_file(library, path)
    for entry in library.faces.values():
        if _same(entry.doc.path, path):
            return entry.model
    raise FacsError(f"{path}: not a face file (no 'face:' name)")


def resolve_target(
    target: str | Path | None, library: Library, fps: float | None = None, options: dict | None = None
) -> Target:
    """The frames of a timeline name, an expression name, inline AUs, a target file, or None (neutral).

    A timeline wins over an expression of the same name; ``fps`` overrides a timeline's own.
    """
    if target is None:
        from .plan import Plan

        return Target("neutral", Plan.still({}), fps or DEFAULT_FPS, "expression")
    if names_file(target):
        path = _existing(target)
        reader = TARGET_FILE_READERS.get(path.suffix.lower())
        if reader is None:
            known = ", ".join(sorted(TARGET_FILE_READERS))
            raise FacsError(f"{path}: not a target file (known suffixes: {known})")
        return reader(path, library, fps, options)
    target = str(target)
    if target in library.timelines:
        return _timeline(target, library, fps)
    if target in library.expressions:
        return _expression(target, library, fps)
    if looks_like_au_list(target):
        from .plan import Plan

        aus = parse_au_list(target)
        return Target("_".join(str(k) for k in aus), Plan.still(aus), fps or DEFAULT_FPS, "aus")
    if _looks_like_an_au_attempt(target):  # "AU6+AU6", "L12:1.5": say what is wrong with the AUs
        try:
            parse_au_list(target)
        except ValueError as exc:
            raise FacsError(f"target {target!r}: {exc}") from None
    names = list(library.timelines) + list(library.expressions)
    raise FacsError(
        f"unknown target {target!r}: not a timeline, an expression, a file or inline AUs" + did_you_mean(target, names)
    )


def _looks_like_an_au_attempt(text: str) -> bool:
    """Inline AUs with a mistake, rather than a misspelt name: starts like an AU reference."""
    import re

    return bool(re.match(r"^\s*[LR]?(AU)?\d", text, re.I)) or "+" in text


def with_file(library: Library, path: Path) -> Library:
    """``library`` if it holds the data file ``path``, else ``library`` re-loaded with it (it overrides)."""
    if any(_same(f, path) for f in library.files):
        return library
    return library.with_paths([path])


# -- target files ------------------------------------------------------------------------------------
def _data_file_target(path: Path, library: Library, fps: float | None, options: dict | None = None) -> Target:
    """An expression or timeline file, resolved with the library it is loaded into."""
    if options:
        raise FacsError(f"{path}: --capture options apply to capture tables, not to data files")
    library = with_file(library, path)
    for name, entry in library.timelines.items():
        if _same(entry.doc.path, path):
            return _timeline(name, library, fps)
    for name, entry in library.expressions.items():
        if _same(entry.doc.path, path):
            return _expression(name, library, fps)
    raise FacsError(f"{path}: not an expression or timeline file")


def _capture_table_target(path: Path, library: Library, fps: float | None, options: dict | None) -> Target:
    """A capture table (OpenFace, Py-Feat, ARKit, generic) as one-frame keys at ``fps`` (default: the
    recording's own rate); see :mod:`facs_engine.capture`."""
    from .capture import read_table, table_frames
    from .plan import Plan

    frames = table_frames(read_table(path, options, library), fps, options, library)
    return Target(path.stem, Plan.of_states(frames.states), frames.fps, "table", tuple(frames.warnings))


#: Target files by suffix (lower case, with the dot); another format adds its reader here.
TARGET_FILE_READERS: dict[str, TargetFileReader] = {suffix: _data_file_target for suffix in DATA_FILE_SUFFIXES}
# The capture package is imported only when a table is read; its suffixes are listed here for that.
TARGET_FILE_READERS.update({suffix: _capture_table_target for suffix in (".csv", ".tsv", ".jsonl", ".ndjson", ".json")})


# -- helpers -----------------------------------------------------------------------------------------
def _timeline(name: str, library: Library, fps: float | None) -> Target:
    from .plan import plan_timeline

    timeline = library.timelines[name].model
    rate = fps or timeline.fps
    return Target(name, plan_timeline(timeline, library, rate), rate, "timeline")


def _expression(name: str, library: Library, fps: float | None) -> Target:
    from .plan import Plan

    return Target(name, Plan.still(library.expression_aus(name)), fps or DEFAULT_FPS, "expression")


def _existing(spec: str | Path) -> Path:
    path = Path(spec)
    if not path.is_file():
        raise FacsError(f"{spec}: no such file")
    return path


def _same(a: Path, b: Path) -> bool:
    return Path(a).resolve() == Path(b).resolve()
