"""Name tables from other rigs to this library's AUs: ARKit's 52 blendshapes (``au_library/mappings/``).

A shape at value v (0..1) adds ``v * weight`` to each AU it maps to; the readers sum the shapes per AU
and clip to 1. The glTF export uses the same table for ARKit-named morph targets.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from .intensity import AURef, parse_au_ref

#: ARKit's blendshape names (ARFaceAnchor.BlendShapeLocation), in Apple's documented groups.
ARKIT52: tuple[str, ...] = (
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft", "eyeSquintLeft",
    "eyeWideLeft", "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight", "eyeLookOutRight", "eyeLookUpRight",
    "eyeSquintRight", "eyeWideRight", "jawForward", "jawLeft", "jawRight", "jawOpen", "mouthClose",
    "mouthFunnel", "mouthPucker", "mouthLeft", "mouthRight", "mouthSmileLeft", "mouthSmileRight",
    "mouthFrownLeft", "mouthFrownRight", "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft",
    "mouthStretchRight", "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
    "mouthPressLeft", "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
    "cheekPuff", "cheekSquintLeft", "cheekSquintRight", "noseSneerLeft", "noseSneerRight", "tongueOut",
)  # fmt: skip


class ShapeMapping(BaseModel):
    """A mapping file: ``{schema_version: 1, mapping: {shape: {AU: weight}}, unmapped: {shape: reason}}``."""

    model_config = ConfigDict(extra="forbid")

    schema_version: int = Field(1, ge=1, le=1)
    mapping: dict[str, dict[str, float]]
    unmapped: dict[str, str] = Field(default_factory=dict)

    @field_validator("mapping")
    @classmethod
    def _weights(cls, v: dict[str, dict[str, float]]) -> dict[str, dict[str, float]]:
        for shape, aus in v.items():
            if not aus:
                raise ValueError(f"{shape}: maps to no AU (list it under 'unmapped' with a reason)")
            for key, w in aus.items():
                try:
                    _, letter = parse_au_ref(key)
                except ValueError as exc:
                    raise ValueError(f"{shape}: {exc}") from None
                if letter is not None:
                    raise ValueError(f"{shape}: {key!r}: give the weight as a number, not a letter")
                if not 0.0 < w <= 1.0:
                    raise ValueError(f"{shape}: {key}: weight {w:g} is outside (0, 1]")
        return v

    @model_validator(mode="after")
    def _disjoint(self) -> "ShapeMapping":
        both = sorted(set(self.mapping) & set(self.unmapped))
        if both:
            raise ValueError(f"shape(s) both mapped and unmapped: {', '.join(both)}")
        return self

    def weights(self) -> dict[str, dict[AURef, float]]:
        """shape -> {AURef: weight}."""
        return {s: {parse_au_ref(k)[0]: w for k, w in aus.items()} for s, aus in self.mapping.items()}

    @property
    def shapes(self) -> dict[str, dict[AURef, float]]:
        """The mapped shapes as :meth:`weights` (what an exporter names its targets after)."""
        return self.weights()

    @property
    def names(self) -> list[str]:
        """Every shape name, mapped or not, sorted (an export writes a target for each)."""
        return sorted([*self.mapping, *self.unmapped])


def mapping_path(name: str) -> Path:
    from .library import shipped_library_path

    return shipped_library_path() / "mappings" / f"{name}.yaml"


def load_mapping(path: str | Path) -> ShapeMapping:
    """A mapping file, validated; problems are located ``path:line:col: field: message``."""
    from .yamlio import read_document, validate

    return validate(read_document(Path(path)), ShapeMapping)


@lru_cache(maxsize=None)
def arkit52() -> ShapeMapping:
    """The shipped ARKit table; every one of the 52 names is either mapped or listed as unmapped."""
    m = load_mapping(mapping_path("arkit52"))
    missing = [n for n in ARKIT52 if n not in m.mapping and n not in m.unmapped]
    extra = [n for n in [*m.mapping, *m.unmapped] if n not in ARKIT52]
    if missing or extra:  # the shipped file is data the package owns: a mismatch is a bug
        raise AssertionError(f"arkit52.yaml: missing {missing}, not ARKit names {extra}")
    return m
