"""Atomic file writing: a reader never sees a half-written file (back ends, `schema --out`, `subdivide -o`).

The data goes to a hidden temporary file in the target's folder (``.<name>.<random>.tmp``), which is
then renamed over the target with :func:`os.replace` (atomic on POSIX and Windows within one file
system). On any failure the temporary file is removed and the target is left as it was.

``fsync`` is off by default: the rename gives atomicity against crashes of *this process*; pass
``fsync=True`` to also survive a power loss (much slower).
"""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path
from typing import BinaryIO, Iterable, Iterator, Union

Buffer = Union[bytes, bytearray, memoryview]  # or anything else with the buffer protocol (numpy arrays)

__all__ = ["atomic_writer", "write_atomic", "temp_name", "is_temp_name"]


def temp_name(target: str | os.PathLike) -> Path:
    """A fresh temporary path next to ``target``: ``.<name>.<random hex>.tmp``."""
    target = Path(target)
    return target.with_name(f".{target.name}.{secrets.token_hex(6)}.tmp")


def is_temp_name(name: str) -> bool:
    """Whether a file name looks like one of :func:`temp_name`'s (for clean-up and tests)."""
    return name.startswith(".") and name.endswith(".tmp")


def _write_chunks(f: BinaryIO, chunks: Iterable[Buffer]) -> int:
    """Write every chunk; returns the byte count. (A seam tests patch to simulate a failed write.)"""
    total = 0
    for chunk in chunks:
        total += f.write(chunk)
    return total


@contextlib.contextmanager
def atomic_writer(path: str | os.PathLike, fsync: bool = False) -> Iterator[BinaryIO]:
    """``with atomic_writer(path) as f: f.write(...)`` — ``path`` appears complete or not at all.

    The file is created with the usual permissions (0o666 less the umask), like ``open(path, "wb")``.
    """
    path = Path(path)
    tmp = temp_name(path)
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666)
    try:
        with os.fdopen(fd, "wb") as f:
            yield f
            f.flush()
            if fsync:
                os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    if fsync:
        _fsync_dir(path.parent)


def _fsync_dir(folder: Path) -> None:
    """Make the rename itself durable (POSIX only; a no-op where folders cannot be opened)."""
    try:
        dfd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)


def write_atomic(path: str | os.PathLike, data: Buffer | Iterable[Buffer], fsync: bool = False) -> int:
    """Write ``data`` (a bytes-like object, or an iterable of them written in order) to ``path`` atomically.

    Returns the number of bytes written. If producing or writing any chunk raises, ``path`` is untouched
    and no temporary file is left behind.
    """
    chunks: Iterable[Buffer]
    if isinstance(data, (bytes, bytearray, memoryview)) or hasattr(data, "__array_interface__"):
        chunks = (data,)
    else:
        chunks = data
    with atomic_writer(path, fsync=fsync) as f:
        return _write_chunks(f, chunks)
