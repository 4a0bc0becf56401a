"""Output back ends: the lifecycle every back end follows, and the runner that drives it."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Iterable

from pydantic import BaseModel, ConfigDict, ValidationError

from .errors import FacsError

if TYPE_CHECKING:
    from .frame import Frame, SequenceInfo


class NoOptions(BaseModel):
    """A back end without options."""

    model_config = ConfigDict(extra="forbid")


class Backend:
    """Base class of back ends.

    Lifecycle: ``start(info)`` once, ``frame(frame)`` for every frame in order, then ``finish(error)``
    exactly once, also when ``start`` or a frame failed (``error`` is the exception, else None); so
    ``finish`` must cope with a ``start`` that stopped half-way.
    Subclasses set ``name``, ``description`` and ``Options`` (a pydantic model, extra="forbid"), and
    ``writes_files = False`` if they write nothing under ``out`` (then no output folder is reported).
    """

    name: ClassVar[str]
    description: ClassVar[str] = ""
    Options: ClassVar[type[BaseModel]] = NoOptions
    writes_files: ClassVar[bool] = True

    def __init__(self, options: BaseModel, out: Path):
        self.options = options
        self.out = out

    @classmethod
    def check_output(cls, out: Path) -> None:
        """Refuse, before anything is written, an ``out`` this back end cannot write (default: a
        folder that exists writable or can be made). A back end writing one file overrides it."""
        from .output_paths import check_output_folder

        check_output_folder(out)

    @classmethod
    def estimate_bytes(cls, options: BaseModel, info: SequenceInfo) -> int | None:
        """About how many bytes a render of ``info`` writes (None: unknown). Checked against the
        ``output_gb`` limit before :meth:`start`, so a typo cannot fill a disk."""
        return None

    def start(self, info: SequenceInfo) -> None:
        """Called once before the first frame."""

    def frame(self, frame: Frame) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def finish(self, error: BaseException | None) -> None:
        """Called once after the last frame, or after a failure."""

    # -- helpers -----------------------------------------------------------------------------------
    @classmethod
    def parse_options(cls, settings: dict[str, Any]) -> BaseModel:
        """Validate ``--set KEY=VALUE`` settings against ``Options``; a FacsError names each bad key.

        A boolean is never taken for a number (pydantic would read ``precision=true`` as 1)."""
        from .yamlio import booleans_for_numbers

        bad = [".".join(map(str, loc)) for loc, _ in booleans_for_numbers(cls.Options, settings, ())]
        if bad:
            raise FacsError("\n".join(f"backend {cls.name}: --set {key}: a number is expected, not a boolean" for key in bad))
        try:
            return cls.Options.model_validate(settings)
        except ValidationError as exc:
            lines = []
            for e in exc.errors():
                key = ".".join(str(p) for p in e["loc"]) or "(options)"
                msg = "unknown option" if e["type"] == "extra_forbidden" else e["msg"]
                known = ", ".join(cls.Options.model_fields) or "none"
                lines.append(f"backend {cls.name}: --set {key}: {msg} (options: {known})")
            raise FacsError("\n".join(lines)) from None


def run_backend(backend: Backend, info: SequenceInfo, frames: Iterable[Frame]) -> int:
    """Drive one back end through its lifecycle; returns the number of frames delivered.

    ``finish`` is called exactly once: with None after the last frame, or with the exception when
    ``start``, a frame or the frames' producer failed, so the back end can release what ``start``
    acquired (a GL context, a thread pool, an encoder); the exception then propagates.
    """
    count = 0
    try:
        backend.start(info)
        for frame in frames:
            backend.frame(frame)
            count += 1
    except BaseException as exc:
        backend.finish(exc)
        raise
    backend.finish(None)
    return count
