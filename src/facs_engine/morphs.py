"""A rig as morph targets and joints, the form game engines and DCC tools animate (glTF, FBX, USD).

Morph targets: one per AU side (``AU12.L``, ``AU12.R``), also for midline AUs, so that ``L4`` poses
as in the engine and ``AU4`` is the sum of ``AU4.L`` and ``AU4.R``. A target holds the AU's muscle
displacement at full intensity: the compiled sparse operator's columns combined by the AU's c weights
(unclamped, so summing weights is exact wherever the engine is linear), plus, for AUs that drive a
non-linear actuator (the eyelid kind), that actuator's displacement baked at full intensity of the AU
alone. AUs with no muscle part (head and eye turns) have no target.

Joints: what rotates in the engine. The engine turns each jaw point by ``w * angle`` (an arc) and each
neck point by its share ``w`` of the head motion; linear blend skinning mixes matrices (a chord).
Exact arcs come from *fractional joints*: a joint at each level ``f = i / N`` turns by ``f * angle``,
and a point with weight ``w`` blends only the two levels around ``w``. The chord between two levels
``angle / N`` apart strays at most ``r * (1 - cos(angle / 2N))`` from the arc (radius ``r``).
A point both on the jaw and below the neck pivot blends the four (neck level, jaw level) joints around
(w_neck, w_jaw): the jaw levels are children of each neck level, as the engine turns the jaw first.

Where summing morph weights is not the engine: (1) summed coefficients are clamped to [-1, d];
(2) the eyelid actuator turns the lid about the eyeball (an arc, by an angle that depends on the
current lid positions), so partial intensities and combinations of lid AUs differ from the baked
targets. For such frames :meth:`MorphRig.effective_weights` fits the weights to the engine's own
pose (least squares over the skin). ``max_error`` measures what remains.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .intensity import AURef, parse_au_ref
from .rig import Rig
from .transforms import axis_angle_matrix, rotation_axis_angle

#: Levels of the fractional joints (jaw and neck): 8 keeps the chord error under ~0.01 cm on the default face.
DEFAULT_LEVELS = 8
SIDES = ("L", "R")


@dataclass(frozen=True)
class MorphTarget:
    """One AU side at full intensity: ``delta`` (V, 3) float32 cm over the whole mesh (zero off the skin)."""

    name: str
    au: int
    side: str
    delta: np.ndarray


@dataclass(frozen=True)
class Joint:
    """A node of the joint tree.

    name; parent : index into ``MorphRig.joints``, -1 for the root (joint 0); bind : (3,) float64 cm,
    the joint's pivot in mesh space (its inverse bind matrix is the translation by ``-bind``);
    kind : "root" (never moves), "neck" (a share ``level`` of the head motion), "jaw" (``level`` of the jaw angle) or "eye.L"/"eye.R".
    """

    name: str
    parent: int
    bind: np.ndarray
    kind: str
    level: float


@dataclass(frozen=True)
class JointPose:
    """Per-joint local transforms: rotations (J, 4) float64 unit quaternions (x, y, z, w) and
    translations (J, 3) float64 cm (relative to the parent's pivot, rest offset included)."""

    rotations: np.ndarray
    translations: np.ndarray


class MorphRig:
    """Morph targets, joints and skin weights of a compiled rig.

    Attributes
    ----------
    targets : list[MorphTarget]
    joints : list[Joint]
    joint_indices : (V, 4) uint16, joint_weights : (V, 4) float32
        Up to four influences per vertex, weights summing to 1 (unused slots: joint 0, weight 0).
    """

    def __init__(self, rig: Rig, levels: int = DEFAULT_LEVELS):
        self.rig = rig
        self.levels = levels
        self.targets: list[MorphTarget] = []
        self._columns: list[np.ndarray] = []  # (K,) c weights of each target
        self._build_targets()
        self._build_joints()

    # -- morph targets -----------------------------------------------------------------------------
    def _build_targets(self) -> None:
        rig = self.rig
        A = len(rig.au_numbers)
        V, Vs = len(rig.mesh.rest), rig.mesh.n_skin
        matrix = rig.operator.matrix
        rest = rig.rest
        nonlinear = np.zeros(len(rig.actuators), dtype=bool)
        nonlinear[list(rig.nonlinear_actuators)] = True
        for a, n in enumerate(rig.au_numbers):
            if n in rig.unavailable:
                continue
            for side in SIDES:
                unit = np.zeros(A)
                unit[a] = 1.0
                c = rig.coefficients(unit, np.zeros(A)) if side == "L" else rig.coefficients(np.zeros(A), unit)
                if not np.any(c):
                    continue
                delta = np.zeros((V, 3), dtype=np.float32)
                delta[:Vs] = (matrix @ c.astype(np.float32)).reshape(Vs, 3)
                if np.any(c[nonlinear]):
                    # Bake the non-linear actuators at this AU's full intensity alone: the deformed pose
                    # less the linear part of the same (clamped) coefficients.
                    cc, _ = rig.clamp(c)
                    full = rig.deform(cc)
                    linear = (matrix @ cc).reshape(Vs, 3)
                    delta[:Vs] += full[:Vs] - rest[:Vs] - linear
                if np.any(delta):
                    self.targets.append(MorphTarget(f"AU{n}.{side}", n, side, delta))
                    self._columns.append(c)
        self._index = {t.name: i for i, t in enumerate(self.targets)}
        self._W = np.stack(self._columns, axis=1) if self._columns else np.zeros((len(rig.actuators), 0))
        self._nonlinear_mask = nonlinear
        # The skin part of every target as a sparse (3 Vs, M) matrix, and its Gram matrix, for the fit.
        rows, cols, vals = [], [], []
        for i, t in enumerate(self.targets):
            flat = t.delta[:Vs].ravel()
            nz = np.flatnonzero(flat)
            rows.append(nz)
            cols.append(np.full(len(nz), i))
            vals.append(flat[nz].astype(np.float64))
        cat = lambda parts, dt: np.concatenate(parts).astype(dt) if parts else np.zeros(0, dt)  # noqa: E731
        self._T = sp.csr_matrix((cat(vals, np.float64), (cat(rows, np.int64), cat(cols, np.int64))), shape=(3 * Vs, len(self.targets)))
        self._Tt = self._T.T.tocsr()
        self._gram = np.asarray((self._Tt @ self._T).todense())
        self._eps = 1e-6 * float(np.trace(self._gram)) / max(len(self._gram), 1) if len(self._gram) else 0.0

    @property
    def target_names(self) -> list[str]:
        return [t.name for t in self.targets]

    def weights(self, intensities: dict) -> np.ndarray:
        """(M,) target weights for AU intensities ({AURef: v} or frame keys {"AU12": v, "L6": v})."""
        w = np.zeros(len(self.targets))
        for key, v in intensities.items():
            ref = key if isinstance(key, AURef) else parse_au_ref(key)[0]
            for side in SIDES if ref.side == "" else (ref.side,):
                i = self._index.get(f"AU{ref.number}.{side}")
                if i is not None:
                    w[i] += v
        return w

    def effective_weights(
        self, weights: np.ndarray, coefficients: np.ndarray | None = None, unrotated: np.ndarray | None = None
    ) -> np.ndarray:
        """(M,) weights whose morph best matches the engine's pose before its rotations.

        Unchanged where the engine is linear (no summed coefficient clamped, no eyelid actuator active).
        Otherwise the weights of the targets that are on or reach the missed vertices are refitted:
        min |T u' - d|^2 + eps |u' - u|^2
        over the skin with 0 <= u' <= 1 (importers clamp weights to that range: Blender's shape-key
        sliders), ``d`` the engine's muscle + lid displacement at its clamped ``coefficients`` (default:
        those of ``weights``), T the targets; eps keeps the weights the fit does not need as they were,
        and gives back ``u`` exactly when the pose is a sum of targets. ``unrotated``: the engine's
        (V, 3) vertices of this frame if it has no rotations (saves deforming again).
        """
        rig = self.rig
        raw = self._W @ weights
        c = np.clip(raw, rig.lower, rig.upper) if coefficients is None else np.asarray(coefficients, dtype=np.float64)
        if np.allclose(raw, c, atol=1e-6) and not np.any(c[self._nonlinear_mask]):
            return weights
        # The targets that are on, and those that reach where the plain weights miss the pose.
        Vs = rig.mesh.n_skin
        posed = unrotated if unrotated is not None else rig.deform(c.astype(np.float32))
        d = (posed[:Vs].astype(np.float64) - rig.mesh.rest[:Vs]).ravel()
        miss = np.flatnonzero(np.abs(d - self._T @ weights) > 1e-5)
        if len(miss) == 0:
            return weights
        reach = np.diff(self._T[miss].tocsc().indptr) > 0
        on = np.flatnonzero((weights > 0) | reach)
        u = np.clip(weights[on], 0.0, 1.0)
        H = self._gram[np.ix_(on, on)] + self._eps * np.eye(len(on))
        b = (self._Tt[on] @ d) + self._eps * u
        fit = box_quadratic(H, b)
        out = weights.copy()
        out[on] = np.clip(fit, 0.0, 1.0)  # the solver's round-off can leave -1e-18
        return out

    def morphed(self, weights: np.ndarray) -> np.ndarray:
        """(V, 3) float64 rest + sum of weighted targets, cm."""
        out = self.rig.mesh.rest.astype(np.float64).copy()
        for w, t in zip(weights, self.targets):
            if w:
                out += w * t.delta
        return out

    # -- joints ------------------------------------------------------------------------------------
    def _build_joints(self) -> None:
        rig, mesh, N = self.rig, self.rig.mesh, self.levels
        V = len(mesh.rest)
        neck_pivot = np.asarray(rig.face.neck.pivot, dtype=np.float64) if rig.face.neck is not None else np.zeros(3)
        w_neck = rig.neck_weights if rig.face.neck is not None else np.ones(V)
        w_jaw = np.zeros(V)
        jaw = rig.jaw
        if jaw is not None:
            w_jaw[jaw.vertices] = jaw.weights
            for p in mesh.parts:
                if p.attach == "jaw":
                    w_jaw[p.vertices[0] : p.vertices[1]] = 1.0
        eye_of = np.full(V, -1)
        eyes = [p for p in mesh.parts if p.attach == "eye"]
        for e, p in enumerate(eyes):
            eye_of[p.vertices[0] : p.vertices[1]] = e
        n_levels = N if rig.face.neck is not None else 0
        j_levels = N if jaw is not None else 0

        def cell(w: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
            """Lower level index and blend toward the next one, for weights in [0, 1] and n levels."""
            if n == 0:
                return np.zeros(len(w), dtype=np.int64), np.zeros(len(w))
            x = np.clip(w, 0.0, 1.0) * n
            i = np.minimum(np.floor(x).astype(np.int64), n - 1)
            return i, x - i

        ni, nt = cell(w_neck, n_levels)
        ji, jt = cell(w_jaw, j_levels)
        # Four (neck level, jaw level) influences per vertex, bilinear weights; eyes take one joint.
        cand_n = np.stack([ni, ni + 1, ni, ni + 1], 1)
        cand_j = np.stack([ji, ji, ji + 1, ji + 1], 1)
        cand_w = np.stack([(1 - nt) * (1 - jt), nt * (1 - jt), (1 - nt) * jt, nt * jt], 1)
        if n_levels == 0:
            cand_n[:] = 0
        if j_levels == 0:
            cand_j[:] = 0
        used = cand_w > 1e-7
        codes = np.unique(cand_n[used] * (j_levels + 2) + cand_j[used])
        pairs = [(int(c) // (j_levels + 2), int(c) % (j_levels + 2)) for c in codes]
        if not n_levels:
            pairs = sorted(set(pairs) | {(0, 0)})
        else:
            # Every neck level up to the head (level N: the eyes' parent) exists, so the chain is whole.
            pairs = sorted(set(pairs) | {(i, 0) for i in range(n_levels + 1)})
        # Joint 0 is a still root (glTF wants one common root; unused weight slots point at it).
        self.joints: list[Joint] = [Joint("root", -1, np.zeros(3), "root", 0.0)]
        index: dict[tuple[int, int], int] = {}
        for i in sorted({p[0] for p in pairs}):
            level = i / n_levels if n_levels else 1.0
            index[(i, 0)] = len(self.joints)
            name = "head" if level == 1.0 else f"neck_{level:.3f}"
            self.joints.append(Joint(name, 0, neck_pivot, "neck", level))
        for i, j in pairs:
            if j == 0:
                continue
            level = j / j_levels
            index[(i, j)] = len(self.joints)
            nlevel = self.joints[index[(i, 0)]].level
            name = f"jaw_{level:.3f}" if nlevel == 1.0 else f"jaw_{level:.3f}_neck_{nlevel:.3f}"
            self.joints.append(Joint(name, index[(i, 0)], np.asarray(jaw.pivot, dtype=np.float64), "jaw", level))
        head = index[(n_levels, 0)]
        eye_joint = []
        for p in eyes:
            eye_joint.append(len(self.joints))
            self.joints.append(Joint(p.name, head, np.asarray(p.pivot, dtype=np.float64), p.name, 1.0))

        J = np.zeros((V, 4), dtype=np.int64)
        Wt = np.zeros((V, 4), dtype=np.float64)
        table = np.zeros((n_levels + 2, j_levels + 2), dtype=np.int64)
        for (i, j), k in index.items():
            table[i, j] = k
        J[:] = table[cand_n, cand_j]
        Wt[:] = np.where(used, cand_w, 0.0)
        on_eye = eye_of >= 0
        J[on_eye] = 0
        Wt[on_eye] = 0.0
        J[on_eye, 0] = np.asarray(eye_joint, dtype=np.int64)[eye_of[on_eye]]
        Wt[on_eye, 0] = 1.0
        # Unused slots point at joint 0 with weight 0 (glTF: no duplicate joints with weight > 0).
        J[Wt == 0.0] = 0
        Wt /= Wt.sum(axis=1, keepdims=True)
        # Strongest influence first, the order most importers expect.
        order = np.argsort(-Wt, axis=1, kind="stable")
        self.joint_indices = np.take_along_axis(J, order, 1).astype(np.uint16)
        self.joint_weights = np.take_along_axis(Wt, order, 1).astype(np.float32)

    def joint_pose(self, rotations: dict[str, float]) -> JointPose:
        """Local transforms of every joint for the engine's motion channels (degrees; head_forward cm)."""
        rig = self.rig
        Jn = len(self.joints)
        rot = np.zeros((Jn, 4))
        rot[:, 3] = 1.0
        trans = np.zeros((Jn, 3))
        head_R = (
            axis_angle_matrix(np.array([0, 1.0, 0]), np.radians(rotations.get("head_yaw", 0.0)))
            @ axis_angle_matrix(np.array([1.0, 0, 0]), -np.radians(rotations.get("head_pitch", 0.0)))
            @ axis_angle_matrix(np.array([0, 0, 1.0]), -np.radians(rotations.get("head_roll", 0.0)))
        )
        head_axis, head_angle = rotation_axis_angle(head_R)
        forward = head_R @ np.array([0.0, 0.0, rotations.get("head_forward", 0.0)])
        has_neck = rig.face.neck is not None
        jaw_deg = rotations.get("jaw", 0.0)
        eye_R = axis_angle_matrix(np.array([0, 1.0, 0]), np.radians(rotations.get("eyes_yaw", 0.0))) @ axis_angle_matrix(
            np.array([1.0, 0, 0]), -np.radians(rotations.get("eyes_pitch", 0.0))
        )
        eye_axis, eye_angle = rotation_axis_angle(eye_R)
        for k, jt in enumerate(self.joints):
            parent_bind = self.joints[jt.parent].bind if jt.parent >= 0 else np.zeros(3)
            trans[k] = jt.bind - parent_bind
            if jt.kind == "neck" and has_neck:
                rot[k] = quaternion(head_axis, head_angle * jt.level)
                trans[k] += jt.level * forward
            elif jt.kind == "jaw":
                rot[k] = quaternion(rig.jaw.axis, np.radians(jaw_deg) * jt.level)
            elif jt.kind.startswith("eye"):
                rot[k] = quaternion(eye_axis, eye_angle)
        return JointPose(rot, trans)

    def skinned(self, morphed: np.ndarray, pose: JointPose) -> np.ndarray:
        """(V, 3) float64 positions from morphed (V, 3) positions by linear blend skinning, as a glTF
        client evaluates them (joint world matrix times inverse bind matrix)."""
        mats = self.joint_matrices(pose)
        out = np.zeros_like(morphed, dtype=np.float64)
        p = np.c_[morphed, np.ones(len(morphed))]
        for s in range(4):
            M = mats[self.joint_indices[:, s]]  # (V, 4, 4)
            out += self.joint_weights[:, s, None] * np.einsum("vij,vj->vi", M, p)[:, :3]
        return out

    def joint_matrices(self, pose: JointPose) -> np.ndarray:
        """(J, 4, 4) skinning matrices: global transform @ inverse bind matrix."""
        glob = np.zeros((len(self.joints), 4, 4))
        for k, jt in enumerate(self.joints):  # parents come before children
            L = np.eye(4)
            L[:3, :3] = quaternion_matrix(pose.rotations[k])
            L[:3, 3] = pose.translations[k]
            glob[k] = glob[jt.parent] @ L if jt.parent >= 0 else L
        ibm = np.tile(np.eye(4), (len(self.joints), 1, 1))
        ibm[:, :3, 3] = -np.array([j.bind for j in self.joints])
        return glob @ ibm

    def evaluate(self, intensities: dict, rotations: dict[str, float], effective: bool = True, coefficients=None) -> np.ndarray:
        """(V, 3) float64 cm: what a glTF client shows for these intensities and motion channels
        (``coefficients``: the engine's clamped c of the frame, for the effective weights)."""
        w = self.weights(intensities)
        if effective:
            w = self.effective_weights(w, coefficients)
        return self.skinned(self.morphed(w), self.joint_pose(rotations))


def box_quadratic(H: np.ndarray, b: np.ndarray, start: np.ndarray | None = None) -> np.ndarray:
    """argmin 0.5 x^T H x - b^T x over 0 <= x <= 1 for a small symmetric positive definite (n, n) H.

    The primal active-set method (Nocedal & Wright, Algorithm 16.3) from the feasible ``start``
    (default: the clipped unconstrained solution): solve for the free variables, step until a bound
    blocks (it joins the set), and at a stationary point release the bound with the most negative
    multiplier; optimal when none is negative. A few small solves per frame, no scipy.optimize import.
    """
    n = len(b)
    x = np.linalg.solve(H, b)
    if x.min() >= 0.0 and x.max() <= 1.0:
        return x
    x = np.clip(x if start is None else start, 0.0, 1.0)
    bound = (x <= 0.0) | (x >= 1.0)
    tol = 1e-12 * max(1.0, float(np.abs(b).max()))
    for _ in range(10 * n + 10):
        free = ~bound
        y = x.copy()
        if free.any():
            y[free] = np.linalg.solve(H[np.ix_(free, free)], b[free] - H[np.ix_(free, bound)] @ x[bound])
        p = y - x
        if np.abs(p).max() <= 1e-14:
            g = H @ x - b
            mult = np.where(x <= 0.0, g, -g)  # >= 0 at the optimum for every bound variable
            mult[free] = np.inf
            k = int(np.argmin(mult))
            if mult[k] >= -tol:
                return x
            bound[k] = False
            continue
        # Longest step along p that stays in the box; the first variable to reach a bound blocks.
        with np.errstate(divide="ignore", invalid="ignore"):
            room = np.where(p < 0, -x / p, np.where(p > 0, (1.0 - x) / p, np.inf))
        room[bound] = np.inf
        k = int(np.argmin(room))
        if room[k] >= 1.0:
            x = y
        else:
            x = np.clip(x + room[k] * p, 0.0, 1.0)
            x[k] = 0.0 if p[k] < 0 else 1.0
            bound[k] = True
    return x


def quaternion(axis: np.ndarray, angle: float) -> np.ndarray:
    """(4,) unit quaternion (x, y, z, w) of a rotation by ``angle`` radians about a unit ``axis``."""
    s = np.sin(angle / 2.0)
    return np.array([axis[0] * s, axis[1] * s, axis[2] * s, np.cos(angle / 2.0)], dtype=np.float64)


def quaternion_matrix(q: np.ndarray) -> np.ndarray:
    """(3, 3) rotation of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def max_error(morph_rig: MorphRig, state: dict, effective: bool = True) -> float:
    """Largest distance (cm) between the engine's pose of ``state`` ({AURef: v}) and the morph + skin one."""
    rig = morph_rig.rig
    c, _, _, rot = rig.solve(state)
    engine = rig.deform(c, rot).astype(np.float64)
    ours = morph_rig.evaluate(state, rot, effective=effective, coefficients=c)
    return float(np.linalg.norm(engine - ours, axis=1).max())
