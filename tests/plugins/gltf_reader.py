"""A small glTF client for the tests, independent of the writer: decode accessors (dense, sparse,
zero-filled) and evaluate the skinned, morphed mesh at an animation key, as a viewer would."""

from __future__ import annotations

import numpy as np

_DTYPE = {5126: np.float32, 5125: np.uint32, 5123: np.uint16, 5121: np.uint8}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def accessor(doc: dict, data: bytes, index: int) -> np.ndarray:
    acc = doc["accessors"][index]
    k, n, dt = _WIDTH[acc["type"]], acc["count"], _DTYPE[acc["componentType"]]

    def view(bv_index: int, offset: int, count: int, dtype, width: int) -> np.ndarray:
        bv = doc["bufferViews"][bv_index]
        start = bv.get("byteOffset", 0) + offset
        return np.frombuffer(data, dtype=dtype, count=count * width, offset=start).reshape(count, width).copy()

    out = view(acc["bufferView"], acc.get("byteOffset", 0), n, dt, k) if "bufferView" in acc else np.zeros((n, k), dt)
    if "sparse" in acc:
        sp = acc["sparse"]
        idx = view(sp["indices"]["bufferView"], sp["indices"].get("byteOffset", 0), sp["count"], _DTYPE[sp["indices"]["componentType"]], 1)[:, 0]
        out[idx] = view(sp["values"]["bufferView"], sp["values"].get("byteOffset", 0), sp["count"], dt, k)
    return out


def _quat_matrix(q) -> np.ndarray:
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def evaluate(doc: dict, data: bytes, key: int | None = None) -> np.ndarray:
    """(V, 3) positions of mesh 0 at animation key ``key`` (None: the file's default pose)."""
    mesh = doc["meshes"][0]
    prim = mesh["primitives"][0]
    pos = accessor(doc, data, prim["attributes"]["POSITION"]).astype(np.float64)
    weights = np.asarray(mesh.get("weights", [0.0] * len(prim.get("targets", []))), dtype=np.float64)
    nodes = [dict(n) for n in doc["nodes"]]
    if key is not None and "animations" in doc:
        an = doc["animations"][0]
        for ch in an["channels"]:
            out = accessor(doc, data, an["samplers"][ch["sampler"]]["output"]).astype(np.float64)
            node, path = ch["target"]["node"], ch["target"]["path"]
            if path == "weights":
                weights = out.reshape(-1, len(weights))[key]
            else:
                nodes[node][path] = out[key]
    for w, t in zip(weights, prim.get("targets", [])):
        if w:
            pos += w * accessor(doc, data, t["POSITION"])
    if "skin" not in nodes[0]:
        return pos
    parent = {c: i for i, n in enumerate(nodes) for c in n.get("children", [])}
    glob: dict[int, np.ndarray] = {}

    def world(i: int) -> np.ndarray:
        if i not in glob:
            L = np.eye(4)
            L[:3, :3] = _quat_matrix(nodes[i].get("rotation", [0, 0, 0, 1]))
            L[:3, 3] = nodes[i].get("translation", [0, 0, 0])
            glob[i] = world(parent[i]) @ L if i in parent else L
        return glob[i]

    skin = doc["skins"][0]
    ibm = accessor(doc, data, skin["inverseBindMatrices"]).reshape(-1, 4, 4).transpose(0, 2, 1)
    mats = np.stack([world(j) @ ibm[k] for k, j in enumerate(skin["joints"])])
    J = accessor(doc, data, prim["attributes"]["JOINTS_0"]).astype(np.int64)
    W = accessor(doc, data, prim["attributes"]["WEIGHTS_0"]).astype(np.float64)
    p = np.c_[pos, np.ones(len(pos))]
    out = np.zeros_like(pos)
    for s in range(4):
        out += W[:, s, None] * np.einsum("vij,vj->vi", mats[J[:, s]], p)[:, :3]
    return out
