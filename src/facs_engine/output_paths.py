"""Output paths checked before any work starts, so a render or a write that cannot succeed is refused
with one line instead of failing half-way (or with a traceback) once files are being written."""

from __future__ import annotations

import os
from pathlib import Path

from .errors import FacsError


def check_output_folder(folder: str | Path, what: str = "--out") -> Path:
    """``folder`` if files can be written into it: an existing writable folder, or a path whose nearest
    existing ancestor is a writable folder (it will be created). Raises FacsError otherwise."""
    folder = Path(folder)
    if folder.exists():
        if not folder.is_dir():
            raise FacsError(f"{what} {folder}: exists and is not a folder")
        _writable(folder, what, folder)
        return folder
    _writable(_nearest_existing(folder, what), what, folder)
    return folder


def check_output_file(path: str | Path, what: str = "--out") -> Path:
    """``path`` if a file can be written there (atomically, beside it): not a folder, its folder
    writable or creatable. Raises FacsError otherwise."""
    path = Path(path)
    if path.is_dir():
        raise FacsError(f"{what} {path}: is a folder; give a file name")
    if path.exists() and not path.is_file():
        raise FacsError(f"{what} {path}: exists and is not a regular file")
    parent = path.parent if str(path.parent) else Path(".")
    if parent.exists():
        if not parent.is_dir():
            raise FacsError(f"{what} {path}: {parent} is not a folder")
        _writable(parent, what, path)
    else:
        _writable(_nearest_existing(parent, what), what, path)
    return path


def _nearest_existing(path: Path, what: str) -> Path:
    for parent in path.absolute().parents:
        if parent.exists():
            if not parent.is_dir():
                raise FacsError(f"{what} {path}: {parent} is a file, not a folder")
            return parent
    return Path("/")


def _writable(folder: Path, what: str, target: Path) -> None:
    # os.access answers for the real user, which is who writes; root passes except on read-only mounts,
    # which the write itself then reports (the CLI turns that OSError into one line too).
    if not os.access(folder, os.W_OK | os.X_OK):
        where = "" if folder == target else f" ({folder} is not writable)"
        raise FacsError(f"{what} {target}: permission denied{where}")
