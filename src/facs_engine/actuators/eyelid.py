"""The ``eyelid`` actuator kind: a lid that turns about the eyeball's centre.

The paper's linear muscle moves every skin point along one fixed vector; a lid that closes over a
sphere cannot do that without cutting into the eyeball (a straight path from the open to the closed
lid position passes through the globe). Real lids slide over the globe, so this kind turns the lid's
lattice block about an axis through the eye centre (parallel to x by default): every point keeps its
distance to the centre and so stays outside the eyeball, whatever the angle.

Per lattice column ``j`` of the block the angle is

* ``mode: aperture`` (orbicularis oculi, pars palpebralis): ``-c * fraction * (aperture_j - gap_j)``,
  where ``aperture_j`` is the *current* angle between this lid's margin and the opposite lid's margin
  in that column (measured on the vertices as they arrive, after the linear muscles and the lid
  actuators listed before this one), and ``gap_j`` the angle of ``gap`` cm at the margin. At
  ``c = -1`` and ``fraction = 1`` the margin comes to ``gap`` cm of the other lid's margin: closed,
  never through it, even when the other lid has moved (AU7 + AU43).
* ``mode: angle`` (levator palpebrae): ``-c * angle_deg``, toward opening; ``c > 0`` (relaxation,
  AU41) turns the lid the other way, but never further than ``aperture - gap``.

The margins are named by landmarks on them (``upper_lid_centre``, ``lower_lid_centre``: their rows
follow a subdivision of the lattice) or by row indices. Each row of the block turns by its weight in
``row_weights`` (listed evenly from the block's first row to its last) times the column's angle: the tarsal plate and the conjunctiva behind it (weight 1) turn rigidly,
the skin above (or below) follows less and less, so the lid stretches over the globe like skin.

``c`` is linear only in the angle, not in the positions, so the kind returns a
:class:`~facs_engine.actuators.NonlinearForm`.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .base import ActuatorContext, ActuatorKind, NonlinearForm


class EyelidParams(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    lid: Literal["upper", "lower"] = Field(description="which lid; it closes downward (upper) or upward (lower)")
    margin: str | int = Field(description="this lid's margin: a landmark name on it (its row is used) or a row index")
    opposite: str | int = Field(description="the other lid's margin: a landmark name or a row index")
    row_weights: list[float] = Field(
        min_length=1,
        description="turn of the block's rows relative to the margin, first row to last, evenly spaced over the "
        "block (interpolated if the lattice was subdivided)",
    )
    mode: Literal["aperture", "angle"] = "aperture"
    fraction: float = Field(1.0, gt=0, le=1, description="aperture mode: share of the opening closed at c = -1")
    angle_deg: float = Field(10.0, gt=0, le=60, description="angle mode: opening at c = -1, degrees")
    gap: float = Field(0.03, ge=0, le=0.3, description="cm left between the margins when fully closed")
    eye: str | None = Field(None, description="eye component (default: the face's first eye)")
    centre: tuple[float, float, float] | None = Field(None, description="eye centre on the designed side (overrides eye)")


def _eye_centre(ctx: ActuatorContext, p: EyelidParams) -> np.ndarray:
    if p.centre is not None:
        c = np.asarray(p.centre, dtype=np.float64)
    else:
        comps = getattr(ctx.face, "components", {}) or {}
        eyes = {k: v for k, v in comps.items() if getattr(v, "kind", None) == "eye"}
        if not eyes:
            raise ValueError(f"{ctx.name}: eyelid actuator needs an eye component or params.centre")
        if p.eye is not None and p.eye not in eyes:
            raise ValueError(f"{ctx.name}: no eye component {p.eye!r} (eyes: {', '.join(eyes)})")
        comp = eyes[p.eye] if p.eye is not None else next(iter(eyes.values()))
        c = np.asarray(comp.place.translate, dtype=np.float64)
    if ctx.side == "R":
        c = c * np.array([-1.0, 1.0, 1.0])
    return c


def _row(ctx: ActuatorContext, ref: str | int) -> int:
    if isinstance(ref, int):
        n = len(ctx.face.lattice.rows)
        if not 0 <= ref < n:
            raise ValueError(f"{ctx.name}: margin row {ref} is outside rows 0..{n - 1}")
        return ref
    landmarks = getattr(ctx.face, "landmarks", {}) or {}
    if ref not in landmarks:
        raise ValueError(f"{ctx.name}: no landmark {ref!r} for the eyelid margin")
    return landmarks[ref].row


class Eyelid(ActuatorKind):
    """Lid rotation about the eyeball centre (a NonlinearForm)."""

    name = "eyelid"
    Params = EyelidParams

    def compile(self, ctx: ActuatorContext) -> NonlinearForm:
        p: EyelidParams = ctx.params  # type: ignore[assignment]
        topo = ctx.topology
        blk = ctx.muscle.block
        centre = _eye_centre(ctx, p)
        verts = np.asarray(ctx.vertices, dtype=np.int64)
        cols = topo.col[verts]
        span = max(blk.rows[1] - blk.rows[0], 1)
        t = (topo.row[verts] - blk.rows[0]) / span
        knots = np.linspace(0.0, 1.0, len(p.row_weights)) if len(p.row_weights) > 1 else np.zeros(1)
        w_row = np.interp(t, knots, np.asarray(p.row_weights, dtype=np.float64))
        keep = w_row != 0.0
        verts, cols, w_row = verts[keep], cols[keep], w_row[keep]
        ucols = np.unique(cols)
        col_index = np.searchsorted(ucols, cols)
        side = ctx.side
        margin_row, opposite_row = _row(ctx, p.margin), _row(ctx, p.opposite)
        margin = np.array([topo.index(margin_row, int(j), side) for j in ucols], dtype=np.int64)
        opposite = np.array([topo.index(opposite_row, int(j), side) for j in ucols], dtype=np.int64)
        # +1: a positive closing angle turns the front of the lid down (upper) / up (lower).
        close_sign = -1.0 if p.lid == "upper" else 1.0
        cy, cz = centre[1], centre[2]
        angle_rad = math.radians(p.angle_deg)

        def angles(P: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            dy, dz = P[idx, 1] - cy, P[idx, 2] - cz
            return np.arctan2(dy, dz), np.hypot(dy, dz)

        def apply(skin: np.ndarray, c: float) -> None:
            phi_m, rho_m = angles(skin, margin)
            phi_o, _ = angles(skin, opposite)
            # the opening, measured in the direction this lid closes (>= 0 for an open eye)
            aperture = np.maximum(close_sign * (phi_o - phi_m), 0.0)
            room = np.maximum(aperture - p.gap / np.maximum(rho_m, 1e-6), 0.0)
            if p.mode == "aperture":
                turn = -c * p.fraction * room
            else:
                turn = np.full(len(ucols), c * angle_rad)   # c < 0 opens (a negative closing turn)
                if c > 0:                                   # relaxation droops it, never past the other lid
                    turn = np.minimum(turn, room)
            theta = close_sign * turn[col_index] * w_row   # signed rotation about +x (from +z toward +y)
            P = skin[verts].astype(np.float64)
            dy, dz = P[:, 1] - cy, P[:, 2] - cz
            ct, st = np.cos(theta), np.sin(theta)
            P[:, 2] = cz + dz * ct - dy * st
            P[:, 1] = cy + dz * st + dy * ct
            skin[verts] = P.astype(skin.dtype)

        return NonlinearForm(apply)

