"""Shared pieces of the data-file models: strict base model, vectors, lattice blocks."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

#: The one schema version this release reads and writes.
SCHEMA_VERSION = 1

Vec3 = Annotated[tuple[float, float, float], Field(description="[x, y, z] in face units (cm)")]
Unit = Literal["cm"]


class Strict(BaseModel):
    """Base of every data-file model: unknown keys are errors, values are immutable, numbers are finite
    (no ``.nan``/``.inf``). (Booleans given for numbers are refused by :func:`facs_engine.yamlio.validate`.)"""

    # defer_build: a model's validator is built when first used, so a command pays only for the kinds
    # of file it reads (``list aus`` builds no face, lighting or appearance model).
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, defer_build=True)


class Block(Strict):
    """A lattice block: rows i1..i2 and columns j1..j2, both inclusive, on the designed half."""

    rows: tuple[Annotated[int, Field(ge=0)], Annotated[int, Field(ge=0)]] = Field(
        description="[i1, i2], inclusive, layer indices counted from the crown down"
    )
    cols: tuple[Annotated[int, Field(ge=0)], Annotated[int, Field(ge=0)]] = Field(
        description="[j1, j2], inclusive, column 0 on the front midline"
    )

    @model_validator(mode="after")
    def _ordered(self) -> "Block":
        if self.rows[0] > self.rows[1]:
            raise ValueError(f"rows must be [first, last] with first <= last, got {list(self.rows)}")
        if self.cols[0] > self.cols[1]:
            raise ValueError(f"cols must be [first, last] with first <= last, got {list(self.cols)}")
        return self
