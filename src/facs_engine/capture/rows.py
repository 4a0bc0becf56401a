"""Reading the rows of a table file (CSV or JSON Lines) into numeric columns, with located problems.

Only the columns a reader asks for are converted (an OpenFace file has ~700, a reader needs ~40), so a
10-minute recording reads in well under a second. A bad cell never ends the file: it becomes NaN, its
row is flagged, and the problem is recorded as ``path:line:col: column 'AU01_r': not a number ('x')``.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import DataError, FacsError, Problem
from ..intensity import LETTERS
from .table import TableReport


@dataclass
class Columns:
    """Numeric columns of the kept rows.

    data : name -> (R,) float64 (NaN where a cell was empty or bad); bad : (R,) bool, a cell was not a
    number; lines : (R,) int, 1-based line of each row; text : name -> list of the raw cells (text columns).
    """

    data: dict[str, np.ndarray]
    bad: np.ndarray
    lines: np.ndarray
    text: dict[str, list[str]]


class TableFile:
    """A table file's header and rows, split once; ``columns()`` converts what a reader needs."""

    def __init__(self, path: str | Path):
        self.path = str(path)
        p = Path(path)
        if not p.is_file():
            raise FacsError(f"{path}: no such file")
        try:
            text = p.read_text(encoding="utf-8-sig")
        except UnicodeDecodeError as exc:
            raise DataError.single(path, f"not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None
        self.json_lines = p.suffix.lower() in (".jsonl", ".ndjson", ".json")
        if self.json_lines:
            self._records = _json_records(self.path, text)
            keys: dict[str, None] = {}
            for _, rec in self._records:
                keys.update(dict.fromkeys(rec))
            self.header = list(keys)
        else:
            self._lines = text.split("\n")  # faster than splitlines(); a trailing \r is whitespace to float()
            first = next((i for i, line in enumerate(self._lines) if line.strip()), None)
            if first is None:
                raise DataError.single(path, "empty file: no header row")
            self._first = first
            # OpenFace writes ", " between names ("frame, face_id, timestamp"); other tools do not.
            self.header = [h.strip() for h in next(csv.reader([self._lines[first]]))]
        dup = sorted({h for h in self.header if self.header.count(h) > 1})
        if dup:
            raise DataError.single(path, f"header names column(s) twice: {', '.join(dup)}")

    def columns(
        self, numeric: list[str], report: TableReport, text: list[str] = (), strict: bool = False, letters: bool = False
    ) -> Columns:
        """Convert the ``numeric`` columns to float64 and collect the ``text`` columns; rows with the
        wrong number of cells are dropped (counted in ``report``). ``letters``: a FACS letter A-E is a number."""
        if self.json_lines:
            return self._json_columns(numeric, report, list(text), strict, letters)
        index = {h: i for i, h in enumerate(self.header)}
        wanted = list(numeric) + list(text)
        n_cols = len(self.header)
        split = _Splitter([index[n] for n in wanted], n_cols)
        cells: list[tuple] = []
        lines: list[int] = []
        for k in range(self._first + 1, len(self._lines)):
            line = self._lines[k]
            if not line.strip():
                continue
            report.rows += 1
            count = line.count(",") + 1
            if count == n_cols:
                cells.append(split(line))
                lines.append(k + 1)
                continue
            if '"' in line:  # quoted cells with commas: the slow, exact way
                parts = next(csv.reader([line]))
                if len(parts) == n_cols:
                    cells.append(tuple(parts[i] for i in split.indices))
                    lines.append(k + 1)
                    continue
                count = len(parts)
            report.dropped += 1
            report.add(Problem(self.path, k + 1, 1, "", f"{count} cell(s), the header has {n_cols}: row dropped"))
        R = len(cells)
        bad = np.zeros(R, dtype=bool)
        data: dict[str, np.ndarray] = {}
        by_col = list(zip(*cells)) if cells else [()] * len(wanted)
        for j, name in enumerate(numeric):
            data[name] = self._floats(name, by_col[j], lines, bad, report, strict, letters)
        texts = {name: [c.strip() for c in by_col[len(numeric) + j]] for j, name in enumerate(text)}
        return Columns(data, bad, np.asarray(lines, dtype=np.int64), texts)

    def _floats(self, name, raw, lines, bad, report, strict, letters) -> np.ndarray:
        try:
            return np.asarray(raw, dtype=np.float64) if raw else np.zeros(0)
        except ValueError:
            pass
        out = np.empty(len(raw))
        col = self.header.index(name)
        for r, cell in enumerate(raw):
            s = cell.strip()
            try:
                out[r] = float(s) if s else np.nan
            except ValueError:
                if letters and s.upper() in LETTERS:
                    out[r] = LETTERS[s.upper()]
                    continue
                out[r] = np.nan
                bad[r] = True
                line = self._lines[lines[r] - 1]
                problem = Problem(self.path, lines[r], _cell_col(line, col), f"column {name!r}", f"not a number ({s[:20]!r})")
                if strict:
                    raise DataError([problem]) from None
                report.add(problem)
        return out

    def _json_columns(self, numeric, report, text, strict, letters) -> Columns:
        R = len(self._records)
        report.rows += R
        data = {n: np.full(R, np.nan) for n in numeric}
        texts: dict[str, list[str]] = {n: [""] * R for n in text}
        bad = np.zeros(R, dtype=bool)
        for r, (line, rec) in enumerate(self._records):
            for n in numeric:
                v = rec.get(n)
                if v is None:
                    continue
                if isinstance(v, (int, float)) and not isinstance(v, bool):
                    data[n][r] = float(v)
                elif letters and isinstance(v, str) and v.strip().upper() in LETTERS:
                    data[n][r] = LETTERS[v.strip().upper()]
                else:
                    bad[r] = True
                    problem = Problem(self.path, line, 1, f"column {n!r}", f"not a number ({v!r})")
                    if strict:
                        raise DataError([problem])
                    report.add(problem)
            for n in text:
                if n in rec:
                    texts[n][r] = str(rec[n])
        lines = np.array([line for line, _ in self._records], dtype=np.int64)
        return Columns(data, bad, lines, texts)


class _Splitter:
    """Picks cells ``indices`` out of a comma-separated line of ``n`` cells without splitting all of it:
    the leading cells by ``split`` up to the last one wanted, the trailing by ``rsplit`` (an OpenFace
    row has ~700 cells; the AUs are its last ~35, pose and gaze within its first half)."""

    def __init__(self, indices: list[int], n: int):
        self.indices = indices
        head = [i for i in indices if i < n // 2]
        tail = [i for i in indices if i >= n // 2]
        self.head_split = max(head) + 1 if head else 0
        self.tail_split = n - min(tail) if tail else 0
        # Where each wanted cell lands: ("h", position in the split) or ("t", position in the rsplit).
        self.where = [(True, i) if i < n // 2 else (False, 1 + i - (n - self.tail_split)) for i in indices]

    def __call__(self, line: str) -> tuple:
        h = line.split(",", self.head_split) if self.head_split else ()
        t = line.rsplit(",", self.tail_split) if self.tail_split else ()
        return tuple(h[j] if is_head else t[j] for is_head, j in self.where)


def _cell_col(line: str, index: int) -> int:
    """1-based character column where cell ``index`` starts (comma-separated, unquoted)."""
    pos = 0
    for _ in range(index):
        pos = line.index(",", pos) + 1
    while pos < len(line) and line[pos] == " ":  # OpenFace's ", " separators
        pos += 1
    return pos + 1


def _json_records(path: str, text: str) -> list[tuple[int, dict]]:
    """(line, object) of a JSON Lines file, or of a JSON array (or ``{"frames": [...]}``) of objects."""
    stripped = text.lstrip()
    if stripped.startswith(("[", "{")) and not _is_json_lines(stripped):
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as exc:
            raise DataError.single(path, f"not JSON: {exc.msg}", exc.lineno, exc.colno) from None
        items = doc.get("frames") if isinstance(doc, dict) else doc
        if not isinstance(items, list) or not all(isinstance(x, dict) for x in items):
            raise DataError.single(path, "expected a list of objects (or {\"frames\": [...]})")
        return [(1, x) for x in items]
    out = []
    for k, line in enumerate(text.splitlines()):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError as exc:
            raise DataError.single(path, f"not JSON: {exc.msg}", k + 1, exc.colno) from None
        if not isinstance(rec, dict):
            raise DataError.single(path, f"expected an object, got {type(rec).__name__}", k + 1)
        out.append((k + 1, rec))
    if not out:
        raise DataError.single(path, "empty file: no records")
    return out


def _is_json_lines(text: str) -> bool:
    first = text.split("\n", 1)[0].strip()
    try:
        return isinstance(json.loads(first), dict) and "\n" in text.strip()
    except json.JSONDecodeError:
        return False


def usable_times(times: np.ndarray, lines: np.ndarray, path: str, report: TableReport, column: str) -> np.ndarray:
    """(R,) bool: rows with a finite time after every earlier kept time (the others are dropped)."""
    keep = np.isfinite(times)
    last = -np.inf
    for r in np.flatnonzero(keep):
        if times[r] <= last:
            keep[r] = False
            report.add(Problem(path, int(lines[r]), 1, f"column {column!r}", f"{times[r]:g} s is not after {last:g} s: row dropped"))
        else:
            last = times[r]
    report.dropped += int(np.count_nonzero(~keep))
    return keep
