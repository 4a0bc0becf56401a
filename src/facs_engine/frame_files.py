"""One file per frame in a folder: ``<prefix><NNNN>.<ext>`` names, stale frames and leftover temp files.

Shared by the back ends that write frame sequences (``obj``, ``headless``). The index is zero-padded to
at least 4 digits, more when the sequence needs them (frame 12345 of 20000 -> ``frame_12345``), so
names sort in frame order. Temporary files are those of :func:`facs_engine.atomic.temp_name`
(``.<name>.<random hex>.tmp``); a process killed mid-write leaves one, and the next run removes it.
"""

from __future__ import annotations

import fnmatch
import re
from pathlib import Path
from typing import Iterable

#: Random part of :func:`facs_engine.atomic.temp_name` (hex).
_TEMP_SUFFIX = r"\.[0-9a-f]+\.tmp"


def frame_width(frame_count: int) -> int:
    """Digits of the frame index: at least 4, enough for ``frame_count - 1``."""
    return max(4, len(str(max(int(frame_count) - 1, 0))))


_TEMP = re.compile(r"\.(?P<target>.+)" + _TEMP_SUFFIX)


def temp_target(name: str) -> str | None:
    """The file a temporary file of :func:`facs_engine.atomic.temp_name` was for, or None if ``name`` is not one."""
    m = _TEMP.fullmatch(name)
    return m.group("target") if m else None


class FrameFiles:
    """Names and clean-up of ``folder/<prefix><index>.<ext>``.

    Parameters
    ----------
    folder : the output folder; prefix : file name prefix (e.g. ``"frame_"``);
    ext : extension without the dot (``"obj"``, ``"png"``); frame_count : frames the run will write.
    """

    def __init__(self, folder: str | Path, prefix: str, ext: str, frame_count: int):
        self.folder = Path(folder)
        self.prefix = prefix
        self.ext = ext
        self.width = frame_width(frame_count)
        stem = re.escape(prefix) + r"\d{4,}\." + re.escape(ext)
        self._frame = re.compile(stem)
        self._temp = re.compile(r"\." + stem + _TEMP_SUFFIX)

    def name(self, index: int) -> str:
        """File name of frame ``index``."""
        return f"{self.prefix}{int(index):0{self.width}d}.{self.ext}"

    def path(self, index: int) -> Path:
        return self.folder / self.name(index)

    def is_frame(self, name: str) -> bool:
        """Whether ``name`` is a frame file of this kind (any padding of 4 or more digits)."""
        return self._frame.fullmatch(name) is not None

    def remove_temp(self, extra: Iterable[str] = ()) -> list[Path]:
        """Delete temp files of frames, and of files matching the glob patterns ``extra`` (``"manifest.json"``,
        ``"*.pc2"``), that killed runs left; the paths removed. Call it at the start of a run, before writing.
        """
        extra = list(extra)

        def doomed(name: str) -> bool:
            if self._temp.fullmatch(name):
                return True
            target = temp_target(name)
            return target is not None and any(fnmatch.fnmatchcase(target, g) for g in extra)

        return self._remove(doomed)

    def remove_stale(self, keep: Iterable[str]) -> list[Path]:
        """Delete frame files that this run did not write (names not in ``keep``); the paths removed.

        Call it after a successful run, so an earlier, longer run leaves no frames behind.
        """
        keep = set(keep)
        return self._remove(lambda n: n not in keep and self.is_frame(n))

    def _remove(self, doomed) -> list[Path]:
        removed = []
        for path in self.folder.iterdir():
            if doomed(path.name) and path.is_file() and not path.is_symlink():
                path.unlink(missing_ok=True)
                removed.append(path)
        return removed
