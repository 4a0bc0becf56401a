"""Limits on what the engine accepts, checked before work starts (see CONVENTIONS.md, "Limits").

Every limit has a documented default and is raised per process with the environment variable
``FACS_ENGINE_LIMITS`` (``"file_mb=64,frames=500000"``), with :func:`override` from Python, or with the
CLI's ``--limit NAME=VALUE``. A refused input names the limit, the figure it would need and how to
raise it, so a user with a real need is never stuck.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
from dataclasses import dataclass
from typing import Iterator

from .errors import FacsError

ENV = "FACS_ENGINE_LIMITS"


@dataclass(frozen=True)
class Limits:
    """The limits, with their defaults.

    file_mb : largest data file read, MiB (the shipped face is 0.03 MiB, a face refined to 100k points 3 MiB;
        a face file's own ``subdivision:`` refines at load without the file growing)
    depth : deepest nesting of lists and maps in a data file
    based_on : longest chain of expressions built on one another
    frames : most frames one render plans (100,000 = 69 min at 24 fps)
    output_gb : largest estimated output of one render, GiB
    points : most skin lattice points after subdivision (4M is about 1 GiB of rig)
    seconds : longest duration of one timeline segment, s
    """

    file_mb: float = 16.0
    depth: int = 64
    based_on: int = 64
    frames: int = 100_000
    output_gb: float = 20.0
    points: int = 4_000_000
    seconds: float = 3600.0

    @property
    def file_bytes(self) -> int:
        return int(self.file_mb * 1024 * 1024)


_current: Limits | None = None


def limits() -> Limits:
    """The limits in force: the defaults, then ``FACS_ENGINE_LIMITS``, then :func:`override`."""
    global _current
    if _current is None:
        _current = with_settings(Limits(), os.environ.get(ENV, ""), source=ENV)
    return _current


def with_settings(base: Limits, text: str, source: str = "--limit") -> Limits:
    """``base`` with ``"name=value,name=value"`` applied. Raises FacsError for unknown names or bad values."""
    changes: dict[str, float | int] = {}
    for item in (p.strip() for p in text.split(",")):
        if not item:
            continue
        name, sep, value = item.partition("=")
        name = name.strip()
        fields = {f.name: f for f in dataclasses.fields(Limits)}
        if not sep or name not in fields:
            raise FacsError(f"{source}: {item!r}: expected NAME=VALUE with NAME one of {', '.join(fields)}")
        kind = int if fields[name].type in (int, "int") else float
        try:
            number = kind(value)
        except ValueError:
            raise FacsError(f"{source}: {name}={value!r}: not a{'n integer' if kind is int else ' number'}") from None
        if not number > 0 or number != number or number == float("inf"):
            raise FacsError(f"{source}: {name}={value!r}: must be a finite number above 0")
        changes[name] = number
    return dataclasses.replace(base, **changes)


def set_limits(new: Limits) -> None:
    """Make ``new`` the limits in force for this process."""
    global _current
    _current = new


@contextlib.contextmanager
def override(**changes: float | int) -> Iterator[Limits]:
    """``with override(frames=500_000): ...`` raises (or lowers) limits for a block."""
    old = limits()
    new = dataclasses.replace(old, **changes)
    set_limits(new)
    try:
        yield new
    finally:
        set_limits(old)


def how_to_raise(name: str, needed: float | int) -> str:
    """The hint a refusal ends with: ``(limit frames=100000; raise it with --limit frames=250000)``."""
    have = getattr(limits(), name)
    shown = f"{needed:.6g}" if isinstance(needed, float) else str(needed)
    return f"(limit {name}={have:g}; raise it with --limit {name}={shown} or {ENV}={name}={shown})"
