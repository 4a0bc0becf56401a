"""A numeric fast path for YAML data files: lattice rows written one per line, read by numpy.

A refined face holds 10^5 points as lines ``- [[x, y, z], [x, y, z], ...]`` under a ``rows:`` key
(the shape :mod:`facs_engine.subdivision_cli` writes and the shipped faces use). The YAML parser and
its constructor spend about 20 µs per number on them; this module finds such blocks in the text,
checks every line against a strict grammar and parses the numbers with numpy (a 2.6 MB face: 0.2 s
instead of 10 s). The YAML parser then reads the text with each block cut down to a placeholder
scalar, and the caller puts the arrays back where the placeholders landed.

The grammar is a subset of YAML's on which YAML and numpy read the same numbers: plain decimal
numbers (``-1``, ``0.25``, ``1e-05``, ``.5``, ``2.``; no ``_``, ``0x``, ``.inf``, ``.nan``, tags,
anchors or quotes), one flow list of 3-number points per line, full-line comments and blank lines
between rows. Anything else (a row over two lines, a point of two numbers, rows of different
lengths, a negative integer zero ``-0``, which YAML reads as the integer 0) leaves the block to YAML,
whose values and errors are the reference. :meth:`PointBlock.locate` gives the same positions as
the YAML round-trip tree, so problems inside a block are still reported at their line and column.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy is imported when a block is found: `list aus` reads AU files through here
    import numpy as np

#: A number both YAML 1.2 (ruamel.yaml) and numpy read alike: an int, or a float with a dot or an
#: exponent (a leading-dot float only with a signed exponent, as ruamel's resolver wants).
NUMBER = r"[-+]?(?:[0-9]+(?:\.[0-9]*)?(?:[eE][-+]?[0-9]+)?|\.[0-9]+(?:[eE][-+][0-9]+)?)"
_POINT = rf"\[ *{NUMBER} *, *{NUMBER} *, *{NUMBER} *\]"
#: One row: ``- [[x, y, z], ...]`` with an optional trailing comment (groups: the indent, the list).
_ROW = re.compile(rf"( *)- *(\[ *{_POINT}(?: *, *{_POINT})* *\]) *(?:#.*)?")
_NUMBER = re.compile(NUMBER)
#: YAML reads ``-0`` as the integer 0, numpy as -0.0: such a block is left to YAML.
_NEGATIVE_INT_ZERO = re.compile(r"-0+(?![0-9.eE])")
_SKIP = re.compile(r" *(?:#.*)?")  # a blank or comment-only line
_BRACKETS = str.maketrans("[],", "   ")
PLACEHOLDER = "facs_engine_point_block_"


@dataclass(frozen=True)
class PointBlock:
    """One block of rows: ``array`` (n, m, 3) float64 and where each row's line is (0-based)."""

    key: str
    key_line: int
    row_lines: tuple[int, ...]
    rows_text: tuple[str, ...]
    array: "np.ndarray"

    def locate(self, rest: tuple) -> tuple[int, int, int]:
        """1-based (line, col) of ``rest`` = (row, point, coordinate) or a prefix of it inside the
        block, and how many parts of ``rest`` it used; positions as the YAML round-trip tree's."""
        first = self.rows_text[0]
        line, col = self.row_lines[0] + 1, first.index("-") + 1  # the block itself: its first dash
        if not rest or not _is_index(rest[0], len(self.row_lines)):
            return line, col, 0
        i = rest[0]
        text = self.rows_text[i]
        line = self.row_lines[i] + 1
        opens = [k for k, c in enumerate(text) if c == "["]
        col = opens[0] + 1
        if len(rest) < 2 or not _is_index(rest[1], self.array.shape[1]):
            return line, col, 1
        j = rest[1]
        start = opens[j + 1]
        col = start + 1
        if len(rest) < 3 or not _is_index(rest[2], 3):
            return line, col, 2
        numbers = list(_NUMBER.finditer(text, start, text.index("]", start)))
        return line, numbers[rest[2]].start() + 1, 3


def _is_index(part, size: int) -> bool:
    return isinstance(part, int) and not isinstance(part, bool) and 0 <= part < size


def cut_point_blocks(text: str, keys: frozenset[str] | set[str]) -> tuple[str, dict[str, PointBlock]]:
    """``text`` with every block of rows under one of ``keys`` replaced by a placeholder scalar, and
    placeholder -> :class:`PointBlock`. Lines keep their numbers (cut lines become blank)."""
    if not keys or text.startswith("%") or "\n%" in text:  # a %YAML directive may change how numbers read
        return text, {}
    key_line = re.compile(rf"( *)({'|'.join(map(re.escape, sorted(keys)))}): *(?:#.*)?")
    lines = text.split("\n")
    blocks: dict[str, PointBlock] = {}
    k = 0
    while k < len(lines):
        head = key_line.fullmatch(lines[k])
        if head is None or _in_flow(lines[:k]):
            k += 1
            continue
        block, end = _read_block(lines, k, len(head.group(1)), head.group(2))
        if block is None:
            k += 1
            continue
        name = f"{PLACEHOLDER}{len(blocks)}"
        if name in text:
            return text, {}
        blocks[name] = block
        lines[k] = f"{head.group(1)}{head.group(2)}: {name}"
        for r in range(k + 1, end):
            lines[r] = ""
        k = end
    return ("\n".join(lines), blocks) if blocks else (text, {})


_QUOTED = re.compile(r'"(?:[^"\\]|\\.)*"|\'(?:[^\']|\'\')*\'')
_COMMENT = re.compile(r"(?:^|\s)#.*")


def _in_flow(before: list[str]) -> bool:
    """Whether brackets opened on the lines before are still open (a key inside ``{...}`` or ``[...]``,
    where YAML allows no block sequence: such a file is YAML's to refuse). Quoted text and comments
    are skipped; brackets inside block scalars may make this say True, which only costs speed."""
    depth = 0
    for line in before:
        if "[" in line or "{" in line or "]" in line or "}" in line:
            bare = _COMMENT.sub("", _QUOTED.sub("", line))
            depth += bare.count("[") + bare.count("{") - bare.count("]") - bare.count("}")
    return depth != 0


def _read_block(lines: list[str], k: int, indent: int, key: str) -> tuple[PointBlock | None, int]:
    """The block of rows after the key on line ``k`` and the line after it, or (None, k)."""
    rows: list[int] = []
    flows: list[str] = []
    row_indent = None
    r = k + 1
    while r < len(lines):
        line = lines[r]
        m = _ROW.fullmatch(line)
        if m is not None and (row_indent is None or len(m.group(1)) == row_indent):
            row_indent = len(m.group(1))
            if row_indent < indent:
                return None, k
            rows.append(r)
            flows.append(m.group(2))
        elif not _SKIP.fullmatch(line):
            break
        r += 1
    if not rows:
        return None, k
    # The value must end here: the next line is less indented (or, for rows at the key's indent, is
    # not another item), so nothing of the sequence is left for YAML to read.
    if r < len(lines):
        nxt = lines[r]
        lead = len(nxt) - len(nxt.lstrip(" "))
        if lead > indent or (lead == row_indent and nxt.lstrip(" ").startswith("-")):
            return None, k
    texts = tuple(lines[i] for i in rows)
    counts = {f.count("[") - 1 for f in flows}
    if len(counts) != 1:
        return None, k  # rows of different lengths: YAML and the checks report them
    m_points = counts.pop()
    import numpy as np

    body = " ".join(flows)
    if _NEGATIVE_INT_ZERO.search(body):
        return None, k
    values = np.fromstring(body.translate(_BRACKETS), dtype=np.float64, sep=" ")
    if values.size != len(rows) * m_points * 3:  # pragma: no cover - the grammar makes this impossible
        return None, k
    values.flags.writeable = False
    end = rows[-1] + 1
    return PointBlock(key, k, tuple(rows), texts, values.reshape(len(rows), m_points, 3)), end
