"""The whole head as one triangle mesh: mirrored lattice skin plus placed eyes and teeth."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .components import eyeball, teeth_row
from .lattice import SkinTopology, build_topology, lattice_positions
from .models.face import EyeComponent, FaceRig
from .transforms import place


@dataclass(frozen=True)
class Part:
    """A contiguous piece of the mesh.

    name : "skin", "eye.L", "eye.R", or the component's name
    group : OBJ group ("skin", "eyes", "teeth")
    attach : what moves it: "skin" (muscles, jaw), "skull", "jaw", or "eye" (rotates about ``pivot``)
    vertices, triangles : (start, stop) ranges into the mesh arrays
    materials : ((material, first triangle, end triangle), ...) absolute triangle ranges
    pivot : (3,) float64 rotation centre (an eye's centre), or None
    """

    name: str
    group: str
    attach: str
    vertices: tuple[int, int]
    triangles: tuple[int, int]
    materials: tuple[tuple[str, int, int], ...]
    pivot: np.ndarray | None = None


@dataclass(frozen=True)
class FaceMesh:
    """Rest geometry and fixed topology of a head.

    rest : (V, 3) float64, cm; triangles : (T, 3) int32; the skin occupies vertices 0..skin.n_vertices-1.
    row_params, col_params : (n,), (m,) float64 design-lattice coordinate of each skin row and column
    (the index itself unless the face was refined): the appearance maps' (v, u), see :mod:`facs_engine.uv`.
    """

    rest: np.ndarray
    triangles: np.ndarray
    parts: tuple[Part, ...]
    skin: SkinTopology
    iris_colors: dict[str, tuple[float, float, float]]
    row_params: np.ndarray | None = None
    col_params: np.ndarray | None = None

    @property
    def n_skin(self) -> int:
        return self.skin.n_vertices

    def part(self, name: str) -> Part:
        for p in self.parts:
            if p.name == name:
                return p
        raise KeyError(name)


def skin_material_ranges(face: FaceRig, topo: SkinTopology) -> tuple[tuple[str, int, int], ...]:
    """Runs of skin triangles by material: "skin", or a ``skin_materials`` name for the quads whose four
    corners lie in one of its blocks (on either half). Triangle order is kept (the normals' crease
    rule indexes it), so a region becomes a few runs per lattice row."""
    T = len(topo.triangles)
    material = np.zeros(T, dtype=np.int32)  # 0: skin
    names = ["skin", *face.skin_materials]
    quad_tris = topo.quad_triangles.reshape(-1, 2)
    corners = np.stack([topo.ring[:-1], np.roll(topo.ring, -1, axis=1)[:-1], topo.ring[1:], np.roll(topo.ring, -1, axis=1)[1:]], -1)
    corners = corners.reshape(-1, 4)
    r, c = topo.row[corners], topo.col[corners]
    for k, blocks in enumerate(face.skin_materials.values(), start=1):
        for b in blocks:
            inside = ((r >= b.rows[0]) & (r <= b.rows[1]) & (c >= b.cols[0]) & (c <= b.cols[1])).all(axis=1)
            material[quad_tris[inside].ravel()] = k
    edges = np.flatnonzero(np.diff(material)) + 1
    starts, ends = np.r_[0, edges], np.r_[edges, T]
    return tuple((names[material[a]], int(a), int(b)) for a, b in zip(starts, ends))


def build_face_mesh(face: FaceRig) -> FaceMesh:
    """Mirror the lattice, triangulate it, and place every component (eyes mirrored to both sides)."""
    n, m = face.lattice.shape
    topo = build_topology(n, m)
    verts = [lattice_positions(face.lattice)]
    tris = [topo.triangles]
    nv, nt = len(verts[0]), len(tris[0])
    parts = [Part("skin", "skin", "skin", (0, nv), (0, nt), skin_material_ranges(face, topo))]
    iris_colors: dict[str, tuple[float, float, float]] = {}
    for name, comp in face.components.items():
        if isinstance(comp, EyeComponent):
            geo = eyeball(comp)
            placements = [("L", False)] + ([("R", True)] if comp.mirror else [])
            group, attach = "eyes", "eye"
        else:
            geo = teeth_row(comp)
            placements = [("", False)]
            group, attach = "teeth", comp.attach
        for side, mirrored in placements:
            pname = f"{name}.{side}" if side else name
            v = place(geo.vertices, comp.place, mirror=mirrored)
            t = geo.triangles[:, [0, 2, 1]] if mirrored else geo.triangles
            pivot = place(np.zeros((1, 3)), comp.place, mirror=mirrored)[0] if attach == "eye" else None
            mats = tuple((mat, nt + a, nt + b) for mat, a, b in geo.materials)
            parts.append(Part(pname, group, attach, (nv, nv + len(v)), (nt, nt + len(t)), mats, pivot))
            if isinstance(comp, EyeComponent):
                iris_colors[pname] = comp.iris_color
            verts.append(v)
            tris.append(t + nv)
            nv += len(v)
            nt += len(t)
    lat = face.lattice
    rp = np.asarray(lat.row_params if lat.row_params is not None else np.arange(n), dtype=np.float64)
    cp = np.asarray(lat.col_params if lat.col_params is not None else np.arange(m), dtype=np.float64)
    return FaceMesh(
        np.concatenate(verts), np.concatenate(tris).astype(np.int32), tuple(parts), topo, iris_colors, rp, cp
    )
