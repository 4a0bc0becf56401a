"""The face rig file: geometry and anatomy of one head (lattice, landmarks, components, jaw, muscles)."""

from __future__ import annotations

import gc
import math
from typing import Annotated, Any, Literal

from pydantic import Field, StringConstraints, WrapValidator, field_validator, model_validator

from .appearance import Appearance
from .common import SCHEMA_VERSION, Block, Strict, Unit, Vec3

#: The name of a part of a face (landmark, component, skin material, muscle): lower_snake_case with
#: no side suffix (mirroring adds .L/.R).
PartName = Annotated[str, StringConstraints(pattern=r"^[a-z][a-z0-9_]*$")]
#: A muscle's name (in a face file, and in the AU files that drive it).
MuscleName = PartName


def _rows_from_array(value: Any, handler: Any) -> Any:
    """An (n, m, 3) array of finite numbers (a face file's rows read by numpy, or an API caller's)
    becomes the rows without pydantic's per-point checks, which cost seconds at 10^5 points. Anything
    else, lists included, is validated point by point, so its errors name the point."""
    if hasattr(value, "__array_interface__"):
        import numpy as np

        a = np.asarray(value)
        if a.ndim == 3 and a.shape[0] >= 2 and a.shape[2] == 3 and a.dtype.kind in "fiu" and np.isfinite(a).all():
            rows = a.astype(np.float64, copy=False).tolist()
            was = gc.isenabled()
            gc.disable()  # 10^5 new tuples would set the cyclic collector off again and again
            try:
                return [list(map(tuple, row)) for row in rows]
            finally:
                if was:
                    gc.enable()
        value = a.tolist()
    return handler(value)


#: Layers of points; also takes an (n, m, 3) array (see :func:`_rows_from_array`).
PointRows = Annotated[list[list[Vec3]], WrapValidator(_rows_from_array)]


class Lattice(Strict):
    """The designed half of the layered regular lattice (paper §1.1).

    ``rows[i][j]`` is the point of layer ``i`` (0 = first layer below the crown) and column ``j``
    (0 = front midline, ``m - 1`` = back midline). Midline columns must have x = 0; the other
    columns lie on the designed side, x > 0 (the face's left).

    Structural checks live here; the ones that need positions inside lists (midline x = 0,
    regular row length, indices inside the lattice) are in :mod:`facs_engine.checks`.
    """

    crown: Vec3 = Field(description="the pole at the top of the head; every point of row 0 joins it")
    rows: PointRows = Field(min_length=2, description="layers from the crown down, m points each")
    creases: list[int] = Field(default_factory=list, description="rows that are creases (upper-lid edge)")
    row_params: list[float] | None = Field(
        None,
        description="design-row coordinate of each row (v of the appearance maps), written by refinement; "
        "absent: the row index",
    )
    col_params: list[float] | None = Field(
        None, description="design-column coordinate of each column (u), written by refinement; absent: the index"
    )

    @model_validator(mode="after")
    def _params(self) -> "Lattice":
        sizes = (("row_params", self.row_params, len(self.rows)), ("col_params", self.col_params, len(self.rows[0])))
        for what, params, count in sizes:
            if params is None:
                continue
            if len(params) != count:
                raise ValueError(f"{what} has {len(params)} values; the lattice has {count}")
            if any(b <= a for a, b in zip(params, params[1:])):
                raise ValueError(f"{what} must increase")
        return self

    @property
    def shape(self) -> tuple[int, int]:
        """(n rows, m columns) of the designed half."""
        return len(self.rows), len(self.rows[0])


class LatticePoint(Strict):
    """A lattice point of the designed half, by (row, col)."""

    row: int = Field(ge=0)
    col: int = Field(ge=0)


class Transform(Strict):
    """Placement of a component: scale, then rotate (degrees about x, then y, then z), then translate."""

    translate: Vec3 = (0.0, 0.0, 0.0)
    rotate_deg: Vec3 = (0.0, 0.0, 0.0)
    scale: float | Vec3 = 1.0

    @field_validator("scale")
    @classmethod
    def _positive(cls, v: float | tuple[float, float, float]) -> float | tuple[float, float, float]:
        vals = (v,) if isinstance(v, (int, float)) else v
        if any(s <= 0 for s in vals):
            raise ValueError("scale must be positive")
        return v


class EyeComponent(Strict):
    """An eyeball: a sphere with white sclera, coloured iris and black pupil, looking along +z."""

    kind: Literal["eye"]
    radius: float = Field(gt=0, description="eyeball radius, cm")
    iris_radius: float = Field(gt=0, description="radius of the iris disc on the sphere, cm")
    pupil_radius: float = Field(gt=0, description="radius of the pupil disc, cm")
    iris_color: Vec3 = (0.30, 0.45, 0.25)
    place: Transform = Field(description="where the eye's centre sits on the designed side")
    mirror: bool = Field(True, description="also place the mirror image on the other side")

    @model_validator(mode="after")
    def _sizes(self) -> "EyeComponent":
        if not self.pupil_radius < self.iris_radius < self.radius:
            raise ValueError("need pupil_radius < iris_radius < radius")
        return self


class TeethComponent(Strict):
    """A row of polygonal teeth along an arch in the xz-plane, opening toward -z."""

    kind: Literal["teeth"]
    attach: Literal["skull", "jaw"] = Field(description="upper teeth are fixed to the skull, lower ones ride the jaw")
    count: int = Field(16, ge=2, le=32, description="teeth in the row (even: mirrored halves)")
    arch_width: float = Field(gt=0, description="width of the arch between the last teeth, cm")
    arch_depth: float = Field(gt=0, description="front-to-back depth of the arch, cm")
    height: float = Field(gt=0, description="crown height, cm (grows downward for skull teeth, upward for jaw)")
    edge_rise: float = Field(0.0, ge=0, description="how much shorter the crowns at the arch's ends are than at its "
                             "front, cm: the incisal curve (the free edges rise as x^2 toward the back teeth)")
    place: Transform = Field(description="places the arch's front centre")

    @model_validator(mode="after")
    def _edge(self) -> "TeethComponent":
        if self.edge_rise >= self.height:
            raise ValueError(f"edge_rise ({self.edge_rise:g} cm) must be less than height ({self.height:g} cm): "
                             "the crowns at the arch's ends would vanish")
        return self


Component = Annotated[EyeComponent | TeethComponent, Field(discriminator="kind")]


class JawCorner(Strict):
    """Where the lips meet at the mouth corners, the jaw's weight blended toward one shared value.

    A vertex at (row, col) gets ``w' = (1 - g) w + g weight``, with ``g = col_factors[col]`` inside
    ``rows`` (``fold_col_factors[col]`` in the mouth fold's rows between them, which the teeth are
    behind; ``upper_col_factors[col]`` in the upper lip, which the upper incisors show under), fading
    linearly to 0 over ``fade_rows`` rows above and below them. At the corner (factor 1) the upper and
    lower lip margins turn by the same angle, so the commissure stays a point, and a factor rising
    smoothly toward the corner curves the open mouth's lip edges into an oval.
    """

    rows: tuple[Annotated[int, Field(ge=0)], Annotated[int, Field(ge=0)]] = Field(
        description="[upper lip margin, lower lip margin] rows, inclusive (the mouth fold between them)"
    )
    col_factors: list[Annotated[float, Field(ge=0.0, le=1.0)]] = Field(
        min_length=1, description="blend factor per column from column 0 (1 at the corner); 0 past the list"
    )
    fold_col_factors: list[Annotated[float, Field(ge=0.0, le=1.0)]] | None = Field(
        None, description="the factors of the fold rows strictly between `rows` (kept off the teeth); "
                          "default col_factors"
    )
    upper_col_factors: list[Annotated[float, Field(ge=0.0, le=1.0)]] | None = Field(
        None, description="the factors of the upper lip (the first of `rows` and above); default col_factors"
    )
    fade_rows: int = Field(0, ge=0, description="rows above and below `rows` over which the factor fades out")
    weight: float = Field(0.5, ge=0.0, le=1.0, description="the shared weight at the corner")

    @model_validator(mode="after")
    def _ordered(self) -> "JawCorner":
        if self.rows[0] > self.rows[1]:
            raise ValueError(f"rows must be [first, last] with first <= last, got {list(self.rows)}")
        return self


class Jaw(Strict):
    """The mandible: a rotation of the jaw skin block about the jaw axis, with a falloff at its edges."""

    pivot: Vec3 = Field(description="a point on the jaw axis (the temporomandibular joints' line), on the midline")
    axis: Vec3 = Field((1.0, 0.0, 0.0), description="rotation axis; positive angles open the mouth")
    block: Block = Field(description="the lattice block of jaw skin (rows, cols of the designed half)")
    falloff_rows: int = Field(2, ge=0, description="rows over which the weight fades out at the block's top edge")
    falloff_bottom_rows: int = Field(2, ge=0, description="rows over which the weight fades out at the bottom edge")
    falloff_cols: int = Field(2, ge=0, description="columns over which the weight fades at the side edge")
    max_open_deg: float = Field(30.0, gt=0, le=60, description="largest opening angle; beyond it the jaw clamps")
    lip_corner: JawCorner | None = Field(None, description="the weights blended at the mouth corners")

    @field_validator("axis")
    @classmethod
    def _nonzero(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if math.hypot(*v) < 1e-9:
            raise ValueError("the jaw axis must be a non-zero vector")
        return v


class Neck(Strict):
    """Pivot of head rotations (AU51-58)."""

    pivot: Vec3


class Fibre(Strict):
    """One muscle fibre: from its bone point m^b to its skin point m^s (eq. 3: m = m^s - m^b)."""

    bone: Vec3
    skin: Vec3

    @model_validator(mode="after")
    def _length(self) -> "Fibre":
        if math.dist(self.bone, self.skin) < 1e-9:
            raise ValueError("a fibre's bone and skin points must differ (its muscle vector would be zero)")
        return self


class Muscle(Strict):
    """A muscle actuator (paper §2.2, eqs. 3-5), designed on the designed half."""

    kind: str = Field("linear", description="actuator kind; 'linear' is the paper's muscle vector")
    side: Literal["bilateral", "midline"] = Field(
        "bilateral", description="bilateral: mirrored to .L/.R; midline: one muscle acting on both halves"
    )
    fibres: list[Fibre] = Field(min_length=1)
    max_stretch: float = Field(0.0, ge=0, description="d >= 0: the largest extension coefficient c")
    radius: float = Field(gt=0, description="a > 0: influence radius of each fibre, cm")
    block: Block = Field(description="lattice rows i1..i2, cols j1..j2 this muscle may move")
    params: dict[str, Any] = Field(default_factory=dict, description="extra parameters of the actuator kind")

    @model_validator(mode="after")
    def _midline(self) -> "Muscle":
        if self.side == "midline":
            for k, f in enumerate(self.fibres):
                if abs(f.bone[0]) > 1e-9 or abs(f.skin[0]) > 1e-9:
                    raise ValueError(f"fibre {k}: a midline muscle's fibres must lie at x = 0")
        return self


class SubdivisionStep(Strict):
    """One local corner-cutting refinement (paper §1.2): a range of columns, of rows, or both
    (columns first, then rows), ``levels`` times. Ranges are inclusive indices of the design lattice."""

    rows: tuple[Annotated[int, Field(ge=0)], Annotated[int, Field(ge=0)]] | None = None
    cols: tuple[Annotated[int, Field(ge=0)], Annotated[int, Field(ge=0)]] | None = None
    levels: int = Field(1, ge=1, le=6)

    @model_validator(mode="after")
    def _some_range(self) -> "SubdivisionStep":
        if self.rows is None and self.cols is None:
            raise ValueError("a subdivision step needs rows: [i1, i2], cols: [j1, j2], or both")
        for what, r in (("rows", self.rows), ("cols", self.cols)):
            if r is not None and r[0] >= r[1]:
                raise ValueError(f"{what} must be [first, last] with first < last, got {list(r)}")
        return self


class FaceRig(Strict):
    """One head: geometry (lattice, components) and anatomy (landmarks, jaw, muscles)."""

    schema_version: Literal[1] = SCHEMA_VERSION
    face: str = Field(description="name of this face", pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    unit: Unit = "cm"
    lattice: Lattice
    landmarks: dict[PartName, LatticePoint] = Field(default_factory=dict)
    components: dict[PartName, Component] = Field(default_factory=dict)
    jaw: Jaw | None = None
    neck: Neck | None = None
    muscles: dict[MuscleName, Muscle] = Field(default_factory=dict)
    skin_materials: dict[PartName, list[Block]] = Field(
        default_factory=dict,
        description="skin drawn with another material (e.g. lips): lattice blocks of the designed half, mirrored; "
        "a quad takes the material when all four corners are inside a block",
    )
    subdivision: list[SubdivisionStep] = Field(
        default_factory=list, description="local refinements applied at load; indices stay in design-lattice terms"
    )
    appearance: Appearance | None = Field(
        None, description="colour layers and wrinkle regions over the lattice's (u, v) = (design col, design row)"
    )
