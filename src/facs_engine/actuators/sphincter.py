"""The ``sphincter`` actuator kind: Waters' elliptical sphincter (orbicularis oris and its parts).

A ring muscle has no single line of pull, so the paper's muscle vector (one direction per fibre)
cannot purse, press, roll or funnel the lips. Following Waters (1987), a sphincter draws the skin
toward its centre with an elliptical falloff. Here the centre is the muscle's first fibre's skin
point (or ``params.centre``), the falloff region an ellipsoid with ``semi_axes`` round it, and the
displacement of a skin point ``p`` at stretch factor ``c`` is

    d(p) = -c * w(p) * ( gain * (centre - p) + push )
    w(p) = cos(pi/2 * rho),   rho = |(p - centre) / semi_axes| <= 1,   else 0

``gain`` (per axis, usually 0..1) is the share of the way to the centre a point at weight 1 moves at
``c = -1``; a gain below 1 never carries a point past the centre plane, so lips squeezed toward the
lip line (``gain[1]``) meet and press but never pass through each other. ``push`` (cm) is a uniform
shift at the centre (a protrusion ``+z`` for a pucker, ``-z`` for a lip suck); on the ``.R`` side its
x is mirrored. ``c > 0`` (extension, ``max_stretch`` > 0) reverses the field: the ring relaxes and
opens (lips part, evert).

The field is linear in ``c`` and fixed by the rest positions, so the kind returns a
:class:`~facs_engine.actuators.FieldForm` and joins the rig's compiled sparse operator. Use
``side: midline`` with a centre on x = 0: the two halves then share the midline points.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .base import ActuatorContext, ActuatorKind, FieldForm

Vec3 = tuple[float, float, float]


PositiveVec3 = tuple[Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)]]


class SphincterParams(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    semi_axes: PositiveVec3 = Field(description="half-widths (x, y, z) of the elliptical falloff region, cm; each > 0")
    gain: Vec3 = Field((0.0, 0.0, 0.0), description="share of the way to the centre per axis at c = -1")
    push: Vec3 = Field((0.0, 0.0, 0.0), description="uniform shift at the centre at c = -1, cm (x mirrored on .R)")
    centre: Vec3 | None = Field(None, description="centre on the designed side (default: the first fibre's skin point)")
    exponent: float = Field(1.0, gt=0, le=4, description="w = cos(pi/2 * rho) ** exponent (sharper edge > 1)")


def sphincter_field(points: np.ndarray, centre: np.ndarray, p: SphincterParams, mirror_x: bool = False) -> np.ndarray:
    """(K, 3) displacement per unit c of (K, 3) points."""
    pts = np.asarray(points, dtype=np.float64)
    rel = pts - centre
    rho = np.linalg.norm(rel / np.asarray(p.semi_axes, dtype=np.float64), axis=1)
    w = np.where(rho < 1.0, np.cos(np.minimum(rho, 1.0) * (np.pi / 2)) ** p.exponent, 0.0)
    push = np.asarray(p.push, dtype=np.float64) * (np.array([-1.0, 1.0, 1.0]) if mirror_x else 1.0)
    return -w[:, None] * (np.asarray(p.gain, dtype=np.float64) * (-rel) + push)


class Sphincter(ActuatorKind):
    """Waters' elliptical sphincter (a FieldForm, linear in c)."""

    name = "sphincter"
    Params = SphincterParams

    def compile(self, ctx: ActuatorContext) -> FieldForm:
        p: SphincterParams = ctx.params  # type: ignore[assignment]
        if p.centre is not None:
            centre = np.asarray(p.centre, dtype=np.float64) * (np.array([-1.0, 1.0, 1.0]) if ctx.side == "R" else 1.0)
        else:
            centre = np.asarray(ctx.skin[0], dtype=np.float64)
        return FieldForm(sphincter_field(ctx.rest[ctx.vertices], centre, p, mirror_x=ctx.side == "R"))

