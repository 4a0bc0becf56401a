"""Name tables between facs-engine's AUs and other face-animation conventions (``au_library/mappings/``).

``arkit52()``: Apple ARKit's 52 blendshapes -> AU intensities. Schema (``schema_version: 1``)::

    mapping:  {browInnerUp: {AU1: 1.0}, browDownLeft: {L4: 1.0}, ...}   # shape -> AU intensities at full shape
    unmapped: {cheekPuff: "why no AU", ...}                              # shapes with no AU

The tables are not library items (no ``face:``/``au:`` key), so the library loader skips the folder.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from pydantic import BaseModel, ConfigDict

from .intensity import AURef, parse_au_ref
from .yamlio import read_document, validate

MAPPINGS_FOLDER = "mappings"


class _Table(BaseModel):
    model_config = ConfigDict(extra="forbid")

    schema_version: int
    mapping: dict[str, dict[str, float]]
    unmapped: dict[str, str] = {}


@dataclass(frozen=True)
class NameTable:
    """shapes : shape name -> {AURef: intensity}; unmapped : shape name -> reason; ``names`` in file order."""

    shapes: dict[str, dict[AURef, float]]
    unmapped: dict[str, str]

    @property
    def names(self) -> list[str]:
        return sorted([*self.shapes, *self.unmapped])


@functools.cache
def arkit52() -> NameTable:
    """The ARKit-52 table (``au_library/mappings/arkit52.yaml``); a bad file raises a located DataError."""
    from .library import shipped_library_path

    doc = read_document(shipped_library_path() / MAPPINGS_FOLDER / "arkit52.yaml")
    table = validate(doc, _Table)
    shapes = {name: {parse_au_ref(k)[0]: v for k, v in aus.items()} for name, aus in table.mapping.items()}
    return NameTable(shapes, dict(table.unmapped))
