"""A lighting preset: the lights, ambient and cavity darkening a renderer shades the head with."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, field_validator

from .appearance import Color
from .common import SCHEMA_VERSION, Strict

#: Linear-light RGB (a multiplier, may exceed 1).
LinearRGB = Annotated[
    tuple[Annotated[float, Field(ge=0)], Annotated[float, Field(ge=0)], Annotated[float, Field(ge=0)]],
    Field(description="linear-light RGB, >= 0"),
]
Direction = Annotated[tuple[float, float, float], Field(description="toward the light, view space: x right, y up, z toward the viewer")]


class Light(Strict):
    """A directional light: its colour x intensity reaches every surface facing ``direction``."""

    direction: Direction
    color: LinearRGB = (1.0, 1.0, 1.0)
    intensity: float = Field(1.0, ge=0)

    @field_validator("direction")
    @classmethod
    def _nonzero(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if math.hypot(*v) < 1e-9:
            raise ValueError("a light direction must be a non-zero vector")
        return v

    @property
    def unit_direction(self) -> tuple[float, float, float]:
        n = math.hypot(*self.direction)
        return tuple(c / n for c in self.direction)  # type: ignore[return-value]

    @property
    def radiance(self) -> tuple[float, float, float]:
        """Colour x intensity, linear RGB (what the shader multiplies the cosine by)."""
        return tuple(c * self.intensity for c in self.color)  # type: ignore[return-value]


class Lighting(Strict):
    """A lighting preset (``src/facs_engine/presets/lighting/*.yaml``, or a user's file).

    The shading model is the renderer's (Gouraud by default, the paper's): per vertex,
    ``kd x (ambient x occ + sum_lights radiance x max(N.L, 0) x occ²) + specular``, where the
    ambient is ``mix(ground, sky, (1 + N.y) / 2)`` and ``occ = mix(1, ao, occlusion)`` from the
    per-vertex cavity term.
    """

    schema_version: Literal[1] = SCHEMA_VERSION
    lighting: str = Field(pattern=r"^[a-z][a-z0-9_]*$", description="preset name")
    description: str = ""
    shading: Literal["gouraud", "phong"] = Field("gouraud", description="gouraud is the paper's model")
    key: Light
    fill: Light | None = None
    rim: Light | None = None
    sky: LinearRGB = Field(description="ambient from above (normals pointing up)")
    ground: LinearRGB = Field(description="ambient from below")
    occlusion: float = Field(1.0, ge=0, le=1, description="strength of the cavity darkening (ambient occlusion), 0 = none")
    occlusion_floor: dict[str, Annotated[float, Field(ge=0, le=1)]] = Field(
        default_factory=dict, description="part group -> least occlusion factor (eyes, teeth)"
    )
    specular: float = Field(1.0, ge=0, description="multiplier of every material's specular strength")
    background: Color = Field((158 / 255, 161 / 255, 166 / 255), description="sRGB background")
