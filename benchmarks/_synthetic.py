"""Synthetic heads for benchmarks: an ellipsoid half-lattice with N skin points and bilateral muscles."""

from __future__ import annotations

import math

import numpy as np

from facs_engine.models.action_unit import ActionUnit
from facs_engine.models.face import FaceRig


def ellipsoid_half(n: int, m: int, rx=8.0, ry=11.0, rz=9.0) -> np.ndarray:
    """(n, m, 3) designed half of an ellipsoid head (x >= 0), rows from the crown down."""
    theta = np.pi * (np.arange(n) + 1) / (n + 1)
    phi = np.pi * np.arange(m) / (m - 1)
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    pts = np.stack([rx * np.sin(th) * np.sin(ph), ry * np.cos(th), rz * np.sin(th) * np.cos(ph)], -1)
    pts[:, 0, 0] = 0.0
    pts[:, -1, 0] = 0.0
    pts[:, 1:-1, 0] = np.maximum(pts[:, 1:-1, 0], 1e-6)
    return pts


def synthetic_face(points: int, muscles: int = 30, radius: float = 4.0) -> FaceRig:
    """A face with about ``points`` skin vertices and ``muscles`` bilateral one-fibre muscles
    (2 * muscles fibres) spread over the front half of the head, each in a block around its skin point."""
    # V = n*m + n*(m-2) + 1 ~ 2 n m; keep the lattice about square in the face's units.
    m = max(8, int(math.sqrt(points / 2.0)))
    n = max(8, int(round(points / (2 * m - 2))))
    half = ellipsoid_half(n, m)
    rng = np.random.default_rng(7)
    ms = {}
    for k in range(muscles):
        # Skin points over the face (front third of the columns, middle rows), as on a real head.
        i = int(rng.integers(n // 4, 3 * n // 4))
        j = int(rng.integers(1, max(2, m // 3)))
        skin = half[i, j]
        bone = skin * 0.75 + np.array([0.0, 1.0, 0.0])
        di, dj = max(2, n // 6), max(2, m // 6)
        ms[f"muscle_{k:02d}"] = {
            "fibres": [{"bone": bone.tolist(), "skin": skin.tolist()}],
            "max_stretch": 0.5,
            "radius": radius,
            "block": {"rows": [max(0, i - di), min(n - 1, i + di)], "cols": [max(0, j - dj), min(m - 1, j + dj)]},
        }
    return FaceRig.model_construct(
        face="synthetic",
        lattice=_lattice(half),
        muscles={k: _muscle(v) for k, v in ms.items()},
        landmarks={},
        components={},
        jaw=None,
        neck=None,
        schema_version=1,
        unit="cm",
        description="",
    )


def _lattice(half):
    from facs_engine.models.face import Lattice

    # model_construct skips per-point validation: a million points would take seconds in pydantic.
    return Lattice.model_construct(crown=(0.0, 11.0, 0.0), rows=half.tolist(), creases=[])


def _muscle(d):
    from facs_engine.models.face import Muscle

    return Muscle.model_validate(d)


def all_muscles_au(face: FaceRig) -> dict[int, ActionUnit]:
    """One AU that contracts every muscle at c = -0.5."""
    return {1: ActionUnit(au=1, name="All", muscles={k: -0.5 for k in face.muscles})}
