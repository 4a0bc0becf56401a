"""The face file's ``appearance``: colour layers and wrinkle regions painted over the lattice's (u, v).

Coordinates: ``u`` is the design column (0 on the front midline, growing round the designed half to
the back midline), ``v`` the design row (0 the first layer below the crown, growing down). Fractions
are fine: (2.5, 30.25) lies between columns 2 and 3, a quarter of the way from row 30 to 31. Both
halves share the maps (:mod:`facs_engine.uv`): paint the designed half; a one-sided AU's wrinkles
differ between the sides through their weights, not the maps. Because
subdivision keeps every point's design coordinate (``Lattice.row_params``), a map painted here covers
the same skin before and after refinement, and on any face whose rows and columns play the same roles.
See docs/appearance.md.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, StringConstraints, field_validator, model_validator

from .common import Strict

#: Layer and wrinkle-region names: lower_snake_case (the .L/.R halves are added by the engine).
RegionName = Annotated[str, StringConstraints(pattern=r"^[a-z][a-z0-9_]*$")]

UV = Annotated[tuple[float, float], Field(description="[u, v]: design column (signed), design row")]
Color = Annotated[
    tuple[Annotated[float, Field(ge=0, le=1)], Annotated[float, Field(ge=0, le=1)], Annotated[float, Field(ge=0, le=1)]],
    Field(description="sRGB colour, each channel 0..1"),
]
Cells = Annotated[float, Field(gt=0, description="a length in lattice cells (u or v units)")]


def _profile(values: float | list[float], n_points: int, what: str) -> None:
    if isinstance(values, list) and len(values) not in (1, n_points):
        raise ValueError(f"{what} lists {len(values)} values; give one, or one per point ({n_points})")


# -- shapes (coverage 0..1 over (u, v)) ------------------------------------------------------------------
class Outline(Strict):
    """A closed soft-edged shape: a polygon, or (``smooth``) the closed Catmull-Rom curve through its points.

    An outline whose first and last points lie on u = 0 is closed through its mirror image (one
    shape across the midline, with no edge on it: the lips).
    """

    kind: Literal["outline"]
    points: list[UV] = Field(min_length=3)
    smooth: bool = Field(True, description="round the polygon into a curve through its points")
    softness: Cells = Field(0.3, description="width of the soft edge (coverage 0 -> 1), cells")


class Band(Strict):
    """A stroke along an open curve through ``points``: ``width`` (full width, cells) and ``density``
    (coverage 0..1) are one value or one per point, interpolated along the curve (the eyebrow)."""

    kind: Literal["band"]
    points: list[UV] = Field(min_length=2)
    width: Cells | list[Cells] = 0.5
    density: Annotated[float, Field(ge=0, le=1)] | list[Annotated[float, Field(ge=0, le=1)]] = 1.0
    smooth: bool = True
    softness: Cells = 0.2

    @model_validator(mode="after")
    def _profiles(self) -> "Band":
        _profile(self.width, len(self.points), "width")
        _profile(self.density, len(self.points), "density")
        return self


class Blob(Strict):
    """A gaussian spot: coverage exp(-r²/2) with radii ``sigma`` (u, v) turned by ``angle_deg``."""

    kind: Literal["blob"]
    center: UV
    sigma: tuple[Cells, Cells]
    angle_deg: float = 0.0


Shape = Annotated[Outline | Band | Blob, Field(discriminator="kind")]


class ColorLayer(Strict):
    """One paint layer: ``color`` laid over the layers below with coverage x ``opacity`` x ``fade``."""

    color: Color
    shape: Shape
    opacity: float = Field(1.0, ge=0, le=1)
    blend: Literal["normal", "multiply"] = Field(
        "normal", description="normal: mix toward the colour; multiply: darken/tint by it (a multiplied colour)"
    )
    fade: list[tuple[Annotated[float, Field(ge=0)], Annotated[float, Field(ge=0, le=1)]]] = Field(
        default_factory=list,
        description="[[u, weight], ...] with u increasing: opacity multiplier, smoothstepped between the points "
        "(tapers the lip corners); empty: 1 everywhere",
    )

    @field_validator("fade")
    @classmethod
    def _increasing(cls, v: list) -> list:
        us = [p[0] for p in v]
        if any(b <= a for a, b in zip(us, us[1:])):
            raise ValueError("fade points need increasing u")
        return v


# -- wrinkle patterns (groove profile 0..1 over (u, v)) ----------------------------------------------------
class Lines(Strict):
    """Parallel grooves (forehead lines; with ``count``, a few furrows). The lines run along
    ``angle_deg`` (0: along u, horizontal; 90: along v, vertical) through ``origin``, ``spacing``
    apart; ``bend`` bows them (offset across = bend x (distance along)², cells⁻¹)."""

    kind: Literal["lines"]
    origin: UV
    angle_deg: float = 0.0
    spacing: Cells
    width: Cells = Field(description="groove half-width (gaussian sigma), cells")
    count: int | None = Field(None, ge=1, description="only this many lines, centred on the origin; none: as many as the area holds")
    bend: float = 0.0


class Radial(Strict):
    """Grooves radiating from ``center`` between radii ``inner`` and ``outer`` at ``count`` angles
    spread over ``angles_deg`` (0 = +u, 90 = +v, i.e. down): crow's feet."""

    kind: Literal["radial"]
    center: UV
    angles_deg: tuple[float, float]
    count: int = Field(ge=1)
    inner: float = Field(ge=0)
    outer: Cells
    width: Cells

    @model_validator(mode="after")
    def _radii(self) -> "Radial":
        if not self.inner < self.outer:
            raise ValueError(f"need inner < outer, got inner {self.inner:g}, outer {self.outer:g}")
        return self


class Stroke(Strict):
    """One groove along a curve through ``points`` with ``width`` (groove half-width, cells) and
    ``strength`` (0..1) one value or one per point (0 at a tip tapers it out): a line of a ``strokes``
    pattern, and the curve of a ``fold``."""

    points: list[UV] = Field(min_length=2)
    width: Cells | list[Cells]
    strength: Annotated[float, Field(ge=0, le=1)] | list[Annotated[float, Field(ge=0, le=1)]] = 1.0
    smooth: bool = True

    @model_validator(mode="after")
    def _profiles(self) -> "Stroke":
        _profile(self.width, len(self.points), "width")
        _profile(self.strength, len(self.points), "strength")
        return self


class Fold(Stroke):
    """One groove along a curve through ``points`` (the nasolabial fold), ``width`` and ``strength``
    one value or one per point; ``bulge`` raises the skin beside it on ``bulge_side`` (relative to
    the groove depth), as the cheek bulges above the nasolabial fold."""

    kind: Literal["fold"]
    bulge: float = Field(0.0, ge=0, description="height of the bulge beside the groove, x depth")
    bulge_side: Literal["left", "right"] = Field(
        "left", description="side of the bulge, walking the curve in the front view (u to the right, v down)"
    )
    bulge_width: Cells = 0.6


class Strokes(Strict):
    """A few hand-drawn grooves, each along its own curve (``strokes``): irregular lines a regular
    pattern cannot draw, such as crow's feet (a few uneven, branching lines radiating from the outer
    eye corner, strongest near it). Where strokes meet, the deeper one wins."""

    kind: Literal["strokes"]
    strokes: list[Stroke] = Field(min_length=1)


class Dimple(Strict):
    """A gaussian pit (``kind: dimple``) or swelling (``kind: bulge``) at ``center``."""

    kind: Literal["dimple", "bulge"]
    center: UV
    sigma: tuple[Cells, Cells]
    angle_deg: float = 0.0


class Pits(Strict):
    """Small pits on a jittered grid over the area (the chin boss's 'orange peel' under AU17)."""

    kind: Literal["pits"]
    spacing: Cells
    size: Cells = Field(description="pit radius (gaussian sigma), cells")
    jitter: float = Field(0.35, ge=0, le=0.5, description="random offset of each pit, x spacing")
    aspect: float = Field(1.0, gt=0, description="v extent / u extent of the pits and their grid (cells are not square in cm)")
    seed: int = 0


Pattern = Annotated[Lines | Radial | Fold | Strokes | Dimple | Pits, Field(discriminator="kind")]


class WrinkleRegion(Strict):
    """A wrinkle region: a ``pattern`` of grooves inside a soft ``area`` mask, ``depth`` cm deep at
    weight 1, darkened by ``darken`` (0..1, multiplied into the skin colour) in the grooves.

    An AU names the region in its ``wrinkles:``; the region's .L and .R weights follow the AU's left
    and right intensities (both halves share the map; each half of the face takes its side's weight).
    """

    pattern: Pattern
    area: Shape | None = Field(None, description="soft mask; required for lines and pits")
    depth: float = Field(gt=0, le=1.0, description="groove depth (or bulge height) at weight 1, cm")
    darken: float = Field(0.0, ge=0, le=1, description="colour darkening at the bottom of a groove at weight 1")

    @model_validator(mode="after")
    def _area(self) -> "WrinkleRegion":
        if self.area is None and self.pattern.kind in ("lines", "pits"):
            raise ValueError(f"a {self.pattern.kind} pattern needs an area (they would fill the whole face)")
        return self


class Appearance(Strict):
    """Colour map and wrinkle regions of a face, over the lattice's (u, v) = (design col, design row)."""

    base_color: Color = Field((0.86, 0.66, 0.56), description="skin colour under every layer (sRGB)")
    layers: dict[RegionName, ColorLayer] = Field(default_factory=dict, description="paint layers, bottom first")
    wrinkles: dict[RegionName, WrinkleRegion] = Field(default_factory=dict)


def _shape_points(shape) -> list[tuple[tuple, tuple[float, float]]]:
    """(location inside the shape, (u, v)) of every coordinate a shape or pattern is written with."""
    if hasattr(shape, "points"):
        return [(("points", k), p) for k, p in enumerate(shape.points)]
    if hasattr(shape, "strokes"):
        return [(("strokes", i, "points", k), p) for i, st in enumerate(shape.strokes) for k, p in enumerate(st.points)]
    if hasattr(shape, "center"):
        return [(("center",), shape.center)]
    if hasattr(shape, "origin"):
        return [(("origin",), shape.origin)]
    return []


def appearance_findings(app: Appearance, u_max: float, v_max: float):
    """Yield (location, message) for coordinates outside the designed half's (u, v) plane:
    0 <= u <= u_max (the back midline), 0 <= v <= v_max (the last row)."""
    items = [(("layers", n, "shape"), layer.shape) for n, layer in app.layers.items()]
    for n, region in app.wrinkles.items():
        items.append((("wrinkles", n, "pattern"), region.pattern))
        if region.area is not None:
            items.append((("wrinkles", n, "area"), region.area))
    for loc, shape in items:
        for sub, (u, v) in _shape_points(shape):
            if not (-1e-9 <= u <= u_max + 1e-9 and -1e-9 <= v <= v_max + 1e-9):
                yield ("appearance", *loc, *sub), (
                    f"({u:g}, {v:g}) is outside the designed half's (u, v) plane: 0 <= u <= {u_max:g}, "
                    f"0 <= v <= {v_max:g} (the other half shares the map)"
                )
