"""The renderer shared by the ``headless`` and ``viewer`` back ends (moderngl, OpenGL 3.3 core).

* The mesh is uploaded once: a static index buffer, and dynamic position and normal buffers that are
  rewritten each frame only in the blocks of vertices that changed.
* Normals are recomputed every frame with :class:`facs_engine.normals.VertexNormals` (the paper's
  crease rule for the upper-lid edge, §5).
* Gouraud shading by default (the paper's): lighting per vertex in the vertex shader, colours
  interpolated; ``shading="phong"`` lights per fragment instead (``shaders/lighting.glsl``).
* Materials by triangle range (skin, sclera, iris with the mesh's iris colours, pupil, teeth); colours
  are given in sRGB and lit in linear light.
* Appearance (a face with an ``appearance:`` section, :mod:`.skin_maps`): the skin's albedo is sampled
  per pixel from the baked colour map at the per-vertex ``skin_uv``, and the frame's active wrinkle
  regions perturb the normal per pixel and darken the folds (``set_intensities``); eyes and teeth
  keep their materials. Without maps, the per-part materials (the lips as a material range).
* Lighting: a preset (:mod:`facs_engine.lighting`: ``default``, ``lab``, ``studio`` or a file) as uniforms.
* Anti-aliasing (``aa``): ``fxaa`` (the default) lights, encodes to sRGB in the shader (per vertex for
  Gouraud, per fragment for Phong) and writes a plain 8-bit image that a post-process pass
  (``shaders/fxaa.frag.glsl``) smooths; on a CPU rasteriser that costs a fraction of multisampling.
  ``msaa`` (``samples`` per pixel) and ``supersample`` > 1 keep the scene in linear light in an sRGB
  target, resolve and box-filter there and encode once at the end (``fxaa`` with ``supersample`` > 1
  is that path with ``samples`` MSAA, the look from before FXAA). ``none``: no anti-aliasing but
  the supersampling asked for.
* Cavities: the ambient-occlusion bake of :mod:`.occlusion`, per vertex. Back faces are lit two-sided
  but tinted a dark mouth red, so looking into the head through an opening never shows bright skin.
* Cameras: :mod:`.camera` (the paper's four views and the 2x2 ``four`` layout).

The passes, in order: ``render`` draws the scene into ``fbo_scene`` (MSAA when ``aa=msaa``) and
resolves it into the texture ``tex_scene``; ``present`` filters that (FXAA, or the box filter and
encoding) into a target: the offscreen ``fbo_out``, written upside down so that reading it back gives
the top row first with no copy, or a window. ``read`` = ``present`` + ``read_pixels``.

moderngl is imported lazily (by :mod:`.context`), so importing this module needs no GL.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Iterable

import numpy as np

from facs_engine.errors import FacsError
from facs_engine.face_mesh import FaceMesh
from facs_engine.normals import VertexNormals

from ..materials import MATERIALS, OTHER_MATERIAL
from . import shaders
from .camera import Camera, Framing, Viewport
from .color import linear_tuple, srgb_to_linear
from .occlusion import ambient_occlusion, with_floors
from .settings import SHADINGS, RenderSettings
from .skin_maps import FLAT_LEVELS, NO_REGIONS, ActiveRegions, SkinMaps, SkinTextures

#: Back faces (the inside of the head, seen through the mouth): a dark oral red, multiplied in.
BACK_TINT = (0.20, 0.06, 0.05)
WIRE_COLOR = (0.08, 0.10, 0.16)

_GL_SRGB8_ALPHA8 = 0x8C43
#: Texture units: 0 is the resolve pass's, the skin maps take the next two.
_COLOR_UNIT, _WRINKLE_UNIT = 1, 2
_GL_FRAMEBUFFER_SRGB = 0x8DB9
_GL_RGBA8 = 0x8058


@dataclass
class Timings:
    """Seconds spent, accumulated over frames."""

    normals: float = 0.0
    upload: float = 0.0
    draw: float = 0.0
    readback: float = 0.0
    frames: int = 0
    uploaded_bytes: int = 0


@dataclass(frozen=True)
class DrawRange:
    material: str
    kd: tuple[float, float, float]  # linear
    ks: float
    shininess: float
    first: int  # first index (3 * triangle)
    count: int  # indices
    mapped: bool = False  # albedo from the colour map (the skin of a face with appearance maps)


def draw_ranges(mesh: FaceMesh, mapped: bool = False) -> list[DrawRange]:
    """Triangle ranges by material in triangle order, iris colours per eye; adjacent equal ones merged.

    ``mapped``: the skin parts are one range that takes its albedo from the colour map (which carries
    the lips), with the skin's specular; the skin parts' inner materials are not drawn."""
    T = len(mesh.triangles)
    spans: list[tuple[int, int, str, tuple]] = []
    covered = np.zeros(T, dtype=bool)
    for part in mesh.parts:
        default = {"skin": "skin", "teeth": "teeth", "eyes": "sclera"}.get(part.group, part.group)
        a, b = part.triangles
        inner = sorted(part.materials, key=lambda m: m[1]) if not (mapped and part.group == "skin") else []
        pos = a
        for mat, ma, mb in inner:
            if ma > pos:
                spans.append((pos, ma, default, MATERIALS.get(default, OTHER_MATERIAL)))
            kd, ks, sh = MATERIALS.get(mat, OTHER_MATERIAL)
            if mat == "iris" and part.name in mesh.iris_colors:
                kd = tuple(mesh.iris_colors[part.name])
            spans.append((ma, mb, mat, (kd, ks, sh)))
            pos = max(pos, mb)
        if pos < b:
            spans.append((pos, b, default, MATERIALS.get(default, OTHER_MATERIAL)))
        covered[a:b] = True
    if not covered.all():
        for t0 in np.flatnonzero(np.diff(np.r_[0, (~covered).astype(int), 0]) == 1):
            t1 = t0 + int(np.argmax(covered[t0:])) if covered[t0:].any() else T
            spans.append((int(t0), int(t1), "other", OTHER_MATERIAL))
    spans.sort()
    out: list[DrawRange] = []
    for a, b, name, (kd, ks, sh) in spans:
        if b <= a:
            continue
        lin = tuple(float(x) for x in srgb_to_linear(kd))
        m = mapped and name == "skin"
        last = out[-1] if out else None
        if last and last.material == name and last.kd == lin and last.mapped == m and last.first + last.count == 3 * a:
            out[-1] = replace(last, count=last.count + 3 * (b - a))
        else:
            out.append(DrawRange(name, lin, float(ks), float(sh), 3 * a, 3 * (b - a), m))
    return out


def _half_height(cam: Camera) -> float:
    """Half the frame's height at the camera's target, cm."""
    return cam.half_height if cam.ortho else cam.distance * math.tan(math.radians(cam.fov) / 2)


def _set(prog, name: str, value) -> None:
    """Set a uniform if the program has it (GLSL drops the ones a program does not use)."""
    if name in prog:
        prog[name].value = value


class SceneRenderer:
    """Renders one FaceMesh to an offscreen image (or a window's framebuffer).

    ``set_vertices(v)`` then ``render(camera)`` then ``read()`` -> (H, W, 3) uint8 sRGB, top row first.
    ``settings``: a :class:`RenderSettings` (its fields may also be given as keywords, which win).
    ``context`` is a :class:`.context.GLContext`; without one a headless context of kind ``gl``
    is created (and released by :meth:`release`). ``maps``: the face's :class:`.skin_maps.SkinMaps`
    (``SkinMaps.from_rig(rig)``; None, or ``settings.appearance`` false: the per-part materials);
    then ``set_intensities(frame.intensities)`` before ``render`` shows the frame's wrinkles.
    """

    #: Vertices per upload block: a block is rewritten when any of its vertices moved.
    BLOCK = 256

    def __init__(
        self,
        mesh: FaceMesh,
        settings: RenderSettings | None = None,
        *,
        creases: Iterable[int] = (),
        gl: str = "auto",
        context=None,
        maps: SkinMaps | None = None,
        **overrides,
    ):
        if settings is None or overrides:
            from pydantic import ValidationError

            base = settings.model_dump() if settings is not None else {}
            try:
                settings = RenderSettings.model_validate({**base, **overrides})
            except ValidationError as exc:
                raise FacsError("render settings: " + "; ".join(
                    f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in exc.errors())) from None
        from .context import create_context

        self.settings = s = settings
        self.width, self.height = s.width, s.height
        self.supersample = s.supersample
        self.lighting = s.lighting_preset
        self.background = s.background_rgb if s.background is not None else tuple(float(c) for c in self.lighting.background)
        self.shading = s.shading or self.lighting.shading
        self.maps = maps if s.appearance else None
        self._textures: SkinTextures | None = None
        self._active: ActiveRegions = NO_REGIONS
        self.timings = Timings()
        self._own_context = context is None
        self.glc = create_context(gl) if context is None else context
        self.ctx = self.glc.ctx
        try:
            self._build(mesh, creases)
        except BaseException:
            self.release()  # what was made so far, and the context if it is ours
            raise

    def _build(self, mesh: FaceMesh, creases: Iterable[int]) -> None:
        s, ctx = self.settings, self.ctx
        #: True: the scene is drawn sRGB-encoded into a plain 8-bit target (aa fxaa/none, no supersampling).
        self.encoded = s.aa != "msaa" and self.supersample == 1
        # Multisampled: aa=msaa, and fxaa with supersampling (the linear path, as before FXAA).
        msaa = s.aa == "msaa" or (s.aa == "fxaa" and self.supersample > 1)
        self.samples = min(s.samples, int(ctx.max_samples)) if msaa and s.samples > 1 else 0

        V = mesh.rest.shape[0]
        self.n_vertices = V
        self.normals = VertexNormals(V, mesh.triangles, mesh.skin, tuple(creases))
        rest = np.ascontiguousarray(mesh.rest, dtype=np.float32)
        self.framing = Framing(rest)
        self.ranges = draw_ranges(mesh, mapped=self.maps is not None)
        self.mesh_triangles = np.ascontiguousarray(mesh.triangles, dtype=np.int32)

        self.glc.make_current()
        # The wrinkle shaders are programs of their own (made on first use, one per shading and number
        # of regions summed), drawn only on the triangles the frame's active regions can change:
        # llvmpipe pays for their code on every fragment, even where it is skipped.
        self.prog = {name: shaders.program(ctx, name, ENCODE=int(self.encoded), MAPPED=0, WRINKLES=0) for name in SHADINGS}
        # the mapped skin's (a program of its own: llvmpipe would fetch the map for every pixel of the others)
        self.prog_mapped = {name: shaders.program(ctx, name, ENCODE=int(self.encoded), MAPPED=1, WRINKLES=0) for name in SHADINGS} if self.maps else {}
        self._wrinkle_programs: dict[tuple[str, int, bool], tuple] = {}  # (shading, regions, mapped) -> (program, vao)
        self.prog_flat = shaders.program(ctx, "flat")
        # The final pass, offscreen (flipped, for a top-row-first readback) and into a window.
        self.prog_edges = None
        if self.encoded and s.aa == "fxaa":
            self.prog_final = shaders.program(ctx, "fullscreen", "fxaa", FLIP=1, EDGES=0)
            self.prog_final_encode = shaders.program(ctx, "fullscreen", "fxaa", FLIP=0, EDGES=0)
            self.prog_edges = shaders.program(ctx, "fullscreen", "fxaa", FLIP=1, EDGES=1)  # offscreen: two passes
        elif self.encoded:  # aa=none: offscreen reads the scene itself; a window gets a copy
            self.prog_final = None
            self.prog_final_encode = shaders.program(ctx, "fullscreen", "resolve", SS=1, ENCODE=0, FLIP=0)
        else:  # linear light: offscreen an sRGB output texture encodes in hardware, a window in the shader
            self.prog_final = shaders.program(ctx, "fullscreen", "resolve", SS=self.supersample, ENCODE=0, FLIP=1)
            self.prog_final_encode = shaders.program(ctx, "fullscreen", "resolve", SS=self.supersample, ENCODE=1, FLIP=0)

        self.ibo = ctx.buffer(np.ascontiguousarray(mesh.triangles, dtype=np.int32).tobytes())
        self.vbo_pos = ctx.buffer(reserve=V * 12, dynamic=True)
        self.vbo_nrm = ctx.buffer(reserve=V * 16, dynamic=True)
        # Skin (s, t, side) per vertex, static; zeros off the skin and for a face without maps.
        st = self.maps.attributes if self.maps is not None else np.zeros((V, 3), np.float32)
        self.vbo_st = ctx.buffer(np.ascontiguousarray(st, dtype=np.float32).tobytes())
        self._attrs = [(self.vbo_pos, "3f", "in_pos"), (self.vbo_nrm, "4f", "in_nrm"), (self.vbo_st, "3f", "in_st")]
        self.vao = {name: self._vao(prog, self.ibo) for name, prog in self.prog.items()}
        self.vao_rest: dict[str, object] = {}
        self._mapped_tris = np.zeros(0, np.int32)
        self._split: tuple[int, int] | None = None  # with maps: index counts (flat, detail) in ibo_rest
        # the wrinkled triangles' draws: (first, count, region slots, on the colour map) (SkinMaps.groups)
        self._groups: list[tuple[int, int, np.ndarray, bool]] = []
        self._group_bytes: list[tuple[bytes, bytes]] = []  # per group: its u_skin_map, u_atlas_rect
        if self.maps is not None:
            self._textures = SkinTextures(ctx, self.maps)
            self._flat_albedo = tuple(float(c) for c in self.maps.flat_albedo)
            self._mapped_tris = np.concatenate(
                [np.arange(r.first // 3, (r.first + r.count) // 3) for r in self.ranges if r.mapped] or [np.zeros(0, int)]
            ).astype(np.int32)
            size = max(len(self._mapped_tris), 1) * 12
            self.ibo_rest = ctx.buffer(reserve=size, dynamic=True)
            self.ibo_wrinkled = ctx.buffer(reserve=size, dynamic=True)
            # The Gouraud wrinkle program's per-vertex frame (skin_tangents.py), written while regions are active.
            self.vbo_tan = ctx.buffer(reserve=V * 24, dynamic=True)
            self.vao_rest = {name: (self._vao(self.prog[name], self.ibo_rest), self._vao(self.prog_mapped[name], self.ibo_rest)) for name in SHADINGS}
            self._split_mapped(NO_REGIONS)
        for prog in (*self.prog.values(), *self.prog_mapped.values()):
            self._set_lighting(prog)
        self.vao_flat = ctx.vertex_array(self.prog_flat, [(self.vbo_pos, "3f", "in_pos")], index_buffer=self.ibo, index_element_size=4)
        self.vao_final = ctx.vertex_array(self.prog_final, []) if self.prog_final is not None else None
        self.vao_final_encode = ctx.vertex_array(self.prog_final_encode, [])
        self.vao_edges = ctx.vertex_array(self.prog_edges, []) if self.prog_edges is not None else None

        self._make_targets()

        self._pos = np.zeros((V, 3), dtype=np.float32)
        self._nrm = np.zeros((V, 4), dtype=np.float32)
        self._nrm_next = np.zeros((V, 3), dtype=np.float32)  # this frame's normals, before the upload
        self._have = False
        self._tangents_stale = True  # vbo_tan is not of the current vertices
        if s.occlusion * self.lighting.occlusion > 0:
            ao = ambient_occlusion(ctx, self.ibo, rest, self.normals(rest), mesh.triangles, self.framing.lo, self.framing.hi)
        else:
            ao = np.ones(V, np.float32)
        self._nrm[:, 3] = with_floors(ao, mesh.parts, self.lighting.occlusion_floor or None)
        self.set_vertices(rest)
        self.timings = Timings()

    def _vao(self, prog, ibo, extra=()):
        """A vertex array of ``prog`` over ``ibo`` with the attributes it reads (GLSL drops the others)."""
        attrs = [a for a in (*self._attrs, *extra) if all(name in prog for name in a[2:])]
        return self.ctx.vertex_array(prog, attrs, index_buffer=ibo, index_element_size=4)

    def _wrinkle_program(self, shading: str, regions: int, mapped: bool) -> tuple:
        """(program, vao over ibo_wrinkled) of ``shading`` summing ``regions`` regions, with the colour map
        or without (``mapped``), made on first use."""
        key = (shading, regions, mapped)
        if key not in self._wrinkle_programs:
            prog = shaders.program(self.ctx, shading, ENCODE=int(self.encoded), MAPPED=int(mapped), WRINKLES=regions)
            self._set_lighting(prog)
            extra = [(self.vbo_tan, "3f 3f", "in_tan_s", "in_tan_t")]
            self._wrinkle_programs[key] = (prog, self._vao(prog, self.ibo_wrinkled, extra))
        return self._wrinkle_programs[key]

    def _set_lighting(self, prog) -> None:
        """The lighting preset's uniforms, once per program (a light it leaves out: zero radiance)."""
        L = self.lighting
        off = (0.0, 0.0, 1.0)
        values = {
            "KEY_DIR": L.key.unit_direction, "KEY": L.key.radiance,
            "FILL_DIR": L.fill.unit_direction if L.fill else off, "FILL": L.fill.radiance if L.fill else (0.0,) * 3,
            "RIM_DIR": L.rim.unit_direction if L.rim else off, "RIM": L.rim.radiance if L.rim else (0.0,) * 3,
            "SKY": L.sky, "GROUND": L.ground,
            "u_occlusion": self.settings.occlusion * L.occlusion,
            "u_back": BACK_TINT, "u_color": _COLOR_UNIT, "u_wrinkles": _WRINKLE_UNIT,
        }  # fmt: skip
        for name, value in values.items():
            _set(prog, name, value)

    # -- appearance --------------------------------------------------------------------------------
    def set_intensities(self, intensities: dict) -> None:
        """A frame's AU intensities (``Frame.intensities``, or AURef keys): the wrinkles it shows."""
        if self.maps is not None:
            self.set_wrinkle_weights(self.maps.weights(intensities))

    def set_wrinkle_weights(self, weights: np.ndarray) -> None:
        """(R, 2) [L, R] weight of every wrinkle region (``SkinMaps.weights``); zeros: no wrinkles."""
        if self.maps is None:
            return
        active = self.maps.active(weights)
        if active.regions != self._active.regions:
            self._split_mapped(active)
        self._active = active

    def _split_mapped(self, active: ActiveRegions) -> None:
        """Sort the mapped skin's triangles for ``active``'s regions: those no active region can change
        into ``ibo_rest``, first those the colour map is flat over (SkinMaps.color_detail: drawn without
        it), then the rest; those a region can change into ``ibo_wrinkled``, by draw group."""
        tris, mapped, detail = self.mesh_triangles, self._mapped_tris, self.maps.color_detail
        wrinkled, groups = self.maps.groups(active, mapped)
        # each group in two: where the colour map is flat (drawn without it), then where not
        pieces, self._groups, at = [], [], 0
        for first, count, slots in groups:
            part = wrinkled[first : first + count]
            for on_map in (False, True):
                piece = part[detail[part] == on_map]
                if len(piece):
                    self._groups.append((at, len(piece), slots, on_map))
                    pieces.append(piece)
                    at += len(piece)
        wrinkled = np.concatenate(pieces) if pieces else wrinkled
        rect = active.skin_rect
        size = rect[:, 2:] - rect[:, :2]
        size = np.where(size > 0, size, 1.0)
        skin_map = np.c_[1.0 / size, -rect[:, :2] / size].astype(np.float32)
        self._group_bytes = [(skin_map[g[2]].tobytes(), active.atlas_rect[g[2]].astype(np.float32).tobytes()) for g in self._groups]
        rest = np.setdiff1d(mapped, wrinkled)
        detail = self.maps.color_detail[rest]
        flat, rest = rest[~detail], rest[detail]
        self.ibo_rest.write(np.ascontiguousarray(tris[np.r_[flat, rest]], dtype=np.int32).tobytes())
        if len(wrinkled):
            self.ibo_wrinkled.write(np.ascontiguousarray(tris[wrinkled], dtype=np.int32).tobytes())
            self._tangents = self.maps.tangents.subset(np.unique(tris[wrinkled]))  # just the wrinkled triangles' vertices
            self._tangents_stale = True
        self._split = (3 * len(flat), 3 * len(rest))

    def _set_range(self, prog, r: DrawRange) -> None:
        _set(prog, "u_kd", r.kd)
        _set(prog, "u_ks", r.ks * self.lighting.specular)
        _set(prog, "u_shin", r.shininess)

    def _set_wrinkle_uniforms(self, prog, group: int) -> None:
        """The uniforms of draw group ``group``'s regions (``self._groups``): their weights and tiles."""
        slots = self._groups[group][2]
        skin_map, atlas_rect = self._group_bytes[group]
        prog["u_weight_l"].write(self._active.weight_l[slots].tobytes())
        prog["u_weight_r"].write(self._active.weight_r[slots].tobytes())
        prog["u_skin_map"].write(skin_map)
        prog["u_atlas_rect"].write(atlas_rect)

    # -- targets ----------------------------------------------------------------------------------
    def _make_targets(self) -> None:
        ctx = self.ctx
        W, H = self.width * self.supersample, self.height * self.supersample
        limit = int(ctx.info.get("GL_MAX_RENDERBUFFER_SIZE", 16384))
        if max(W, H) > limit:
            raise FacsError(f"render size {W}x{H} (with supersample {self.supersample}) exceeds the GL limit {limit}")
        self.render_size = (W, H)
        # Linear light is stored sRGB-encoded (8 bits, no banding): with GL_FRAMEBUFFER_SRGB on, writes
        # and the MSAA resolve encode, and sampling decodes. Half-float targets cost llvmpipe about 1.6x
        # the draw time with 4x MSAA. The hardware encoding itself costs llvmpipe per fragment, hence the
        # encoded path (aa fxaa/none) encodes in the shader and writes a plain 8-bit target.
        fmt = _GL_RGBA8 if self.encoded else _GL_SRGB8_ALPHA8
        self.tex_scene = ctx.texture((W, H), 4, internal_format=fmt)
        self.tex_scene.repeat_x = self.tex_scene.repeat_y = False  # FXAA's taps clamp at the border
        self.tex_scene.filter = (ctx.LINEAR, ctx.LINEAR)
        self._targets = [self.tex_scene]
        if self.samples:
            msaa = ctx.texture((W, H), 4, samples=self.samples, internal_format=fmt)
            msaa_depth = ctx.depth_renderbuffer((W, H), samples=self.samples)
            self.fbo_scene = ctx.framebuffer([msaa], msaa_depth)
            self.fbo_resolved = ctx.framebuffer([self.tex_scene])
            self._targets += [msaa, msaa_depth, self.fbo_scene, self.fbo_resolved]
        else:
            depth = ctx.depth_renderbuffer((W, H))
            self.fbo_scene = ctx.framebuffer([self.tex_scene], depth)
            self.fbo_resolved = self.fbo_scene
            self._targets += [depth, self.fbo_scene]
        if self.prog_final is not None:
            out = ctx.texture((self.width, self.height), 4, internal_format=fmt)
            # FXAA's two passes mark the edge pixels in a depth buffer (present)
            out_depth = ctx.depth_renderbuffer((self.width, self.height)) if self.prog_edges is not None else None
            self.fbo_out = ctx.framebuffer([out], out_depth)
            self._targets += [out, self.fbo_out] + ([out_depth] if out_depth is not None else [])
        else:
            self.fbo_out = None
            self._flipbuf = np.empty((self.height, self.width, 3), dtype=np.uint8)

    # -- geometry ---------------------------------------------------------------------------------
    def set_vertices(self, vertices: np.ndarray, normals: np.ndarray | None = None) -> None:
        """New positions (V, 3) cm: recompute normals (unless given, (V, 3) unit), upload the blocks that changed."""
        v = np.asarray(vertices, dtype=np.float32)
        if v.shape != (self.n_vertices, 3):
            raise FacsError(f"frame has vertices of shape {v.shape}, the mesh has {self.n_vertices}")
        t0 = time.perf_counter()
        n = self.vertex_normals(v) if normals is None else normals
        t1 = time.perf_counter()
        self.glc.make_current()
        if not self._have:
            self._pos[:] = v
            self._nrm[:, :3] = n
            self.vbo_pos.write(self._pos)
            self.vbo_nrm.write(self._nrm)
            self.timings.uploaded_bytes += self._pos.nbytes + self._nrm.nbytes
            self._have = True
        else:
            self._upload_changed(self._pos, v, self.vbo_pos, slice(0, 3))
            self._upload_changed(self._nrm, n, self.vbo_nrm, slice(0, 3))
        self._tangents_stale = True
        t2 = time.perf_counter()
        self.timings.normals += t1 - t0
        self.timings.upload += t2 - t1

    def vertex_normals(self, vertices: np.ndarray) -> np.ndarray:
        """(V, 3) unit normals of ``vertices`` into a buffer of the renderer's (valid until the next call)."""
        return self.normals(np.asarray(vertices, dtype=np.float32), out=self._nrm_next)

    def _upload_changed(self, cpu: np.ndarray, new: np.ndarray, buf, cols: slice) -> None:
        changed = np.any(cpu[:, cols] != new, axis=1)
        if not changed.any():
            return
        B = self.BLOCK
        nb = -(-len(changed) // B)
        pad = np.zeros(nb * B, dtype=bool)
        pad[: len(changed)] = changed
        blocks = pad.reshape(nb, B).any(axis=1)
        edges = np.diff(np.r_[0, blocks.astype(np.int8), 0])
        starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        cpu[:, cols] = new
        row = cpu.shape[1] * 4
        for s, e in zip(starts, ends):
            a, b = s * B, min(e * B, len(cpu))
            buf.write(cpu[a:b], offset=a * row)  # a contiguous row range: no copy
            self.timings.uploaded_bytes += (b - a) * row

    @property
    def vertices(self) -> np.ndarray:
        return self._pos

    # -- cameras ----------------------------------------------------------------------------------
    def camera(self, view: str, aspect: float | None = None) -> Camera:
        """The preset ``view`` framing the rest mesh for ``aspect`` (default: the image's)."""
        return self.framing.camera(view, aspect or self.width / self.height)

    def viewports(self, camera: str | Camera) -> list[tuple[Camera, Viewport]]:
        """(camera, (x, y, w, h) GL viewport, y from the bottom) per view of ``camera`` in the image."""
        return self.framing.viewports(camera, self.width, self.height)

    # -- drawing ----------------------------------------------------------------------------------
    def render(self, camera: str | Camera | None = None, wireframe: bool | None = None, shading: str | None = None) -> None:
        """Draw the current vertices into the linear (resolved) image; None: the settings' choice."""
        t0 = time.perf_counter()
        s = self.settings
        camera = s.camera if camera is None else camera
        wireframe = s.wireframe if wireframe is None else wireframe
        shading = shading or self.shading
        ctx = self.ctx
        self.glc.make_current()
        ss = self.supersample
        colour = (lambda c: tuple(float(x) for x in c)) if self.encoded else linear_tuple
        bg = colour(self.background)
        fbo = self.fbo_scene
        fbo.use()
        if not self.encoded:
            ctx.enable_direct(_GL_FRAMEBUFFER_SRGB)
        views = self.viewports(camera)
        self._aa_rects = [self._face_rect(cam, vp) for cam, vp in views] if self.encoded else []
        if self.prog_final is not None and self.encoded and self._own_context:
            # FXAA offscreen reads the scene only in and near the face rectangles (present): clear just
            # there (a window's present, with a context given by the viewer, reads all of it)
            m, H = self.FXAA_REACH, self.height
            for x, top, w, h in self._aa_rects:
                x0, y0 = max(x - m, 0), max(H - top - h - m, 0)
                x1, y1 = min(x + w + m, self.width), min(H - top + m, H)
                if x1 > x0 and y1 > y0:
                    fbo.clear(float(bg[0]), float(bg[1]), float(bg[2]), 1.0, depth=1.0, viewport=(x0, y0, x1 - x0, y1 - y0))
        else:
            fbo.clear(float(bg[0]), float(bg[1]), float(bg[2]), 1.0, depth=1.0)
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.CULL_FACE)
        if shading not in self.prog:
            raise FacsError(f"shading {shading!r}: choose one of {', '.join(self.prog)}")
        prog, vao = self.prog[shading], self.vao[shading]
        if self._textures is not None:
            self._textures.use(_WRINKLE_UNIT)
        for cam, (x, y, w, h) in views:
            fbo.viewport = (x * ss, y * ss, w * ss, h * ss)
            view = cam.view().astype("f4")
            proj = cam.projection(w / h).astype("f4")
            level = self._textures.use_color(self.maps.color_lod(h * ss / (2 * _half_height(cam))), _COLOR_UNIT) if self.maps is not None else 0
            # a small view (level > FLAT_LEVELS): the flat triangles' texels reach other colours, all take the map
            wprogs = [self._wrinkle_program(shading, len(g[2]), g[3] or level > FLAT_LEVELS) for g in self._groups]
            if wprogs and self._tangents_stale and "in_tan_s" in wprogs[0][0]:
                self.vbo_tan.write(self._tangents(self._pos))
                self._tangents_stale = False
            for p in (prog, *self.prog_mapped.values(), *{id(p): p for p, _ in wprogs}.values()):
                p["u_view"].write(view.T.tobytes())
                p["u_proj"].write(proj.T.tobytes())
                _set(p, "u_ortho", bool(cam.ortho))
            for r in self.ranges:  # in triangle order: the skin first, hiding most of the eyes and teeth
                if r.mapped:
                    self._draw_mapped(r, shading, level, wprogs)
                    continue
                self._set_range(prog, r)
                vao.render(ctx.TRIANGLES, vertices=r.count, first=r.first)
            if wireframe:
                self.prog_flat["u_mvp"].write((proj @ view).T.astype("f4").tobytes())
                self.prog_flat["u_color"].value = colour(WIRE_COLOR)
                ctx.wireframe = True
                self.vao_flat.render(ctx.TRIANGLES)
                ctx.wireframe = False
        if len(views) > 1:  # thin separators between the quadrants
            self._separators(fbo, colour(np.asarray(self.background) * 0.7), ss)
        ctx.disable(ctx.DEPTH_TEST)
        if self.samples:
            ctx.copy_framebuffer(self.fbo_resolved, self.fbo_scene)
        if not self.encoded:
            ctx.disable_direct(_GL_FRAMEBUFFER_SRGB)
        self.timings.draw += time.perf_counter() - t0

    def _draw_mapped(self, r: DrawRange, shading: str, level: int, wprogs: list) -> None:
        """The mapped skin ``r``: where the colour map is flat, where not, and where a region wrinkles."""
        ctx = self.ctx
        (prog, vao), (mprog, mvao) = (self.prog[shading], self.vao_rest[shading][0]), (self.prog_mapped[shading], self.vao_rest[shading][1])
        flat, detail = self._split
        if level > FLAT_LEVELS:  # a small view: the flat triangles' texels reach other colours
            flat, detail = 0, flat + detail
        plain = replace(r, kd=self._flat_albedo)  # where the map is flat: its colour, no map
        if flat:
            self._set_range(prog, plain)
            vao.render(ctx.TRIANGLES, vertices=flat)
        if detail:
            self._set_range(mprog, r)
            mvao.render(ctx.TRIANGLES, vertices=detail, first=sum(self._split) - detail)
        for g, ((first, count, _, on_map), (wprog, wvao)) in enumerate(zip(self._groups, wprogs)):  # one draw per set of regions
            self._set_range(wprog, r if on_map or level > FLAT_LEVELS else plain)
            self._set_wrinkle_uniforms(wprog, g)
            wvao.render(ctx.TRIANGLES, vertices=3 * count, first=3 * first)

    def _separators(self, fbo, line, ss: int, flipped: bool = False) -> None:
        """The lines between the quadrants of the four-view layout (``flipped``: in the upside-down image)."""
        W, H = self.width * ss, self.height * ss
        wl, hb = self.width // 2, self.height // 2
        row = hb * ss - (ss + 1) // 2
        fbo.clear(*line, 1.0, viewport=(wl * ss - (ss + 1) // 2, 0, ss, H))
        fbo.clear(*line, 1.0, viewport=(0, H - row - ss if flipped else row, W, ss))

    #: Pixels added around the face's rectangle for the FXAA pass (its taps reach 1 pixel, its blend 4).
    AA_MARGIN = 6
    #: How far outside its rectangle the FXAA pass reads the scene, pixels (taps 1, blend SPAN_MAX / 2, + 1).
    FXAA_REACH = 6

    def _face_rect(self, cam: Camera, viewport: Viewport) -> tuple[int, int, int, int]:
        """(x, y, w, h) of the image, rows from the top, that can hold the mesh in this view: the
        projected corners of the current vertices' box, clipped to the viewport; the whole viewport
        where a corner is behind the camera."""
        x, y, w, h = viewport
        top = self.height - (y + h)  # the viewport's first row from the top
        box = np.array(np.meshgrid(*zip(self._pos.min(axis=0), self._pos.max(axis=0)), indexing="ij")).reshape(3, -1).T
        clip = np.c_[box, np.ones(8)] @ cam.matrix(w / h).T
        if not (clip[:, 3] > 1e-9).all():
            return (x, top, w, h)
        px = cam.project(box, w, h)
        m = self.AA_MARGIN
        x0, y0 = np.floor(px.min(axis=0)).astype(int) - m
        x1, y1 = np.ceil(px.max(axis=0)).astype(int) + m
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
        if x1 <= x0 or y1 <= y0:
            return (x, top, 0, 0)
        return (x + x0, top + y0, x1 - x0, y1 - y0)

    def present(self, target=None, origin: tuple[int, int] = (0, 0)) -> None:
        """Filter the scene image (FXAA, or box filter + sRGB encoding) into ``target`` at ``origin``.

        ``target`` None is the offscreen image that :meth:`read_pixels` reads (written upside down; with
        ``aa=none`` there is no pass, the scene itself is read); any other framebuffer (a window's)
        gets the image upright, encoded in the shader where the scene is linear.
        """
        offscreen = target is None
        if offscreen and self.prog_final is None:
            return
        self.glc.make_current()
        ctx = self.ctx
        target = self.fbo_out if offscreen else target
        target.use()
        target.viewport = (origin[0], origin[1], self.width, self.height)
        self.tex_scene.use(0)
        prog, vao = (self.prog_final, self.vao_final) if offscreen else (self.prog_final_encode, self.vao_final_encode)
        prog["u_tex"].value = 0
        prog["u_origin"].value = tuple(int(o) for o in origin)
        size = prog.get("u_size", None)  # only the flipping passes use it
        if size is not None:
            size.value = (self.width, self.height)
        ctx.disable(ctx.DEPTH_TEST)
        srgb_out = offscreen and not self.encoded  # the sRGB output texture encodes in hardware
        if srgb_out:
            ctx.enable_direct(_GL_FRAMEBUFFER_SRGB)
        if offscreen and self.encoded:
            # FXAA leaves flat background as it is: clear the image to it (nearly free) and filter
            # only the rectangles that can hold the face (on llvmpipe the pass costs per pixel).
            bg = tuple(float(c) for c in self.background)
            target.clear(*bg, 1.0, depth=1.0)
            if len(self._aa_rects) > 1:
                self._separators(target, tuple(float(c) for c in np.asarray(self.background) * 0.7), 1, flipped=True)
            edges = self.vao_edges
            if edges is not None:
                self.prog_edges["u_tex"].value = 0
                self.prog_edges["u_origin"].value = (0, 0)
                self.prog_edges["u_size"].value = (self.width, self.height)
            ctx.enable(ctx.DEPTH_TEST)
            for rect in self._aa_rects:
                if rect[2] > 0 and rect[3] > 0:
                    target.scissor = rect
                    if edges is not None:  # flat pixels written, at depth 0; edges left at 1
                        ctx.depth_func = "1"
                        edges.render(ctx.TRIANGLES, vertices=3)
                        ctx.depth_func = "<"  # the full pass (at depth 0.5) where the first left 1
                    vao.render(ctx.TRIANGLES, vertices=3)
            ctx.depth_func = "<"
            ctx.disable(ctx.DEPTH_TEST)
            target.scissor = None
        else:
            vao.render(ctx.TRIANGLES, vertices=3)
        if srgb_out:
            ctx.disable_direct(_GL_FRAMEBUFFER_SRGB)

    def read_pixels(self, out: np.ndarray | None = None) -> np.ndarray:
        """The image :meth:`present` made, (H, W, 3) uint8 sRGB, top row first: into ``out`` or a new array.

        ``out``: a C-contiguous (H, W, 3) uint8 array to reuse (no allocation per frame).
        """
        t0 = time.perf_counter()
        shape = (self.height, self.width, 3)
        if out is None:
            out = np.empty(shape, dtype=np.uint8)
        elif out.shape != shape or out.dtype != np.uint8 or not out.flags.c_contiguous:
            raise ValueError(f"read_pixels needs a C-contiguous {shape} uint8 array, got {out.dtype} {out.shape}")
        self.glc.make_current()
        if self.fbo_out is not None:
            self.fbo_out.read_into(out, components=3, alignment=1)
        else:  # aa=none: the scene as drawn, bottom row first
            self.fbo_scene.read_into(self._flipbuf, components=3, alignment=1)
            np.copyto(out, self._flipbuf[::-1])
        self.timings.readback += time.perf_counter() - t0
        self.timings.frames += 1
        return out

    def submit(self, camera: str | Camera | None = None) -> None:
        """:meth:`render` + :meth:`present` offscreen, then flush: the GL work runs on (on llvmpipe, its
        threads rasterise the last pass) while the caller does other work; :meth:`read_pixels` waits."""
        self.render(camera)
        t0 = time.perf_counter()
        self.present()
        self.glc.flush()
        self.timings.draw += time.perf_counter() - t0

    def read(self, out: np.ndarray | None = None) -> np.ndarray:
        """:meth:`present` + :meth:`read_pixels`: the last render as (H, W, 3) uint8 sRGB, top row first."""
        t0 = time.perf_counter()
        self.present()
        self.timings.draw += time.perf_counter() - t0
        return self.read_pixels(out)

    def image(
        self, vertices: np.ndarray | None = None, camera: str | Camera | None = None, wireframe: bool | None = None,
        intensities: dict | None = None,
    ) -> np.ndarray:
        """Convenience: set vertices and the AU intensities' wrinkles (if given), render, read."""
        if vertices is not None:
            self.set_vertices(vertices)
        if intensities is not None:
            self.set_intensities(intensities)
        self.render(camera, wireframe=wireframe)
        return self.read()

    # -- clean-up ---------------------------------------------------------------------------------
    def release(self) -> None:
        """Release every GL object (and the context, if this renderer made it); safe to call twice."""
        if self.ctx is None:
            return
        self.glc.make_current()
        if self._textures is not None:
            self._textures.release()
            self._textures = None
        names = ("vao_final", "vao_final_encode", "vao_edges", "prog_edges", "vao_flat", "vbo_pos", "vbo_nrm", "vbo_st", "vbo_tan", "ibo", "ibo_rest", "ibo_wrinkled", "prog_flat", "prog_final", "prog_final_encode")
        objs = [*getattr(self, "vao", {}).values(), *getattr(self, "prog", {}).values(), *getattr(self, "_targets", [])]
        objs += [obj for pair in getattr(self, "_wrinkle_programs", {}).values() for obj in pair] + [*getattr(self, "prog_mapped", {}).values()]
        objs += [v for pair in getattr(self, "vao_rest", {}).values() for v in pair]
        objs += [getattr(self, n) for n in names if getattr(self, n, None) is not None]
        for obj in objs:
            obj.release()
        if self._own_context:
            self.glc.release()
        self.ctx = None
