"""The Python API, mirroring the CLI: load a library and a face, pose AUs, render a target to a back end.

The loaders and resolvers live with what they load (:mod:`.library`, :mod:`.rig`, :mod:`.targets`,
:mod:`.plugins`); this module re-exports them beside :func:`render`, which ties them together.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

from .backend import run_backend
from .errors import FacsError
from .library import Library, load_library
from .plugins import Plugins, default_plugins
from .progress import Progress
from .rig import load_rig
from .posing import FramePoser
from .suggest import did_you_mean
from .targets import Target, data_files, resolve_face, resolve_target

__all__ = [
    "RenderResult", "Target", "default_plugins", "load_library", "load_rig", "read_table", "render", "resolve_face",
    "resolve_target",
]  # fmt: skip


@dataclass
class RenderResult:
    """frames : frames delivered; out : the output folder, None for a back end that writes no files;
    warnings : clamp reports."""

    frames: int
    out: Path | None
    target: Target
    warnings: list[str] = field(default_factory=list)


def render(
    target: str | Path | None = None,
    backend: str = "obj",
    out: str | Path | None = None,
    *,
    face: str | Path | None = None,
    fps: float | None = None,
    options: dict[str, Any] | None = None,
    library: Library | None = None,
    plugins: Plugins | None = None,
    extra_paths: Iterable[str | Path] = (),
    progress: bool = True,
    capture: dict[str, Any] | None = None,
) -> RenderResult:
    """Render ``target`` (see :func:`~facs_engine.targets.resolve_target`) on ``face`` (a name, a face
    file or None, see :func:`~facs_engine.targets.resolve_face`) to ``out`` (default ``out/<name>``).

    Everything is resolved and validated before the back end starts, so a user error writes nothing.
    """
    plugins = plugins or default_plugins()
    # Data files named as target or face join the library, so its cross-checks see them.
    paths = [*extra_paths, *data_files(target, face)]
    if library is None:
        library = load_library(paths, plugins=plugins)
    elif paths:
        library = library.with_paths(paths, actuator_kinds=plugins.actuator_kinds())
    backends = plugins.backends()
    if backend not in backends and backend in plugins.broken:
        raise FacsError(f"backend {backend!r} failed to load: {plugins.broken[backend]}")
    if backend not in backends:
        raise FacsError(f"unknown backend {backend!r}" + did_you_mean(backend, backends))
    cls = backends[backend].cls
    opts = cls.parse_options(options or {})
    rig = load_rig(resolve_face(face, library), library, plugins=plugins)
    if _is_live(target):  # udp:// tcp:// zmq://: frames as messages arrive (the receiver drops unknown AUs)
        resolved = _live_target(str(target), rig, fps, capture)
    else:
        resolved = resolve_target(target, library, fps, capture)
        # Every AU the frames use must be posable before the back end writes anything.
        rig.check_aus({ref for state in resolved.plan.key_states() for ref, v in state.items() if v})
    out_path = Path(out) if out is not None else Path("out") / resolved.name
    if cls.writes_files:  # refuse an output that cannot be written before anything is
        cls.check_output(out_path)
    poser = FramePoser(rig, library)
    info = poser.info(resolved.name, resolved.fps, len(resolved.plan))
    _check_output_size(cls, opts, info)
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
    return RenderResult(count, written, resolved, [*resolved.warnings, *poser.clamps.lines(rig, count)])


def _check_output_size(cls, opts, info) -> None:
    """Refuse, before anything is written, a render whose estimated output is over ``output_gb``."""
    from .limits import how_to_raise, limits

    estimate = cls.estimate_bytes(opts, info)
    if estimate is not None and estimate > limits().output_gb * 2**30:
        gb = estimate / 2**30
        raise FacsError(f"{cls.name}: {info.frame_count:,} frames would write about {gb:.1f} GiB {how_to_raise('output_gb', float(int(gb) + 1))}")


def _is_live(target: str | Path | None) -> bool:
    return isinstance(target, str) and target.startswith(("udp://", "tcp://", "zmq://"))


def _live_target(url: str, rig, fps: float | None, capture: dict[str, Any] | None) -> Target:
    from .capture.live import LiveInput, LiveStream, live_options, posable_aus

    o = live_options(capture)
    live = LiveInput(url, posable_aus(rig), max_bytes=o.max_bytes)
    stream = LiveStream(live, fps or 30.0, o.frames, o.idle_timeout)
    return Target("live", stream, stream.fps, "live")  # type: ignore[arg-type]  # a sized iterable of states


def read_table(path: str | Path, options: dict[str, Any] | None = None, library: Library | None = None):
    """A capture table (OpenFace, Py-Feat, ARKit, generic) as a :class:`facs_engine.capture.CaptureTable`;
    ``facs_engine.capture.table_frames`` turns it into per-frame AU states."""
    from .capture import read_table as read

    return read(path, options, library)
