"""What a render looks like: one pydantic model shared by the headless and viewer back ends.

:class:`RenderSettings` holds the fields both back ends take (size, camera, shading, anti-aliasing,
background, lighting, occlusion, wireframe); each back end's ``Options`` extends it with its own
(files for ``headless``, the window for ``viewer``) and hands ``options.render_settings()`` to the
:class:`~facs_engine_plugins.gl.scene.SceneRenderer`.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from facs_engine.errors import FacsError
from facs_engine.lighting import DEFAULT_LIGHTING, load_lighting
from facs_engine.models.lighting import Lighting

from .color import parse_color

SHADINGS = ("gouraud", "phong")

CameraName = Literal["front", "top", "side", "perspective", "four"]


class RenderSettings(BaseModel):
    """The look of a render; ``width`` x ``height`` is the image (the viewer: the window) in pixels."""

    model_config = ConfigDict(extra="forbid")

    width: int = Field(640, ge=1, le=8192, description="image width, pixels")
    height: int = Field(480, ge=1, le=8192, description="image height, pixels")
    camera: CameraName = Field("front", description="the paper's views, or 'four' for all four in a 2x2 layout")
    shading: Literal["gouraud", "phong"] | None = Field(
        None, description="per-vertex (the paper's) or per-pixel lighting; default: the lighting preset's (gouraud)"
    )
    aa: Literal["fxaa", "msaa", "none"] = Field(
        "fxaa",
        description="anti-aliasing: a post-process pass (fast on a CPU rasteriser; with supersample > 1, "
        "MSAA as for msaa), multisampling, or none",
    )
    samples: int = Field(4, ge=0, le=16, description="MSAA samples per pixel with aa=msaa (0 or 1: none)")
    supersample: int = Field(1, ge=1, le=4, description="render at N x the size and box-filter down")
    background: str | None = Field(
        None, description="background colour, sRGB: '#rrggbb' or 'r,g,b'; default: the lighting preset's"
    )
    lighting: str = Field(
        DEFAULT_LIGHTING,
        description="lighting preset (default: symmetric, keeps neutral neutral; lab: flat, for stimuli; studio) or a preset .yaml file",
    )
    occlusion: float = Field(1.0, ge=0.0, le=1.0, description="cavity darkening (mouth, nostrils), x the preset's strength")
    appearance: bool = Field(True, description="the face's colour map and wrinkles (false: the per-part materials)")
    wireframe: bool = Field(False, description="overlay the mesh's edges")

    @field_validator("background", mode="before")
    @classmethod
    def _color(cls, v):
        if v is None:
            return v
        if not isinstance(v, str):  # a grey level or an (r, g, b): keep the model's type a string
            v = ",".join(str(float(x)) for x in (v if isinstance(v, (list, tuple)) else [v]))
        try:
            parse_color(v)
        except FacsError as exc:
            raise ValueError(str(exc)) from None
        return v

    @field_validator("lighting")
    @classmethod
    def _lighting(cls, v: str) -> str:
        try:
            load_lighting(v)
        except FacsError as exc:
            raise ValueError(str(exc)) from None
        return v

    @property
    def lighting_preset(self) -> Lighting:
        """The lighting preset (read from its file each time: a renderer asks once)."""
        return load_lighting(self.lighting)

    @property
    def background_rgb(self) -> tuple[float, float, float]:
        """The background, sRGB 0..1 (the lighting preset's unless set)."""
        if self.background is None:
            return tuple(float(c) for c in self.lighting_preset.background)  # type: ignore[return-value]
        return parse_color(self.background)

    def render_settings(self) -> "RenderSettings":
        """Just the render fields (a back end's Options extend this model with their own)."""
        return RenderSettings.model_validate({k: getattr(self, k) for k in RenderSettings.model_fields})

    def with_(self, **changes) -> "RenderSettings":
        """A validated copy with ``changes``."""
        return type(self).model_validate({**self.model_dump(), **changes})
