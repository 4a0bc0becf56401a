"""The paper's muscle actuator (§2.2, eqs. 3-5): muscle vector, cosine bending function, stretch factor.

    m_i   = m_i^s - m_i^b                                   (3)
    P'_j  = P_j + sum_i c_i b_ij m_i,   -1 <= c_i <= d_i    (4)
    b_ij  = cos(|m_i^s - P_j| / a_i * pi/2)  if |m_i^s - P_j| <= a_i, else 0   (5)

Only skin points inside the muscle's lattice block move; ``c`` is clamped by the rig, not here.
"""

from __future__ import annotations

import numpy as np

from .base import ActuatorContext, ActuatorKind, FibreForm


def muscle_vectors(bone: np.ndarray, skin: np.ndarray) -> np.ndarray:
    """Eq. 3: (F, 3) muscle vectors m = m^s - m^b from (F, 3) bone and skin points."""
    return np.asarray(skin, dtype=np.float64) - np.asarray(bone, dtype=np.float64)


def bending(points: np.ndarray, skin: np.ndarray, radius: float) -> np.ndarray:
    """Eq. 5: (K, F) float64 weights b_ij of (K, 3) points for (F, 3) fibre skin points and radius a.

    1 at the skin point, cos(pi/4) at a/2, 0 at and beyond a.
    """
    points = np.asarray(points, dtype=np.float64)
    skin = np.asarray(skin, dtype=np.float64).reshape(-1, 3)
    out = np.empty((len(points), len(skin)))
    for i, s in enumerate(skin):  # one fibre at a time keeps memory at (K,), not (K, F, 3)
        r = np.linalg.norm(points - s, axis=1)
        out[:, i] = np.where(r <= radius, np.cos(np.minimum(r / radius, 1.0) * (np.pi / 2)), 0.0)
    return out


def displacement(points: np.ndarray, bone: np.ndarray, skin: np.ndarray, radius: float, c: float) -> np.ndarray:
    """Eq. 4 for one muscle: (K, 3) displacement of (K, 3) points at stretch factor ``c``."""
    return c * bending(points, skin, radius) @ muscle_vectors(bone, skin)


class LinearMuscle(ActuatorKind):
    """The paper's linear muscle: every fibre pushes (c > 0) or pulls (c < 0) along its muscle vector."""

    name = "linear"

    def compile(self, ctx: ActuatorContext) -> FibreForm:
        weights = bending(ctx.rest[ctx.vertices], ctx.skin, ctx.muscle.radius)
        return FibreForm(weights, muscle_vectors(ctx.bone, ctx.skin))
