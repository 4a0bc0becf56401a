"""Atomic file writes on a background thread, so a frame sequence computes frame k+1 while frame k is written.

The writes run one at a time, in the order given, each through :func:`facs_engine.atomic.write_atomic`
(a reader never sees a half-written file). At most ``depth`` writes wait; :meth:`WriteBehind.submit`
blocks beyond that, which also bounds the memory the waiting chunks hold. The first failed write stops
the ones queued after it (their files stay as they were) and is raised by the next ``submit`` or by
:meth:`WriteBehind.drain`; a write's ``done`` callback runs on the caller's thread once it has
succeeded, in order, so a back end lists a file only when it is whole on disk.

A chunk may be a :class:`~concurrent.futures.Future` of bytes (text still being computed on another
thread): the write waits for it, and its exception fails the write like an I/O error would.
"""

from __future__ import annotations

import os
import threading
from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Callable, Iterable

from .atomic import Buffer, write_atomic


class SkippedWrite(Exception):
    """A write not attempted because an earlier one failed."""


class WriteBehind:
    """``submit(path, chunks, done)`` queues an atomic write; ``drain()`` waits for all; ``close()`` ends the thread."""

    def __init__(self, depth: int = 2, fsync: bool = False):
        self.depth = max(1, int(depth))
        self.fsync = fsync
        self._pool = ThreadPoolExecutor(1, thread_name_prefix="write-behind")
        self._pending: deque[tuple[Future, Callable[[], None] | None]] = deque()
        self._failed = threading.Event()

    def submit(self, path: str | os.PathLike, chunks: Iterable[Buffer | Future], done: Callable[[], None] | None = None) -> None:
        """Queue the write of ``chunks`` (kept as they are: do not change them; futures are waited for) to ``path``."""
        while len(self._pending) >= self.depth:
            self._finish_oldest()
        self._pending.append((self._pool.submit(self._write, path, list(chunks)), done))

    def drain(self, raise_errors: bool = True) -> None:
        """Wait for every queued write; then raise the first failure (unless ``raise_errors`` is False)."""
        first: BaseException | None = None
        while self._pending:
            try:
                self._finish_oldest()
            except SkippedWrite:
                pass
            except BaseException as exc:  # noqa: BLE001 - kept and raised once every write has ended
                first = first or exc
        if first is not None and raise_errors:
            raise first

    def close(self) -> None:
        """Wait for the queued writes (failures ignored: ``drain`` reports them) and stop the thread."""
        self.drain(raise_errors=False)
        self._pool.shutdown(wait=True)

    def _write(self, path, chunks: list) -> int:
        if self._failed.is_set():
            raise SkippedWrite(str(path))
        try:
            chunks = [c.result() if isinstance(c, Future) else c for c in chunks]
            return write_atomic(path, chunks, fsync=self.fsync)
        except BaseException:
            self._failed.set()
            raise

    def _finish_oldest(self) -> None:
        future, done = self._pending.popleft()
        future.result()
        if done is not None:
            done()
