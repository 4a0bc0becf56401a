"""User-facing errors. A user error prints one line per problem and exits non-zero; a bug raises."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


class FacsError(Exception):
    """A user error: bad input, a missing name, a path that cannot be written, a back end that cannot
    run. The CLI prints it as one line (no traceback) and exits with status 2; anything else that
    escapes is a bug, reported as one (status 70)."""

    exit_code = 2


class CompileError(FacsError):
    """A face that validates but cannot be compiled into a rig; ``loc`` is the field it comes from
    (e.g. ``("muscles", "orbicularis_oris", "params")``) so ``validate`` can locate it."""

    def __init__(self, message: str, loc: tuple = ()):
        super().__init__(message)
        self.loc = loc


@dataclass(frozen=True)
class Problem:
    """One located problem in a data file: ``path:line:col: field.path: message`` (line, col 1-based)."""

    path: str
    line: int
    col: int
    field: str
    message: str

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}:{self.col}"
        return f"{where}: {self.field}: {self.message}" if self.field else f"{where}: {self.message}"


class DataError(FacsError):
    """One or more problems in data files (exit status 2)."""

    exit_code = 2

    def __init__(self, problems: list[Problem]):
        self.problems = sorted(problems, key=lambda p: (p.path, p.line, p.col))
        super().__init__("\n".join(str(p) for p in self.problems))

    @classmethod
    def single(cls, path: str | Path, message: str, line: int = 1, col: int = 1, field: str = "") -> "DataError":
        return cls([Problem(str(path), line, col, field, message)])
