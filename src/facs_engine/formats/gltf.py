"""glTF 2.0 writer from arrays: one skinned mesh with morph targets and an animation, as .glb or .gltf + .bin.

Pure numpy + json + struct (pygltflib would only wrap the same JSON dicts). Every primitive shares the
mesh's vertex arrays (POSITION, NORMAL, TEXCOORD_0, JOINTS_0, WEIGHTS_0 and the morph targets) and has
its own indices and material, so the vertex order is the engine's. Morph target deltas are written as
sparse accessors when that is smaller (most AUs move a small part of the head), and as accessors with
no buffer view (all zeros, no bytes) when a target has no delta of that kind.
"""

from __future__ import annotations

import hashlib
import json
import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

FLOAT, UNSIGNED_SHORT, UNSIGNED_INT = 5126, 5123, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
_TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4", 16: "MAT4"}
_GLB_MAGIC, _JSON_CHUNK, _BIN_CHUNK = 0x46546C67, 0x4E4F534A, 0x004E4942


@dataclass(frozen=True)
class Material:
    """PBR metallic-roughness: base colour (4,) linear RGBA, metallic and roughness in 0..1."""

    base_color: tuple[float, float, float, float]
    metallic: float = 0.0
    roughness: float = 0.5


@dataclass(frozen=True)
class Primitive:
    """Triangles (T, 3) of the shared vertex arrays drawn with one material."""

    name: str
    triangles: np.ndarray
    material: str


@dataclass(frozen=True)
class Target:
    """A morph target: name, position deltas (V, 3) float32 and normal deltas (V, 3) float32 (or None)."""

    name: str
    positions: np.ndarray
    normals: np.ndarray | None = None


@dataclass(frozen=True)
class Node:
    """A joint: name, parent index into the joint list (-1: a scene root), rest translation (3,) and
    rotation (4,) quaternion (x, y, z, w), inverse bind matrix (4, 4) (column vectors, as numpy)."""

    name: str
    parent: int
    translation: np.ndarray
    rotation: np.ndarray
    inverse_bind: np.ndarray


@dataclass(frozen=True)
class Animation:
    """Sampled LINEAR animation: times (F,) s, weights (F, M) or None, and per joint index either
    rotations (F, 4) and/or translations (F, 3)."""

    name: str
    times: np.ndarray
    weights: np.ndarray | None = None
    rotations: dict[int, np.ndarray] = field(default_factory=dict)
    translations: dict[int, np.ndarray] = field(default_factory=dict)


@dataclass(frozen=True)
class Scene:
    """Everything one file holds. Vertex arrays: positions (V, 3), normals (V, 3) unit, uv (V, 2) or None,
    joints (V, 4) uint16 and weights (V, 4) float32 (with ``nodes``) — all float32 in the file's units."""

    name: str
    positions: np.ndarray
    normals: np.ndarray
    primitives: list[Primitive]
    materials: dict[str, Material]
    uv: np.ndarray | None = None
    targets: list[Target] = field(default_factory=list)
    default_weights: np.ndarray | None = None
    nodes: list[Node] = field(default_factory=list)
    joints: np.ndarray | None = None
    weights: np.ndarray | None = None
    animation: Animation | None = None
    extras: dict = field(default_factory=dict)


class _Builder:
    """Accumulates the JSON document and the one binary buffer (4-byte aligned views)."""

    def __init__(self) -> None:
        self.doc: dict = {"asset": {"version": "2.0", "generator": "facs-engine"}, "buffers": [], "bufferViews": [], "accessors": []}
        self.chunks: list[bytes] = []
        self.length = 0
        self._dedupe: dict[bytes, int] = {}

    def view(self, data: bytes, target: int | None = None) -> int:
        pad = (-self.length) % 4
        if pad:
            self.chunks.append(b"\0" * pad)
            self.length += pad
        bv = {"buffer": 0, "byteOffset": self.length, "byteLength": len(data)}
        if target is not None:
            bv["target"] = target
        self.chunks.append(data)
        self.length += len(data)
        self.doc["bufferViews"].append(bv)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, array: np.ndarray, ctype: int, target: int | None = None, bounds: bool = False, share: bool = False) -> int:
        """An accessor over a new buffer view of (N,) or (N, k) ``array``; ``share`` reuses an equal one."""
        a = np.ascontiguousarray(array, dtype={FLOAT: np.float32, UNSIGNED_SHORT: np.uint16, UNSIGNED_INT: np.uint32}[ctype])
        key = hashlib.sha1(a.tobytes() + str((a.shape, ctype, target, bounds)).encode()).digest() if share else None
        if key is not None and key in self._dedupe:
            return self._dedupe[key]
        k = 1 if a.ndim == 1 else a.shape[1]
        acc = {"bufferView": self.view(a.tobytes(), target), "componentType": ctype, "count": int(a.shape[0]), "type": _TYPES[k]}
        if bounds:
            acc.update(_bounds(a.reshape(len(a), k)))
        index = self._add(acc)
        if key is not None:
            self._dedupe[key] = index
        return index

    def delta_accessor(self, delta: np.ndarray) -> int:
        """A VEC3 float morph-target accessor: no buffer view if all zero, sparse when smaller, else dense."""
        d = np.ascontiguousarray(delta, dtype=np.float32)
        nz = np.flatnonzero(nonzero_rows(d)).astype(np.uint32)
        acc = {"componentType": FLOAT, "count": int(len(d)), "type": "VEC3"}
        bounds = _bounds(d[nz])
        if len(nz) < len(d):  # the untouched vertices' zeros count too
            bounds = {"min": [min(x, 0.0) for x in bounds["min"]], "max": [max(x, 0.0) for x in bounds["max"]]}
        acc.update(bounds)
        if len(nz) and len(nz) * 16 < len(d) * 12:
            acc["sparse"] = {
                "count": int(len(nz)),
                "indices": {"bufferView": self.view(nz.tobytes()), "componentType": UNSIGNED_INT},
                "values": {"bufferView": self.view(d[nz].tobytes())},
            }
        elif len(nz):
            acc["bufferView"] = self.view(d.tobytes(), ARRAY_BUFFER)
        return self._add(acc)

    def _add(self, acc: dict) -> int:
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def binary(self) -> bytes:
        return b"".join(self.chunks) + b"\0" * ((-self.length) % 4)


def nonzero_rows(a: np.ndarray) -> np.ndarray:
    """(N,) bool: rows of (N, 3) ``a`` with a non-zero entry (column by column: numpy's any(axis=1)
    over three columns is several times slower)."""
    return (a[:, 0] != 0) | (a[:, 1] != 0) | (a[:, 2] != 0)


def _bounds(a: np.ndarray) -> dict:
    if len(a) == 0:
        return {"min": [0.0] * a.shape[1], "max": [0.0] * a.shape[1]}
    # float32 values round-trip through JSON via their float64 repr, so min/max match the data exactly.
    return {"min": [float(x) for x in a.min(axis=0)], "max": [float(x) for x in a.max(axis=0)]}


def build(scene: Scene) -> tuple[dict, bytes]:
    """The glTF JSON document and its binary buffer for ``scene``."""
    b = _Builder()
    doc = b.doc
    attrs = {
        "POSITION": b.accessor(scene.positions, FLOAT, ARRAY_BUFFER, bounds=True),
        "NORMAL": b.accessor(scene.normals, FLOAT, ARRAY_BUFFER),
    }
    if scene.uv is not None:
        attrs["TEXCOORD_0"] = b.accessor(scene.uv, FLOAT, ARRAY_BUFFER)
    if scene.nodes:
        attrs["JOINTS_0"] = b.accessor(scene.joints, UNSIGNED_SHORT, ARRAY_BUFFER)
        attrs["WEIGHTS_0"] = b.accessor(scene.weights, FLOAT, ARRAY_BUFFER)
    targets = []
    for t in scene.targets:
        entry = {"POSITION": b.delta_accessor(t.positions)}
        if t.normals is not None:
            entry["NORMAL"] = b.delta_accessor(t.normals)
        targets.append(entry)

    mat_names = list(dict.fromkeys(p.material for p in scene.primitives))
    doc["materials"] = [
        {
            "name": name,
            "pbrMetallicRoughness": {
                "baseColorFactor": [float(x) for x in scene.materials[name].base_color],
                "metallicFactor": float(scene.materials[name].metallic),
                "roughnessFactor": float(scene.materials[name].roughness),
            },
        }
        for name in mat_names
    ]
    prims = []
    for p in scene.primitives:
        prim = {
            "attributes": attrs,
            "indices": b.accessor(np.asarray(p.triangles).ravel(), UNSIGNED_INT, ELEMENT_ARRAY_BUFFER),
            "material": mat_names.index(p.material),
            "mode": 4,
        }
        if targets:
            prim["targets"] = targets
        prims.append(prim)
    mesh = {"name": scene.name, "primitives": prims}
    if targets:
        mesh["extras"] = {"targetNames": [t.name for t in scene.targets]}
        if scene.default_weights is not None:
            mesh["weights"] = [float(w) for w in scene.default_weights]
    doc["meshes"] = [mesh]

    # Node 0: the mesh (a root without transform, as glTF wants for skinned meshes); joints follow.
    nodes = [{"name": scene.name, "mesh": 0}]
    roots = [0]
    off = 1
    for k, n in enumerate(scene.nodes):
        node = {"name": n.name}
        if np.any(n.translation != 0):
            node["translation"] = [float(x) for x in n.translation]
        if not np.allclose(n.rotation, (0, 0, 0, 1)):
            node["rotation"] = [float(x) for x in n.rotation]
        nodes.append(node)
        if n.parent < 0:
            roots.append(off + k)
        else:
            nodes[off + n.parent].setdefault("children", []).append(off + k)
    if scene.nodes:
        nodes[0]["skin"] = 0
        ibm = np.stack([n.inverse_bind.T for n in scene.nodes]).reshape(len(scene.nodes), 16)  # column-major
        root = next(k for k, n in enumerate(scene.nodes) if n.parent < 0)
        doc["skins"] = [{"name": "facs", "joints": list(range(off, off + len(scene.nodes))), "skeleton": off + root,
                         "inverseBindMatrices": b.accessor(ibm, FLOAT)}]
    doc["nodes"] = nodes
    doc["scenes"] = [{"name": scene.name, "nodes": roots}]
    doc["scene"] = 0

    an = scene.animation
    if an is not None and len(an.times) > 1:
        times = b.accessor(np.asarray(an.times), FLOAT, bounds=True)
        samplers, channels = [], []
        sampler_of: dict[int, int] = {}

        def channel(node: int, path: str, values: np.ndarray) -> None:
            out = b.accessor(values, FLOAT, share=True)
            if out not in sampler_of:
                sampler_of[out] = len(samplers)
                samplers.append({"input": times, "output": out, "interpolation": "LINEAR"})
            channels.append({"sampler": sampler_of[out], "target": {"node": node, "path": path}})

        if an.weights is not None and targets:
            channel(0, "weights", np.asarray(an.weights).ravel())
        for k, q in an.rotations.items():
            channel(off + k, "rotation", q)
        for k, t in an.translations.items():
            channel(off + k, "translation", t)
        if channels:
            doc["animations"] = [{"name": an.name, "samplers": samplers, "channels": channels}]
    if scene.extras:
        doc["asset"]["extras"] = scene.extras
    data = b.binary()
    doc["buffers"] = [{"byteLength": len(data)}]
    return doc, data


def glb_bytes(doc: dict, data: bytes) -> list[bytes]:
    """The chunks of a .glb file (header, JSON chunk padded with spaces, BIN chunk padded with zeros)."""
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * ((-len(text)) % 4)
    total = 12 + 8 + len(text) + (8 + len(data) if data else 0)
    parts = [struct.pack("<III", _GLB_MAGIC, 2, total), struct.pack("<II", len(text), _JSON_CHUNK), text]
    if data:
        parts += [struct.pack("<II", len(data), _BIN_CHUNK), data]
    return parts


def gltf_files(doc: dict, data: bytes, bin_name: str) -> tuple[bytes, bytes]:
    """(.gltf JSON text, .bin bytes) with the buffer pointing at ``bin_name`` beside it."""
    doc = dict(doc, buffers=[{"byteLength": len(data), "uri": bin_name}])
    return json.dumps(doc, indent=1).encode() + b"\n", data


def read_glb(path: str | Path) -> tuple[dict, bytes]:
    """(JSON document, BIN chunk) of a .glb file (for tests and tools)."""
    raw = Path(path).read_bytes()
    magic, version, total = struct.unpack_from("<III", raw, 0)
    if magic != _GLB_MAGIC or version != 2 or total != len(raw):
        raise ValueError(f"{path}: not a glTF 2.0 binary")
    n, _ = struct.unpack_from("<II", raw, 12)
    doc = json.loads(raw[20 : 20 + n])
    data = b""
    if 20 + n < len(raw):
        m, _ = struct.unpack_from("<II", raw, 20 + n)
        data = raw[28 + n : 28 + n + m]
    return doc, data
