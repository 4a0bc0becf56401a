"""The ``gltf`` back end: the head as one glTF 2.0 file with a morph target per AU side, joints and animation.

``--out`` names the file (``face.glb``), or a folder that gets ``<name>.glb`` (``<name>.gltf`` +
``<name>.bin`` with ``format=gltf``). Options (``--set KEY=VALUE``):

* ``format``: ``glb`` (default) or ``gltf`` (JSON + .bin beside it);
* ``units``: ``m`` (default, glTF's unit: positions scaled by 0.01) or ``cm`` (the engine's);
* ``mode``: ``auto`` (default: ``animation`` for more than one frame, else ``pose``), ``animation``
  (morph weights and joint rotations per frame, LINEAR), ``pose`` (the last frame as the mesh's default
  weights and the joints' rest transforms), ``rest`` (the rest mesh alone: no targets, no joints);
* ``names``: ``facs`` (targets ``AU12.L``, ``AU12.R``) or ``arkit`` (the 52 ARKit blendshapes of
  ``au_library/mappings/arkit52.yaml``, each the sum of its AUs' targets; shapes without an AU are
  zero targets; per-frame weights are the least-squares fit of the AU weights).

Frames where the engine clamps or turns a lid get *effective* weights fitted to the engine's pose.
What the morph targets and joints hold, and where they differ from the engine: ``facs_engine.morphs``,
``docs/gltf.md``.
Files are written atomically: a failed run leaves nothing new on disk.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict

from facs_engine.backend import Backend
from facs_engine.errors import FacsError
from facs_engine.formats import gltf
from facs_engine.frame import Frame, SequenceInfo
from facs_engine.morphs import JointPose, MorphRig
from facs_engine.normals import VertexNormals
from facs_engine.uv import skin_uv

try:  # the formats-obj helper moves the atomic writer into the core (issue 8 item 6)
    from facs_engine.atomic import write_atomic
except ImportError:  # pragma: no cover - until that merge
    from .atomic import write_atomic

from .materials import MATERIALS, OTHER_MATERIAL

UNIT_SCALE = {"m": 0.01, "cm": 1.0}


class GltfBackend(Backend):
    name = "gltf"
    description = "glTF 2.0 (.glb or .gltf + .bin): morph target per AU side, jaw/eye/head joints, animation"

    class Options(BaseModel):
        model_config = ConfigDict(extra="forbid")

        format: Literal["glb", "gltf"] = "glb"
        units: Literal["m", "cm"] = "m"
        mode: Literal["auto", "animation", "pose", "rest"] = "auto"
        names: Literal["facs", "arkit"] = "facs"

    @classmethod
    def check_output(cls, out: Path) -> None:
        # --out is the file itself (x.glb) or the folder to write <name>.glb into.
        from facs_engine.output_paths import check_output_file, check_output_folder

        (check_output_file if out.suffix.lower() in (".glb", ".gltf") else check_output_folder)(out)

    def start(self, info: SequenceInfo) -> None:
        if info.rig is None:
            raise FacsError("backend gltf: the sequence carries no rig (SequenceInfo.rig) to export")
        self.info = info
        self.path = self._target_path(info.name)
        self.morph_rig = MorphRig(info.rig) if self.options.mode != "rest" else None
        #: per frame: (M,) effective AU-target weights and the joints' pose
        self._weights: list[np.ndarray] = []
        self._poses: list[JointPose] = []

    def frame(self, frame: Frame) -> None:
        mr = self.morph_rig
        if mr is None:
            self._weights.append(np.zeros(0))
            return
        still = not any(frame.rotations.values())
        w = mr.effective_weights(mr.weights(frame.intensities), frame.coefficients, frame.vertices if still else None)
        self._weights.append(w)
        self._poses.append(mr.joint_pose(frame.rotations))

    def finish(self, error: BaseException | None) -> None:
        if error is not None or not self._weights:
            return
        doc, data = gltf.build(self.scene())
        self.path.parent.mkdir(parents=True, exist_ok=True)  # only now: a failed run creates nothing
        if self.options.format == "glb":
            write_atomic(self.path, gltf.glb_bytes(doc, data))
        else:
            bin_path = self.path.with_suffix(".bin")
            text, data = gltf.gltf_files(doc, data, bin_path.name)
            write_atomic(bin_path, data)
            write_atomic(self.path, text)

    # -- the scene ---------------------------------------------------------------------------------
    def _target_path(self, name: str) -> Path:
        suffix = "." + self.options.format
        out = self.out if self.out is not None else Path("out")
        if out.suffix.lower() in (".glb", ".gltf"):
            if out.suffix.lower() != suffix:
                raise FacsError(f"backend gltf: --out {out} does not end in {suffix} (format={self.options.format})")
            return out
        return out / f"{name}{suffix}"

    def scene(self) -> gltf.Scene:
        """The gltf.Scene of the collected frames (in the file's units)."""
        info, opts = self.info, self.options
        mesh = info.mesh
        s = UNIT_SCALE[opts.units]
        rest = mesh.rest.astype(np.float64)
        normals_of = VertexNormals(len(rest), mesh.triangles, mesh.skin, info.creases)
        rest_normals = _unit(normals_of(rest))
        normal_deltas = _NormalDeltas(normals_of, rest)
        prims, materials = _primitives(mesh)
        extras = {"face": info.face, "fps": info.fps, "units": opts.units, "source": "facs-engine"}
        uv = np.zeros((len(rest), 2), dtype=np.float32)  # eyes and teeth: (0, 0), unused by their materials
        uv[: mesh.skin.n_vertices] = skin_uv(mesh)
        common = dict(name=info.name, positions=rest * s, normals=rest_normals, primitives=prims,
                      materials=materials, uv=uv, extras=extras)
        if opts.mode == "rest":
            return gltf.Scene(**common)

        mr = self.morph_rig
        names, deltas, weights = self._targets_and_weights(mr)
        targets = []
        for name, d in zip(names, deltas):
            targets.append(gltf.Target(name, (d * s).astype(np.float32), normal_deltas(d)))

        poses = self._poses
        mode = opts.mode if opts.mode != "auto" else ("animation" if len(poses) > 1 else "pose")
        shown = poses[-1] if mode == "pose" else mr.joint_pose({})
        nodes = []
        for k, j in enumerate(mr.joints):
            ibm = np.eye(4)
            ibm[:3, 3] = -j.bind * s
            nodes.append(gltf.Node(j.name, j.parent, shown.translations[k] * s, shown.rotations[k], ibm))
        animation = None
        if mode == "animation":
            times = np.arange(len(poses)) / info.fps
            rots = np.stack([p.rotations for p in poses], axis=1)  # (J, F, 4)
            trans = np.stack([p.translations for p in poses], axis=1) * s
            rest_pose = mr.joint_pose({})
            animation = gltf.Animation(
                info.name,
                times,
                weights,
                {k: _canonical_quaternions(rots[k]) for k in range(len(nodes)) if not np.allclose(rots[k], rest_pose.rotations[k])},
                {k: trans[k] for k in range(len(nodes)) if not np.allclose(trans[k], rest_pose.translations[k] * s)},
            )
        return gltf.Scene(
            **common,
            targets=targets,
            default_weights=weights[-1] if mode == "pose" else np.zeros(len(targets)),
            nodes=nodes,
            joints=mr.joint_indices,
            weights=mr.joint_weights,
            animation=animation,
        )

    def _targets_and_weights(self, mr: MorphRig) -> tuple[list[str], list[np.ndarray], np.ndarray]:
        """Target names, (V, 3) cm deltas and (F, M) per-frame weights for the chosen naming."""
        au_w = np.stack(self._weights)
        au_deltas = np.stack([t.delta for t in mr.targets]) if mr.targets else np.zeros((0,) + mr.rig.mesh.rest.shape)
        if self.options.names == "facs":
            return mr.target_names, list(au_deltas), au_w
        from facs_engine.mappings import arkit52

        table = arkit52()
        names = table.names
        # M[:, k]: the AU-target weights of ARKit shape k at full weight.
        M = np.zeros((len(mr.targets), len(names)))
        for k, name in enumerate(names):
            if name in table.shapes:
                M[:, k] = mr.weights(table.shapes[name])
        deltas = list(np.tensordot(M.T, au_deltas, axes=1)) if len(mr.targets) else [np.zeros_like(mr.rig.mesh.rest)] * len(names)
        weights = np.linalg.lstsq(M, au_w.T, rcond=None)[0].T if len(mr.targets) else np.zeros((len(au_w), len(names)))
        return names, deltas, weights


def _primitives(mesh) -> tuple[list[gltf.Primitive], dict[str, gltf.Material]]:
    """One primitive per (part, material), the palette's colours as PBR materials (iris per eye)."""
    prims: list[gltf.Primitive] = []
    materials: dict[str, gltf.Material] = {}
    for part in mesh.parts:
        runs: dict[str, list[np.ndarray]] = {}
        for mat, a, b in part.materials:
            runs.setdefault(mat, []).append(mesh.triangles[a:b])
        for mat, tris in runs.items():
            colour = MATERIALS.get(mat, OTHER_MATERIAL)[0]
            key = mat
            if mat == "iris" and part.name in mesh.iris_colors:
                colour, key = tuple(mesh.iris_colors[part.name]), f"iris.{part.name}"
            if key not in materials:
                materials[key] = pbr(colour, *MATERIALS.get(mat, OTHER_MATERIAL)[1:])
            prims.append(gltf.Primitive(f"{part.name}.{mat}", np.concatenate(tris), key))
    return prims, materials


def pbr(srgb: tuple[float, float, float], specular: float, shininess: float) -> gltf.Material:
    """A palette entry as PBR metallic-roughness: linear base colour, dielectric, and the roughness whose
    GGX lobe matches the Phong exponent (alpha = sqrt(2 / (n + 2)), roughness = sqrt(alpha))."""
    c = np.asarray(srgb, dtype=np.float64)
    linear = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    roughness = float(np.sqrt(np.sqrt(2.0 / (shininess + 2.0))))
    return gltf.Material((*[float(x) for x in linear], 1.0), 0.0, min(max(roughness, 0.0), 1.0))


class _NormalDeltas:
    """Morph-target NORMAL deltas: the change of the vertex normals (the engine's rule, creases included)
    when the target's full delta is added, computed only over the triangles the target moves."""

    def __init__(self, normals_of: VertexNormals, rest: np.ndarray):
        self.tris = normals_of.triangles
        self.rest = rest
        self.by_triangle = normals_of.matrix.T.tocsr()  # (T, V): row slices per target are cheap
        self.face0 = self._faces(rest, np.arange(len(self.tris)))
        self.sum0 = np.asarray(normals_of.matrix @ self.face0, dtype=np.float64)
        self.unit0 = _unit(self.sum0)

    def _faces(self, points: np.ndarray, tris: np.ndarray) -> np.ndarray:
        p = points[self.tris[tris]]
        n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return np.divide(n, length, out=np.zeros_like(n), where=length > 0)

    def __call__(self, delta: np.ndarray) -> np.ndarray:
        """(V, 3) float32 normal deltas for a (V, 3) cm position delta."""
        out = np.zeros(delta.shape, dtype=np.float32)
        moved = gltf.nonzero_rows(delta)
        if not moved.any():
            return out
        t = self.tris
        tris = np.flatnonzero(moved[t[:, 0]] | moved[t[:, 1]] | moved[t[:, 2]])
        change = self._faces(self.rest + delta, tris) - self.face0[tris]
        sub = self.by_triangle[tris]
        rows = np.unique(sub.indices)
        summed = self.sum0[rows] + np.asarray(sub.T @ change)[rows]
        out[rows] = _unit(summed) - self.unit0[rows]
        return out


def _unit(n: np.ndarray) -> np.ndarray:
    """(V, 3) float32 unit normals; a vertex no face touches gets +z (glTF wants every normal unit length)."""
    n = np.asarray(n, dtype=np.float64)
    length = np.sqrt(np.einsum("ij,ij->i", n, n))
    out = np.divide(n, length[:, None], out=np.zeros_like(n), where=length[:, None] > 1e-12).astype(np.float32)
    out[length <= 1e-12] = (0.0, 0.0, 1.0)
    return out


def _canonical_quaternions(q: np.ndarray) -> np.ndarray:
    """(F, 4) quaternions with consecutive keys in the same hemisphere (LINEAR interpolation takes the short way)."""
    # Flipping key f flips its dot product with key f + 1 too, so the signs accumulate.
    flips = np.cumprod(np.r_[1.0, np.where(np.einsum("ij,ij->i", q[1:], q[:-1]) < 0, -1.0, 1.0)])
    return q * flips[:, None]
