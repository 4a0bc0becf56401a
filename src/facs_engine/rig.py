"""Compile a face and an AU library into a rig: AU intensities -> stretch factors -> posed vertices.

The muscle part of the deformation is linear in the coefficients (b_ij depends only on rest positions),
so it is compiled once into a sparse operator; a frame costs one sparse product plus the rotations.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Mapping

import numpy as np
import scipy.sparse as sp

from .actuators.base import ActuatorContext, FibreForm, FieldForm, NonlinearForm
from .errors import CompileError, FacsError
from .face_mesh import FaceMesh, build_face_mesh
from .intensity import AURef, parse_au_list
from .jaw import JawRig
from .lattice import LEFT
from .operator import DisplacementOperator
from .models.action_unit import CHANNELS, ROTATION_CHANNELS, ActionUnit
from .models.face import FaceRig
from .suggest import did_you_mean
from .transforms import rotate_weighted, rotation_axis_angle

if TYPE_CHECKING:
    from .library import Library
    from .plugins import Plugins

_MIRROR = np.array([-1.0, 1.0, 1.0])


@dataclass(frozen=True)
class Pose:
    """A posed head.

    vertices : (V, 3) float32 positions, cm; coefficients : (K,) float32 clamped stretch factors;
    clamped : names of actuators whose summed c left [-1, d]; rotations : channel -> degrees (head_forward: cm).
    """

    vertices: np.ndarray
    coefficients: np.ndarray
    clamped: tuple[str, ...]
    rotations: dict[str, float]


class Rig:
    """A face compiled against an AU library.

    Attributes
    ----------
    mesh : FaceMesh
    actuators : tuple[str, ...]
        "zygomaticus_major.L", "zygomaticus_major.R", "procerus.L", ...; the order of coefficient vectors.
    lower, upper : (K,) float32
        Clamp bounds of each actuator's c: -1 and d.
    au_numbers : tuple[int, ...]
        The AUs the rig knows, the order of the intensity vectors.
    """

    def __init__(self, face: FaceRig, aus: dict[int, ActionUnit], actuator_kinds: dict | None = None):
        if actuator_kinds is None:
            from .plugins import default_plugins  # the process's plugin manager: entry points load once

            actuator_kinds = default_plugins().actuator_kinds()
        if face.subdivision:
            from .subdivision import refine_face

            # Indices in the file are design-lattice indices; refinement re-indexes them all.
            face = refine_face(face)
        self.face = face
        self.mesh: FaceMesh = build_face_mesh(face)
        self._rest32 = self.mesh.rest.astype(np.float32)
        self._compile_muscles(actuator_kinds)
        self.jaw = JawRig.compile(face.jaw, self.mesh.skin) if face.jaw is not None else None
        self._neck_weights = neck_weights(self.mesh, face)
        # Few distinct weights (one per lattice row, about): a head turn takes that many cosines.
        self._neck_levels, self._neck_level_of = np.unique(self._neck_weights, return_inverse=True)
        self._compile_aus(aus)
        self._parts_by_attach = {}
        for p in self.mesh.parts:
            self._parts_by_attach.setdefault(p.attach, []).append(p)

    # -- muscles -----------------------------------------------------------------------------------
    def _compile_muscles(self, actuator_kinds: dict) -> None:
        """Compile every muscle, on each side, through its actuator kind into the operator or the
        non-linear list; sets ``actuators``, ``lower``, ``upper`` and ``operator``."""
        self._kinds = actuator_kinds
        names: list[str] = []
        upper: list[float] = []
        #: Operator column k's non-zeros: (row indices, values); rebuilt per muscle by recompile_muscles.
        self._columns: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._nonlinear: list[tuple[int, NonlinearForm]] = []
        self._base_index: dict[str, list[tuple[int, str]]] = {}
        self._fibre_count: dict[int, int] = {}
        for mname, mu in self.face.muscles.items():
            if mu.kind not in actuator_kinds:
                raise FacsError(f"muscle {mname}: unknown actuator kind {mu.kind!r}" + did_you_mean(mu.kind, actuator_kinds))
            for side in ("L", "R"):
                k = len(names)
                names.append(f"{mname}.{side}")
                upper.append(mu.max_stretch)
                self._base_index.setdefault(mname, []).append((k, side))
                self._compile_actuator(k, mname, side)
        self.actuators = tuple(names)
        self.lower = np.full(len(names), -1.0, dtype=np.float32)
        self.upper = np.asarray(upper, dtype=np.float32)
        self._build_operator()

    def _compile_actuator(self, k: int, mname: str, side: str) -> None:
        """Compile muscle ``mname`` on ``side`` as actuator ``k`` against the current rest skin."""
        face, topo = self.face, self.mesh.skin
        mu = face.muscles[mname]
        rest = self.mesh.rest[: topo.n_vertices]
        kind = self._kinds[mu.kind].cls()
        params = kind.parse_params(mu.params)
        bone = np.array([f.bone for f in mu.fibres], dtype=np.float64)
        skin = np.array([f.skin for f in mu.fibres], dtype=np.float64)
        # Every muscle acts as a .L and a .R actuator on its own half; the midline points are shared,
        # so each side moves them at half strength. Otherwise a bilateral muscle whose block reaches
        # column 0 would move the midline twice as far as its neighbours (a ridge at x = 0). A
        # midline muscle (fibres on x = 0) is the same thing with identical halves: AU4 moves all
        # of it, L4 only its left half and the midline at half strength.
        if side == "R":
            bone, skin = bone * _MIRROR, skin * _MIRROR
        verts = topo.block_vertices(mu.block.rows, mu.block.cols, side)
        try:
            form = kind.compile(ActuatorContext(f"{mname}.{side}", side, mu, bone, skin, verts, rest, params, face, topo))
        except (ValueError, IndexError, KeyError) as exc:  # the kind refused its params on this face
            raise CompileError(f"muscle {mname}: {exc}", ("muscles", mname, "params")) from None
        self._columns.pop(k, None)
        self._nonlinear = [(kk, f) for kk, f in self._nonlinear if kk != k]
        self._fibre_count[k] = 0
        if isinstance(form, FibreForm):
            # Fibres of one muscle share its c, so their fields sum into one operator column.
            fld = np.asarray(form.weights, dtype=np.float64) @ np.asarray(form.vectors, dtype=np.float64)
            self._fibre_count[k] = len(form.vectors)
        elif isinstance(form, FieldForm):
            fld = np.asarray(form.field, dtype=np.float64)
        if isinstance(form, (FibreForm, FieldForm)):
            fld = fld * np.where(topo.side[verts] == 0, 0.5, 1.0)[:, None]
            nz = np.flatnonzero(np.any(fld != 0.0, axis=1))
            r3 = (verts[nz, None].astype(np.int64) * 3 + np.arange(3)[None, :]).ravel()
            self._columns[k] = (r3, fld[nz].ravel())
        elif isinstance(form, NonlinearForm):
            self._nonlinear.append((k, form))
        else:
            raise TypeError(f"actuator kind {mu.kind!r} returned {type(form).__name__}")

    def _build_operator(self) -> None:
        V, K = self.mesh.skin.n_vertices, len(self.actuators)
        ks = sorted(self._columns)
        rows = [self._columns[k][0] for k in ks]
        data = [self._columns[k][1] for k in ks]
        cols = [np.full(len(self._columns[k][0]), k, dtype=np.int64) for k in ks]
        cat = lambda parts, dt: np.concatenate(parts).astype(dt) if parts else np.zeros(0, dt)  # noqa: E731
        self.n_fibres = sum(self._fibre_count.values())
        #: The linear part of the deformation (eq. 4 for every muscle, and any other linear kind).
        self.operator = DisplacementOperator(
            sp.csr_matrix((cat(data, np.float32), (cat(rows, np.int64), cat(cols, np.int64))), shape=(3 * V, K))
        )

    def recompile_muscles(self, names, face: FaceRig | None = None) -> None:
        """Recompile only the muscles ``names`` (both sides), keeping every other actuator's column.

        For an editor: after lattice points inside their blocks moved (:meth:`set_skin_rest`), or with
        ``face`` (same muscle names, same lattice shape) after their fibres, radius, d or block changed.
        """
        if face is not None:
            if list(face.muscles) != list(self.face.muscles) or face.lattice.shape != self.face.lattice.shape:
                raise FacsError("recompile_muscles: the face's muscles or lattice shape changed; build a new Rig")
            self.face = face
        for mname in names:
            for k, side in self._base_index[mname]:
                self.upper[k] = self.face.muscles[mname].max_stretch
                self._compile_actuator(k, mname, side)
        self._build_operator()

    def set_skin_rest(self, positions: np.ndarray) -> None:
        """Move the rest skin to ``positions`` (V_skin, 3) cm (same topology); the muscles compiled
        before keep their columns until :meth:`recompile_muscles`."""
        n = self.mesh.n_skin
        self.mesh.rest[:n] = positions
        self._rest32[:n] = positions

    def muscles_at(self, vertices) -> list[str]:
        """Names of the muscles whose lattice block (on either side) holds any of skin ``vertices``."""
        topo = self.mesh.skin
        v = np.asarray(list(vertices), dtype=np.int64)
        r, c = topo.row[v], topo.col[v]
        out = []
        for mname, mu in self.face.muscles.items():
            (r0, r1), (c0, c1) = mu.block.rows, mu.block.cols
            if np.any((r >= r0) & (r <= r1) & (c >= c0) & (c <= c1)):
                out.append(mname)
        return out

    # -- AU table ----------------------------------------------------------------------------------
    def _compile_aus(self, aus: dict[int, ActionUnit]) -> None:
        self.au_numbers = tuple(sorted(aus))
        self._au_index = {n: a for a, n in enumerate(self.au_numbers)}
        self.action_units = {n: aus[n] for n in self.au_numbers}
        K, A = len(self.actuators), len(self.au_numbers)
        # c = left_table @ u_left + right_table @ u_right: .L actuators follow the left side, .R the right.
        self._left = np.zeros((K, A), dtype=np.float64)
        self._right = np.zeros((K, A), dtype=np.float64)
        self._rot = np.zeros((A, len(CHANNELS)), dtype=np.float64)
        #: AU number -> muscles it drives that this face lacks; such an AU cannot be posed on this face.
        self.unavailable: dict[int, list[str]] = {}
        for a, n in enumerate(self.au_numbers):
            au = aus[n]
            for mname, w in au.muscles.items():
                if mname not in self._base_index:
                    self.unavailable.setdefault(n, []).append(mname)
                    continue
                for k, side in self._base_index[mname]:
                    (self._left if side == "L" else self._right)[k, a] += w
            self._rot[a] = [
                getattr(au.rotations, ch) if ch in ROTATION_CHANNELS else getattr(au.translations, ch) for ch in CHANNELS
            ]

    def check_aus(self, refs) -> None:
        """Raise FacsError for an AU this rig cannot pose (unknown, or driving muscles the face lacks)."""
        for ref in refs:
            if ref.number not in self._au_index:
                known = [f"AU{n}" for n in self.au_numbers]
                raise FacsError(f"unknown AU {ref}" + did_you_mean(f"AU{ref.number}", known))
            if ref.number in self.unavailable:
                missing = ", ".join(self.unavailable[ref.number])
                raise FacsError(f"{ref} drives muscle(s) {missing}, which face {self.face.face!r} does not have")

    def intensity_vectors(self, intensities: dict[AURef, float]) -> tuple[np.ndarray, np.ndarray]:
        """(A,) left and right intensity vectors from AU intensities; a bilateral AU adds to both sides."""
        self.check_aus([ref for ref, v in intensities.items() if v])
        left = np.zeros(len(self.au_numbers))
        right = np.zeros(len(self.au_numbers))
        for ref, v in intensities.items():
            if not v:
                continue
            a = self._au_index[ref.number]
            if ref.side in ("", "L"):
                left[a] += v
            if ref.side in ("", "R"):
                right[a] += v
        return left, right

    def coefficients(self, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        """(K,) float64 summed, unclamped stretch factors for per-side AU intensity vectors."""
        return self._left @ left + self._right @ right

    def rotations(self, left: np.ndarray, right: np.ndarray) -> dict[str, float]:
        """Motion channels: rotations in degrees, ``head_forward`` in cm (no side: the mean of both
        sides' intensities)."""
        values = ((left + right) / 2) @ self._rot
        return {ch: float(v) for ch, v in zip(CHANNELS, values)}

    def clamp(self, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Clamped (K,) float32 coefficients and a (K,) bool mask of the ones that were out of [-1, d]."""
        out = np.clip(c, self.lower, self.upper).astype(np.float32)
        return out, np.abs(out - c) > 1e-7

    # -- deformation -------------------------------------------------------------------------------
    def deform(self, c: np.ndarray, rotations: dict[str, float] | None = None) -> np.ndarray:
        """(V, 3) float32 vertices for clamped coefficients ``c`` (K,) and rotation channels (degrees)."""
        rot = rotations or {}
        V = self.mesh.n_skin
        out = self._rest32.copy()
        skin = out[:V]
        c = np.asarray(c, dtype=np.float32)
        if self.operator.nnz:
            self.operator.accumulate(c, skin)
        for k, form in self._nonlinear:
            if c[k] != 0.0:
                form.apply(skin, float(c[k]))
        jaw = rot.get("jaw", 0.0)
        if self.jaw is not None and jaw:
            self.jaw.apply(skin, jaw)
            for p in self._parts_by_attach.get("jaw", ()):
                s, e = p.vertices
                out[s:e] = self.jaw.rotate(out[s:e], jaw)
        yaw, pitch = rot.get("eyes_yaw", 0.0), rot.get("eyes_pitch", 0.0)
        if yaw or pitch:
            from scipy.spatial.transform import Rotation

            # Yaw about +y, pitch about -x (pitch > 0 looks up): R = Ry(yaw) @ Rx(-pitch).
            R = Rotation.from_euler("YX", [yaw, -pitch], degrees=True).as_matrix()
            for p in self._parts_by_attach.get("eye", ()):
                s, e = p.vertices
                out[s:e] = ((out[s:e] - p.pivot) @ R.T + p.pivot).astype(np.float32)
        hy, hp, hr = rot.get("head_yaw", 0.0), rot.get("head_pitch", 0.0), rot.get("head_roll", 0.0)
        forward = rot.get("head_forward", 0.0)
        if (hy or hp or hr or forward) and self.face.neck is not None:
            from scipy.spatial.transform import Rotation

            # Intrinsic yaw (+y), pitch (-x: up), roll (-z: crown to the left): R = Ry @ Rx @ Rz.
            R = Rotation.from_euler("YXZ", [hy, -hp, -hr], degrees=True).as_matrix()
            axis, angle = rotation_axis_angle(R)
            pivot = np.asarray(self.face.neck.pivot)
            # Above the neck pivot the head moves rigidly; below it the neck bends, turning each point
            # by its share of the angle, so the lattice's last row (the neck's cut) stays in place.
            moved = rotate_weighted(out, axis, angle * self._neck_levels, pivot, index=self._neck_level_of)
            if forward:
                shift = R @ np.array([0.0, 0.0, forward])
                for k in range(3):  # plane by plane, as in rotate_weighted
                    moved[:, k] += self._neck_weights * shift[k]
            out[:] = moved
        return out

    def solve(self, intensities: dict[AURef, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[str, float]]:
        """AU intensities -> (clamped c (K,) float32, clamped mask (K,) bool, summed c (K,), rotations).

        AUs driving the same muscle are summed, then clamped to [-1, d]; the jaw is clamped to
        0..max_open_deg.
        """
        left, right = self.intensity_vectors(intensities)
        raw = self.coefficients(left, right)
        c, mask = self.clamp(raw)
        rot = self.rotations(left, right)
        if self.jaw is not None:
            rot["jaw"] = min(max(rot["jaw"], 0.0), self.jaw.max_open_deg)
        return c, mask, raw, rot

    def pose(self, intensities: dict[AURef, float] | str) -> Pose:
        """Pose the head at AU intensities (a dict or inline text such as ``"AU6+AU12C"``)."""
        if isinstance(intensities, str):
            intensities = parse_au_list(intensities)
        c, mask, _, rot = self.solve(intensities)
        names = tuple(self.actuators[k] for k in np.flatnonzero(mask))
        return Pose(self.deform(c, rot), c, names, rot)

    @property
    def rest(self) -> np.ndarray:
        """(V, 3) float32 rest positions."""
        return self._rest32.copy()

    @property
    def nonlinear_actuators(self) -> tuple[int, ...]:
        """Indices (into ``actuators``) of the actuators outside the linear operator (sphincters, the jaw...)."""
        return tuple(k for k, _ in self._nonlinear)

    @property
    def neck_weights(self) -> np.ndarray:
        """(V,) float64 copy of each vertex's share of a head motion (AU51-58): see :func:`neck_weights`."""
        return self._neck_weights.copy()

    def landmark(self, vertices: np.ndarray, name: str) -> np.ndarray:
        """(3,) position of landmark ``name`` ("mouth_corner.L", "mouth_corner.R" or a midline name)."""
        base, _, side = name.partition(".")
        if base not in self.face.landmarks:
            raise FacsError(f"unknown landmark {name!r}" + did_you_mean(base, self.face.landmarks))
        lm = self.face.landmarks[base]
        return vertices[self.mesh.skin.index(lm.row, lm.col, side or LEFT)]


def load_rig(
    face: str | Path | FaceRig | None = None,
    library: Library | None = None,
    *,
    aus: Mapping[int, ActionUnit] | None = None,
    plugins: Plugins | None = None,
) -> Rig:
    """Compile a face against AUs; the one way code builds a rig.

    Parameters
    ----------
    face : a face name or face .yaml file (see :func:`facs_engine.targets.resolve_face`), a
        validated FaceRig, or None (the library's default face).
    library : where a face name is looked up and the AUs come from; default: the shipped library,
        loaded only when ``face`` or ``aus`` needs it.
    aus : AU number -> ActionUnit, instead of the library's AUs.
    plugins : the plugin manager whose actuator kinds compile the muscles (default: the process's).
    """
    from .plugins import default_plugins

    plugins = plugins or default_plugins()
    if library is None and not (isinstance(face, FaceRig) and aus is not None):
        from .library import load_library

        library = load_library(plugins=plugins)
    if not isinstance(face, FaceRig):
        from .targets import resolve_face

        face = resolve_face(face, library)
    return Rig(face, dict(library.action_units() if aus is None else aus), plugins.actuator_kinds())


def neck_weights(mesh: FaceMesh, face: FaceRig) -> np.ndarray:
    """(V,) share of a head motion each vertex takes: 1 at and above the neck pivot, falling smoothly
    to 0 at the lowest skin row; eyes and teeth move with the head."""
    w = np.ones(len(mesh.rest))
    if face.neck is None:
        return w
    y = mesh.rest[: mesh.n_skin, 1]
    top, bottom = face.neck.pivot[1], float(y.min())
    if top > bottom:
        t = np.clip((y - bottom) / (top - bottom), 0.0, 1.0)
        w[: mesh.n_skin] = t * t * (3.0 - 2.0 * t)
    return w
