"""Checks of a face file that pydantic's structure cannot express, each located by a field path."""

from __future__ import annotations

from typing import Iterator

from pydantic import ValidationError

from .models.face import FaceRig
from .suggest import did_you_mean

Loc = tuple
Finding = tuple[Loc, str]


def _rows_to_check(rows: list, regular: bool) -> Iterator[tuple[int, list]]:
    """(index, row) of the rows that may break the midline / designed-side rule: all of them, or, for a
    regular lattice, only those a quick pass over the x coordinates flags (10^5 points in milliseconds)."""
    if not regular:
        yield from enumerate(rows)
        return
    for i, row in enumerate(rows):
        xs = [p[0] for p in row]
        if abs(xs[0]) > 1e-9 or abs(xs[-1]) > 1e-9 or min(xs[1:-1], default=1.0) <= 0:
            yield i, row


def face_findings(face: FaceRig, actuator_kinds: dict | None = None) -> Iterator[Finding]:
    """Yield (location, message) for every problem of a structurally valid face file."""
    lat = face.lattice
    m = len(lat.rows[0])
    regular = True
    for i, row in enumerate(lat.rows):
        if len(row) != m:
            regular = False
            yield ("lattice", "rows", i), f"row {i} has {len(row)} points; every layer needs m = {m} (as row 0)"
    if m < 3:
        yield ("lattice", "rows", 0), "a layer needs at least 3 points (two midline points and one side point)"
        return
    if abs(lat.crown[0]) > 1e-9:
        yield ("lattice", "crown", 0), f"the crown lies on the midline: x must be 0, got {lat.crown[0]:g}"
    for i, row in _rows_to_check(lat.rows, regular):
        for j, p in enumerate(row):
            if j in (0, len(row) - 1) and abs(p[0]) > 1e-9:
                yield ("lattice", "rows", i, j, 0), f"column {j} is a midline column: x must be 0, got {p[0]:g}"
            elif 0 < j < len(row) - 1 and p[0] <= 0:
                yield ("lattice", "rows", i, j, 0), f"the designed half lies at x > 0 (the face's left), got x = {p[0]:g}"
    if not regular:
        return
    n = len(lat.rows)
    for k, c in enumerate(lat.creases):
        if not 0 <= c < n:
            yield ("lattice", "creases", k), f"crease row {c} is outside rows 0..{n - 1}"
    for name, lm in face.landmarks.items():
        if lm.row >= n:
            yield ("landmarks", name, "row"), f"row {lm.row} is outside rows 0..{n - 1}"
        if lm.col >= m:
            yield ("landmarks", name, "col"), f"col {lm.col} is outside cols 0..{m - 1}"

    def block(loc: Loc, b) -> Iterator[Finding]:
        if b.rows[1] >= n:
            yield loc + ("rows", 1), f"row {b.rows[1]} is outside rows 0..{n - 1}"
        if b.cols[1] >= m:
            yield loc + ("cols", 1), f"col {b.cols[1]} is outside cols 0..{m - 1}"

    if face.jaw is not None:
        yield from block(("jaw", "block"), face.jaw.block)
        lc = face.jaw.lip_corner
        if lc is not None and lc.rows[1] >= n:
            yield ("jaw", "lip_corner", "rows", 1), f"row {lc.rows[1]} is outside rows 0..{n - 1}"
    for name, blocks in face.skin_materials.items():
        for k, b in enumerate(blocks):
            yield from block(("skin_materials", name, k), b)
    if face.appearance is not None:
        from .models.appearance import appearance_findings

        u_max = lat.col_params[-1] if lat.col_params else m - 1
        yield from appearance_findings(face.appearance, u_max, lat.row_params[-1] if lat.row_params else n - 1)
    for name, mu in face.muscles.items():
        yield from block(("muscles", name, "block"), mu.block)
        if actuator_kinds is not None:
            if mu.kind not in actuator_kinds:
                yield ("muscles", name, "kind"), f"unknown actuator kind {mu.kind!r}" + did_you_mean(mu.kind, actuator_kinds)
                continue
            try:
                actuator_kinds[mu.kind].cls().parse_params(mu.params)
            except ValidationError as exc:
                for e in exc.errors():
                    yield ("muscles", name, "params", *e["loc"]), e["msg"]
            except ValueError as exc:
                yield ("muscles", name, "params"), str(exc)
