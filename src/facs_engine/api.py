"""The Python API, mirroring the CLI: load a library and a face, pose AUs, render a target to a back end."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

from .backend import run_backend
from .errors import FacsError
from .intensity import AURef, looks_like_au_list, parse_au_list
from .library import Library
from .plugins import Plugins
from .progress import Progress
from .rig import Rig
from .plan import Plan, plan_timeline
from .posing import FramePoser
from .suggest import did_you_mean
from .timebase import DEFAULT_FPS

_PLUGINS: Plugins | None = None


def default_plugins() -> Plugins:
    """The process-wide plugin manager (entry points loaded once)."""
    global _PLUGINS
    if _PLUGINS is None:
        _PLUGINS = Plugins()
    return _PLUGINS


def load_library(paths: Iterable[str | Path] = (), shipped: bool = True, plugins: Plugins | None = None) -> Library:
    """The shipped FACS library plus ``paths`` (files or folders), validated and cross-checked."""
    plugins = plugins or default_plugins()
    return Library.load(paths, shipped=shipped, actuator_kinds=plugins.actuator_kinds())


def load_rig(face: str | None = None, library: Library | None = None, plugins: Plugins | None = None) -> Rig:
    """Compile ``face`` (a face name, or None for the default face) against the library's AUs."""
    plugins = plugins or default_plugins()
    library = library or load_library(plugins=plugins)
    return Rig(library.face(face), library.action_units(), plugins.actuator_kinds())


@dataclass(frozen=True)
class Target:
    """What to render: a name, its frames (a plan of key states; frame 0 at t = 0), and the fps."""

    name: str
    plan: Plan
    fps: float
    kind: str  # "timeline", "expression" or "aus"

    @property
    def states(self) -> Plan:
        """The old name of :attr:`plan` (a sequence of each frame's AU intensities)."""
        return self.plan


def resolve_target(target: str | None, library: Library, fps: float | None = None) -> Target:
    """A timeline name, an expression name, inline AUs ("AU6+AU12C"), or None (the neutral face).

    A timeline wins over an expression of the same name. (Files are added to the library by the caller.)
    """
    if target is None:
        return Target("neutral", Plan.still({}), fps or DEFAULT_FPS, "expression")
    if target in library.timelines:
        tl = library.timelines[target].model
        f = fps or tl.fps
        return Target(target, plan_timeline(tl, library, f), f, "timeline")
    if target in library.expressions:
        return Target(target, Plan.still(library.expression_aus(target)), fps or DEFAULT_FPS, "expression")
    if looks_like_au_list(target):
        aus: dict[AURef, float] = parse_au_list(target)
        name = "_".join(str(k) for k in aus)
        return Target(name, Plan.still(aus), fps or DEFAULT_FPS, "aus")
    names = list(library.timelines) + list(library.expressions)
    raise FacsError(f"unknown target {target!r}: not a timeline, an expression, a file or inline AUs" + did_you_mean(target, names))


@dataclass
class RenderResult:
    """frames : frames delivered; out : the output folder, None for a back end that writes no files."""

    frames: int
    out: Path | None
    target: Target
    warnings: list[str] = field(default_factory=list)


def render(
    target: str | None = None,
    backend: str = "obj",
    out: str | Path | None = None,
    *,
    face: str | None = None,
    fps: float | None = None,
    options: dict[str, Any] | None = None,
    library: Library | None = None,
    plugins: Plugins | None = None,
    extra_paths: Iterable[str | Path] = (),
    progress: bool = True,
) -> RenderResult:
    """Render ``target`` (see :func:`resolve_target`; also a path to an expression or timeline file).

    Everything is resolved and validated before the back end starts, so a user error writes nothing.
    """
    plugins = plugins or default_plugins()
    paths = list(extra_paths)
    if target is not None and target.endswith((".yaml", ".yml")):
        p = Path(target)
        if not p.is_file():
            raise FacsError(f"{target}: no such file")
        paths.append(p)
    if library is None:
        library = Library.load(paths, actuator_kinds=plugins.actuator_kinds())
    elif paths:
        library = library.with_paths(paths, actuator_kinds=plugins.actuator_kinds())
    if target is not None and target.endswith((".yaml", ".yml")):
        target = _name_in_file(library, Path(target))
    backends = plugins.backends()
    if backend not in backends and backend in plugins.broken:
        raise FacsError(f"backend {backend!r} failed to load: {plugins.broken[backend]}")
    if backend not in backends:
        raise FacsError(f"unknown backend {backend!r}" + did_you_mean(backend, backends))
    cls = backends[backend].cls
    opts = cls.parse_options(options or {})
    resolved = resolve_target(target, library, fps)
    rig = Rig(library.face(face), library.action_units(), plugins.actuator_kinds())
    # Every AU the frames use must be posable before the back end writes anything.
    rig.check_aus({ref for state in resolved.plan.key_states() for ref, v in state.items() if v})
    out_path = Path(out) if out is not None else Path("out") / resolved.name
    poser = FramePoser(rig, library)
    info = poser.info(resolved.name, resolved.fps, len(resolved.plan))
    bar = Progress(len(resolved.plan), f"{backend} {resolved.name}") if progress else None

    def frames():
        for k, frame in enumerate(poser.frames(resolved.plan, resolved.fps)):
            yield frame
            if bar:
                bar.update(k + 1)

    instance = cls(opts, out_path)
    try:
        count = run_backend(instance, info, frames())
    finally:
        if bar:
            bar.close()
    # A back end that writes no files (the viewer, a printer) has no output folder to report.
    written = out_path if cls.writes_files else None
    return RenderResult(count, written, resolved, poser.clamps.lines(rig, count))


def _name_in_file(library: Library, path: Path) -> str:
    resolved = path.resolve()
    for table in (library.timelines, library.expressions):
        for name, entry in table.items():
            if entry.doc.path.resolve() == resolved:
                return name
    raise FacsError(f"{path}: not an expression or timeline file")
