"""The renderer shared by the ``headless`` and ``viewer`` back ends (moderngl, OpenGL 3.3 core).

* The mesh is uploaded once: a static index buffer, and dynamic position and normal buffers that are
  rewritten each frame only in the blocks of vertices that changed.
* Normals are recomputed every frame with :class:`facs_engine.normals.VertexNormals` (the paper's
  crease rule for the upper-lid edge, §5).
* Gouraud shading by default (the paper's): lighting per vertex in the vertex shader, colours
  interpolated; ``shading="phong"`` lights per fragment instead.
* Materials by triangle range (skin, sclera, iris with the mesh's iris colours, pupil, teeth); colours
  are given in sRGB, lit in linear light, and encoded to sRGB once at the end (after the MSAA resolve
  and the supersampling box filter, both done in linear light).
* Cavities: an ambient-occlusion term per vertex (cosine-weighted visibility from many directions,
  computed once from the rest pose with depth maps) darkens the inside of the mouth fold, nostrils and
  eye sockets. Back faces are lit two-sided but tinted a dark mouth red, so looking into the head
  through an opening never shows bright skin.
* Cameras: the paper's four views (front, top, side, perspective) framed on the head's bounding box,
  and a 2x2 ``four`` layout in one image.

moderngl is imported lazily (in :class:`SceneRenderer`), so importing this module needs no GL.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Any, Iterable

import numpy as np

from facs_engine.errors import FacsError
from facs_engine.face_mesh import FaceMesh
from facs_engine.normals import VertexNormals

from .materials import MATERIALS, OTHER_MATERIAL

VIEWS = ("front", "top", "side", "perspective")
CAMERAS = VIEWS + ("four",)
#: The 2x2 layout of ``four``: (view, column, row from the top).
FOUR_LAYOUT = (("front", 0, 0), ("side", 1, 0), ("top", 0, 1), ("perspective", 1, 1))
SHADINGS = ("gouraud", "phong")
#: Light rigs, view space (x right, y up, z toward the viewer): key and fill directions toward the light.
#: "studio" lights from the upper left; "symmetric" from straight above the camera (for symmetry checks).
LIGHTINGS = {
    "studio": ((-0.45, 0.55, 0.70), (0.70, 0.05, 0.55)),
    "symmetric": ((0.0, 0.55, 0.80), (0.0, -0.3, 1.0)),
}

#: Back faces (the inside of the head, seen through the mouth): a dark oral red, multiplied in.
BACK_TINT = (0.20, 0.06, 0.05)
#: Least ambient-occlusion factor per part group (see SceneRenderer.__init__).
OCCLUSION_FLOOR = {"teeth": 0.7, "eyes": 0.55}
DEFAULT_BACKGROUND = (158 / 255, 161 / 255, 166 / 255)  # "#9ea1a6", a neutral grey
WIRE_COLOR = (0.08, 0.10, 0.16)


def srgb_to_linear(c) -> np.ndarray:
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c) -> np.ndarray:
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


def parse_color(value: Any) -> tuple[float, float, float]:
    """An sRGB colour from '#rrggbb', 'r,g,b' (0..1 or 0..255), a grey level, or a 3-sequence."""
    try:
        if isinstance(value, str):
            text = value.strip()
            if text.startswith("#") and len(text) in (4, 7):
                h = text[1:]
                if len(h) == 3:
                    h = "".join(ch * 2 for ch in h)
                return tuple(int(h[k : k + 2], 16) / 255.0 for k in (0, 2, 4))  # type: ignore[return-value]
            parts = [float(p) for p in text.replace(" ", ",").split(",") if p]
        elif isinstance(value, (int, float)):
            parts = [float(value)]
        else:
            parts = [float(p) for p in value]
    except (TypeError, ValueError):
        raise FacsError(f"background {value!r}: write '#rrggbb', 'r,g,b' or a grey level") from None
    if len(parts) == 1:
        parts *= 3
    if len(parts) != 3:
        raise FacsError(f"background {value!r}: need 3 components")
    if max(parts) > 1.0:
        parts = [p / 255.0 for p in parts]
    if min(parts) < 0 or max(parts) > 1:
        raise FacsError(f"background {value!r}: components must be in 0..1 (or 0..255)")
    return tuple(parts)  # type: ignore[return-value]


# -- cameras ----------------------------------------------------------------------------------------
def _look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    f = target - eye
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


@dataclass(frozen=True)
class Camera:
    """An orbit camera about ``target``: ``yaw`` (degrees about +y, 0 = from the front, +z),
    ``pitch`` (degrees, 90 = from above), ``distance`` (cm); orthographic with a frame of
    ``half_height`` cm, or perspective with a vertical field of view ``fov`` (degrees).
    ``radius`` bounds the scene (for the clip planes)."""

    target: tuple[float, float, float]
    yaw: float = 0.0
    pitch: float = 0.0
    distance: float = 60.0
    ortho: bool = True
    half_height: float = 15.0
    fov: float = 30.0
    radius: float = 15.0

    def direction(self) -> np.ndarray:
        """Unit vector from the target toward the eye."""
        y, p = math.radians(self.yaw), math.radians(self.pitch)
        return np.array([math.cos(p) * math.sin(y), math.sin(p), math.cos(p) * math.cos(y)])

    def up(self) -> np.ndarray:
        y, p = math.radians(self.yaw), math.radians(self.pitch)
        return np.array([-math.sin(p) * math.sin(y), math.cos(p), -math.sin(p) * math.cos(y)])

    def eye(self) -> np.ndarray:
        return np.asarray(self.target, dtype=np.float64) + self.direction() * self.distance

    def view(self) -> np.ndarray:
        """(4, 4) world -> view matrix."""
        return _look_at(self.eye(), np.asarray(self.target, dtype=np.float64), self.up())

    def projection(self, aspect: float) -> np.ndarray:
        """(4, 4) view -> clip matrix for a viewport of ``aspect`` = width / height."""
        near = max(self.distance - 2.5 * self.radius, 0.05 * self.radius, 1e-3)
        far = self.distance + 2.5 * self.radius
        m = np.zeros((4, 4))
        if self.ortho:
            h = self.half_height
            w = h * aspect
            m[0, 0], m[1, 1] = 1 / w, 1 / h
            m[2, 2] = -2 / (far - near)
            m[2, 3] = -(far + near) / (far - near)
            m[3, 3] = 1
        else:
            f = 1 / math.tan(math.radians(self.fov) / 2)
            m[0, 0], m[1, 1] = f / aspect, f
            m[2, 2] = (far + near) / (near - far)
            m[2, 3] = 2 * far * near / (near - far)
            m[3, 2] = -1
        return m

    def matrix(self, aspect: float) -> np.ndarray:
        """(4, 4) world -> clip."""
        return self.projection(aspect) @ self.view()

    def project(self, points: np.ndarray, width: int, height: int) -> np.ndarray:
        """(N, 2) pixel coordinates (x right, y down, pixel centres at +0.5) of (N, 3) world points."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        clip = np.c_[p, np.ones(len(p))] @ self.matrix(width / height).T
        ndc = clip[:, :2] / clip[:, 3:4]
        return np.c_[(ndc[:, 0] + 1) * 0.5 * width, (1 - ndc[:, 1]) * 0.5 * height]

    def zoomed(self, factor: float) -> "Camera":
        """Closer (factor < 1) or farther (factor > 1)."""
        if self.ortho:
            return replace(self, half_height=self.half_height * factor)
        return replace(self, distance=max(self.distance * factor, 0.2 * self.radius))

    def orbited(self, dyaw: float, dpitch: float) -> "Camera":
        return replace(self, yaw=(self.yaw + dyaw) % 360.0, pitch=float(np.clip(self.pitch + dpitch, -89.9, 89.9)))

    def panned(self, dx: float, dy: float) -> "Camera":
        """Move the target by (dx, dy) in units of the frame's half height, in the view plane."""
        scale = self.half_height if self.ortho else self.distance * math.tan(math.radians(self.fov) / 2)
        s = np.cross(-self.direction(), self.up())
        t = np.asarray(self.target) + (s * dx + self.up() * dy) * scale
        return replace(self, target=tuple(float(x) for x in t))


def preset(view: str, lo: np.ndarray, hi: np.ndarray, aspect: float, margin: float = 1.08, points: np.ndarray | None = None) -> Camera:
    """The paper's view ``view`` (front, top, side, perspective) centred on the box ``lo``..``hi``.

    The frame fits the box's corners, or ``points`` (e.g. the rest vertices) when given, which frames
    the oblique perspective view tighter than the box would."""
    angles = {"front": (0.0, 0.0, True), "top": (0.0, 90.0, True), "side": (90.0, 0.0, True), "perspective": (35.0, 18.0, False)}
    if view not in angles:
        raise FacsError(f"unknown camera {view!r}: choose one of {', '.join(CAMERAS)}")
    yaw, pitch, ortho = angles[view]
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    centre = (lo + hi) / 2
    radius = float(np.linalg.norm(hi - lo) / 2) or 1.0
    cam = Camera(tuple(float(x) for x in centre), yaw, pitch, 4.0 * radius, ortho, radius, 28.0, radius)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    if points is not None and len(points):
        corners = np.asarray(points, dtype=np.float64)
    d, up = cam.direction(), cam.up()
    right = np.cross(-d, up)
    rel = corners - centre
    cx, cy, cz = rel @ right, rel @ up, rel @ d
    if ortho:
        half = max(np.abs(cy).max(), np.abs(cx).max() / aspect) * margin
        return replace(cam, half_height=float(half))
    ty = math.tan(math.radians(cam.fov) / 2)
    tx = ty * aspect
    dist = max((cz + np.abs(cy) * margin / ty).max(), (cz + np.abs(cx) * margin / tx).max())
    return replace(cam, distance=float(dist))


# -- shaders ----------------------------------------------------------------------------------------
_LIGHTING = """
uniform vec3 u_kd;
uniform float u_ks;
uniform float u_shin;
uniform vec3 u_back;
uniform float u_occlusion;

uniform vec3 KEY_DIR;    // unit vectors toward the lights, view space
uniform vec3 FILL_DIR;
const vec3 RIM_DIR = normalize(vec3(0.10, 0.40, -0.90));
const vec3 KEY = vec3(1.00, 0.97, 0.92) * 1.15;
const vec3 FILL = vec3(0.85, 0.90, 1.00) * 0.35;
const vec3 RIM = vec3(1.0) * 0.25;
const vec3 SKY = vec3(0.30, 0.32, 0.36);
const vec3 GROUND = vec3(0.14, 0.12, 0.11);

// N, V unit vectors in view space; ao in 0..1 (1 = open to the sky).
vec3 shade(vec3 N, vec3 V, float ao) {
    float occ = mix(1.0, ao, u_occlusion);
    float direct = occ * occ;
    vec3 ambient = mix(GROUND, SKY, 0.5 + 0.5 * N.y) * occ;
    vec3 diffuse = KEY * max(dot(N, KEY_DIR), 0.0) + FILL * max(dot(N, FILL_DIR), 0.0)
                 + RIM * max(dot(N, RIM_DIR), 0.0);
    vec3 H = normalize(KEY_DIR + V);
    float spec = dot(N, KEY_DIR) > 0.0 ? pow(max(dot(N, H), 0.0), u_shin) : 0.0;
    return u_kd * (ambient + diffuse * direct) + KEY * (u_ks * spec * direct);
}

vec3 safe_normal(vec3 n, vec3 fallback) {
    float l = length(n);
    return l > 1e-12 ? n / l : fallback;
}
"""

GOURAUD_VS = (
    "#version 330\n"
    + _LIGHTING
    + """
uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;
in vec3 in_pos;
in vec4 in_nrm;
out vec3 v_front;
out vec3 v_back;
void main() {
    vec4 p = u_view * vec4(in_pos, 1.0);
    vec3 V = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-p.xyz);
    vec3 N = safe_normal(mat3(u_view) * in_nrm.xyz, V);
    v_front = shade(N, V, in_nrm.w);
    v_back = shade(-N, V, in_nrm.w) * u_back;
    gl_Position = u_proj * p;
}
"""
)

GOURAUD_FS = """#version 330
in vec3 v_front;
in vec3 v_back;
out vec4 f_color;
void main() {
    f_color = vec4(gl_FrontFacing ? v_front : v_back, 1.0);
}
"""

PHONG_VS = """#version 330
uniform mat4 u_view;
uniform mat4 u_proj;
in vec3 in_pos;
in vec4 in_nrm;
out vec3 v_pos;
out vec3 v_nrm;
out float v_ao;
void main() {
    vec4 p = u_view * vec4(in_pos, 1.0);
    v_pos = p.xyz;
    v_nrm = mat3(u_view) * in_nrm.xyz;
    v_ao = in_nrm.w;
    gl_Position = u_proj * p;
}
"""

PHONG_FS = (
    "#version 330\n"
    + _LIGHTING
    + """
uniform bool u_ortho;
in vec3 v_pos;
in vec3 v_nrm;
in float v_ao;
out vec4 f_color;
void main() {
    vec3 V = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-v_pos);
    vec3 N = safe_normal(v_nrm, V);
    vec3 c = gl_FrontFacing ? shade(N, V, v_ao) : shade(-N, V, v_ao) * u_back;
    f_color = vec4(c, 1.0);
}
"""
)

FLAT_VS = """#version 330
uniform mat4 u_mvp;
in vec3 in_pos;
void main() {
    vec4 p = u_mvp * vec4(in_pos, 1.0);
    p.z -= 0.0004 * p.w;   // a little toward the camera, so the lines win the depth test
    gl_Position = p;
}
"""

FLAT_FS = """#version 330
uniform vec3 u_color;
out vec4 f_color;
void main() { f_color = vec4(u_color, 1.0); }
"""

DEPTH_VS = """#version 330
uniform mat4 u_mvp;
in vec3 in_pos;
void main() { gl_Position = u_mvp * vec4(in_pos, 1.0); }
"""

DEPTH_FS = """#version 330
out float f_depth;
void main() { f_depth = gl_FragCoord.z; }
"""

# Resolve: box-filter ss x ss linear texels, encode sRGB.
FINAL_VS = """#version 330
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
"""

FINAL_FS = """
uniform sampler2D u_tex;
uniform ivec2 u_origin;
out vec4 f_color;
void main() {
    ivec2 base = (ivec2(gl_FragCoord.xy) - u_origin) * SS;
    vec3 sum = vec3(0.0);
    for (int j = 0; j < SS; ++j)
        for (int i = 0; i < SS; ++i)
            sum += texelFetch(u_tex, base + ivec2(i, j), 0).rgb;
    vec3 c = clamp(sum / float(SS * SS), 0.0, 1.0);
#if ENCODE
    c = mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
#endif
    f_color = vec4(c, 1.0);
}
"""


def final_shader(ss: int, encode: bool) -> str:
    """The resolve pass with the supersampling factor as a constant (llvmpipe unrolls fixed loops).

    ``encode``: sRGB-encode in the shader (for a target that is not an sRGB framebuffer)."""
    return f"#version 330\n#define SS {int(ss)}\n#define ENCODE {int(bool(encode))}\n" + FINAL_FS


_GL_SRGB8_ALPHA8 = 0x8C43
_GL_FRAMEBUFFER_SRGB = 0x8DB9


@dataclass
class Timings:
    """Seconds spent, accumulated over frames."""

    normals: float = 0.0
    upload: float = 0.0
    draw: float = 0.0
    readback: float = 0.0
    frames: int = 0
    uploaded_bytes: int = 0

    def as_dict(self) -> dict[str, float]:
        return {k: getattr(self, k) for k in ("normals", "upload", "draw", "readback", "frames", "uploaded_bytes")}


@dataclass(frozen=True)
class DrawRange:
    material: str
    kd: tuple[float, float, float]  # linear
    ks: float
    shininess: float
    first: int  # first index (3 * triangle)
    count: int  # indices


def draw_ranges(mesh: FaceMesh) -> list[DrawRange]:
    """Triangle ranges by material in triangle order, iris colours per eye; adjacent equal ones merged."""
    T = len(mesh.triangles)
    spans: list[tuple[int, int, str, tuple]] = []
    covered = np.zeros(T, dtype=bool)
    for part in mesh.parts:
        default = {"skin": "skin", "teeth": "teeth", "eyes": "sclera"}.get(part.group, part.group)
        a, b = part.triangles
        inner = sorted(part.materials, key=lambda m: m[1])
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
        if out and out[-1].material == name and out[-1].kd == lin and out[-1].first + out[-1].count == 3 * a:
            last = out[-1]
            out[-1] = replace(last, count=last.count + 3 * (b - a))
        else:
            out.append(DrawRange(name, lin, float(ks), float(sh), 3 * a, 3 * (b - a)))
    return out


def fibonacci_sphere(n: int) -> np.ndarray:
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    r = np.sqrt(1 - z * z)
    phi = k * math.pi * (3 - math.sqrt(5))
    return np.c_[r * np.cos(phi), z, r * np.sin(phi)]


class SceneRenderer:
    """Renders one FaceMesh to an offscreen image (or a window's framebuffer).

    ``set_vertices(v)`` then ``render(camera)`` then ``read()`` -> (H, W, 3) uint8 sRGB, top row first.
    ``context`` is a :class:`gl_context.GLContext`; without one a headless context of kind ``gl``
    is created (and released by :meth:`release`).
    """

    #: Vertices per upload block: a block is rewritten when any of its vertices moved.
    BLOCK = 256

    def __init__(
        self,
        mesh: FaceMesh,
        *,
        width: int = 640,
        height: int = 480,
        samples: int = 4,
        supersample: int = 1,
        shading: str = "gouraud",
        background: Any = DEFAULT_BACKGROUND,
        creases: Iterable[int] = (),
        occlusion: float = 1.0,
        lighting: str = "studio",
        gl: str = "auto",
        context: Any = None,
    ):
        if shading not in SHADINGS:
            raise FacsError(f"shading {shading!r}: choose one of {', '.join(SHADINGS)}")
        if lighting not in LIGHTINGS:
            raise FacsError(f"lighting {lighting!r}: choose one of {', '.join(LIGHTINGS)}")
        if width < 1 or height < 1:
            raise FacsError(f"image size {width}x{height}: must be positive")
        from .gl_context import create_context

        self.mesh = mesh
        self.width, self.height = int(width), int(height)
        self.supersample = max(1, int(supersample))
        self.shading = shading
        self.background = parse_color(background)
        self.occlusion = float(occlusion)
        key, fill = (np.asarray(d, dtype=np.float64) for d in LIGHTINGS[lighting])
        self.lights = (tuple(float(x) for x in key / np.linalg.norm(key)), tuple(float(x) for x in fill / np.linalg.norm(fill)))
        self.timings = Timings()
        self._own_context = context is None
        self.glc = create_context(gl) if context is None else context
        self.ctx = self.glc.ctx
        ctx = self.ctx
        self.samples = 0 if samples <= 1 else min(int(samples), int(ctx.max_samples))

        V = mesh.rest.shape[0]
        self.n_vertices = V
        self.normals = VertexNormals(V, mesh.triangles, mesh.skin, tuple(creases))
        rest = np.ascontiguousarray(mesh.rest, dtype=np.float32)
        self.lo, self.hi = rest.min(axis=0).astype(np.float64), rest.max(axis=0).astype(np.float64)
        self.ranges = draw_ranges(mesh)
        step = max(1, len(rest) // 20000)
        self._fit_points = rest[::step].astype(np.float64)

        self.glc.make_current()
        self.prog_gouraud = ctx.program(vertex_shader=GOURAUD_VS, fragment_shader=GOURAUD_FS)
        self.prog_phong = ctx.program(vertex_shader=PHONG_VS, fragment_shader=PHONG_FS)
        self.prog_flat = ctx.program(vertex_shader=FLAT_VS, fragment_shader=FLAT_FS)
        # Offscreen: an sRGB output texture encodes in hardware; a window: encode in the shader.
        self.prog_final = ctx.program(vertex_shader=FINAL_VS, fragment_shader=final_shader(self.supersample, False))
        self.prog_final_encode = ctx.program(vertex_shader=FINAL_VS, fragment_shader=final_shader(self.supersample, True))

        self.ibo = ctx.buffer(np.ascontiguousarray(mesh.triangles, dtype=np.int32).tobytes())
        self.vbo_pos = ctx.buffer(reserve=V * 12, dynamic=True)
        self.vbo_nrm = ctx.buffer(reserve=V * 16, dynamic=True)
        self.vao = {}
        for name, prog in (("gouraud", self.prog_gouraud), ("phong", self.prog_phong)):
            self.vao[name] = ctx.vertex_array(
                prog, [(self.vbo_pos, "3f", "in_pos"), (self.vbo_nrm, "4f", "in_nrm")], index_buffer=self.ibo, index_element_size=4
            )
        self.vao_flat = ctx.vertex_array(self.prog_flat, [(self.vbo_pos, "3f", "in_pos")], index_buffer=self.ibo, index_element_size=4)
        self.vao_final = ctx.vertex_array(self.prog_final, [])
        self.vao_final_encode = ctx.vertex_array(self.prog_final_encode, [])

        self._make_targets()

        self._pos = np.zeros((V, 3), dtype=np.float32)
        self._nrm = np.zeros((V, 4), dtype=np.float32)
        self._have = False
        self._nrm[:, 3] = 1.0
        ao = self.ambient_occlusion(rest) if self.occlusion > 0 else np.ones(V, np.float32)
        # The occlusion comes from the rest pose (mouth closed): the teeth and the eyeballs would be
        # black once the mouth or lids open, so components keep a floor; the skin's cavities do not.
        for part in mesh.parts:
            floor = OCCLUSION_FLOOR.get(part.group, 0.0)
            a, b = part.vertices
            ao[a:b] = floor + (1.0 - floor) * ao[a:b]
        self._nrm[:, 3] = ao
        self.ao = ao
        self.set_vertices(rest)
        self.timings = Timings()

    # -- targets ----------------------------------------------------------------------------------
    def _make_targets(self) -> None:
        ctx = self.ctx
        W, H = self.width * self.supersample, self.height * self.supersample
        limit = int(ctx.info.get("GL_MAX_RENDERBUFFER_SIZE", 16384))
        if max(W, H) > limit:
            raise FacsError(f"render size {W}x{H} (with supersample {self.supersample}) exceeds the GL limit {limit}")
        self.render_size = (W, H)
        # The scene is lit in linear light and stored sRGB-encoded (8 bits, no banding): with
        # GL_FRAMEBUFFER_SRGB on, writes and the MSAA resolve encode, and sampling decodes. Half-float
        # targets cost llvmpipe about 1.6x the draw time with 4x MSAA.
        self.tex_linear = ctx.texture((W, H), 4, internal_format=_GL_SRGB8_ALPHA8)
        if self.samples:
            self.rb_msaa = ctx.texture((W, H), 4, samples=self.samples, internal_format=_GL_SRGB8_ALPHA8)
            self.rb_msaa_depth = ctx.depth_renderbuffer((W, H), samples=self.samples)
            self.fbo_scene = ctx.framebuffer([self.rb_msaa], self.rb_msaa_depth)
            self.fbo_linear = ctx.framebuffer([self.tex_linear])
        else:
            self.rb_depth = ctx.depth_renderbuffer((W, H))
            self.fbo_scene = ctx.framebuffer([self.tex_linear], self.rb_depth)
            self.fbo_linear = self.fbo_scene
        self.rb_out = ctx.texture((self.width, self.height), 4, internal_format=_GL_SRGB8_ALPHA8)
        self.fbo_out = ctx.framebuffer([self.rb_out])
        self._readbuf = bytearray(self.width * self.height * 3)

    # -- geometry ---------------------------------------------------------------------------------
    def set_vertices(self, vertices: np.ndarray) -> None:
        """New positions (V, 3) cm: recompute normals, upload the blocks that changed."""
        v = np.asarray(vertices, dtype=np.float32)
        if v.shape != (self.n_vertices, 3):
            raise FacsError(f"frame has vertices of shape {v.shape}, the mesh has {self.n_vertices}")
        t0 = time.perf_counter()
        n = self.normals(v)
        t1 = time.perf_counter()
        self.glc.make_current()
        if not self._have:
            self._pos[:] = v
            self._nrm[:, :3] = n
            self.vbo_pos.write(self._pos.tobytes())
            self.vbo_nrm.write(self._nrm.tobytes())
            self.timings.uploaded_bytes += self._pos.nbytes + self._nrm.nbytes
            self._have = True
        else:
            self._upload_changed(self._pos, v, self.vbo_pos, slice(0, 3))
            self._upload_changed(self._nrm, n, self.vbo_nrm, slice(0, 3))
        t2 = time.perf_counter()
        self.timings.normals += t1 - t0
        self.timings.upload += t2 - t1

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
            buf.write(cpu[a:b].tobytes(), offset=a * row)
            self.timings.uploaded_bytes += (b - a) * row

    @property
    def vertices(self) -> np.ndarray:
        return self._pos

    # -- cameras ----------------------------------------------------------------------------------
    def camera(self, view: str, aspect: float | None = None) -> Camera:
        """The preset ``view`` framing the rest mesh's bounding box for ``aspect`` (default: the image's)."""
        return preset(view, self.lo, self.hi, aspect or self.width / self.height, points=self._fit_points)

    def viewports(self, camera: str | Camera, width: int | None = None, height: int | None = None) -> list[tuple[Camera, tuple[int, int, int, int]]]:
        """(camera, (x, y, w, h) GL viewport, y from the bottom) per view of ``camera`` in a w x h image."""
        W = width or self.width
        H = height or self.height
        if isinstance(camera, Camera):
            return [(camera, (0, 0, W, H))]
        if camera == "four":
            wl, hb = W // 2, H // 2
            cols = ((0, wl), (wl, W - wl))
            rows = ((hb, H - hb), (0, hb))  # row 0 is the top half (GL y counts from the bottom)
            return [
                (self.camera(view, cols[c][1] / rows[r][1]), (cols[c][0], rows[r][0], cols[c][1], rows[r][1]))
                for view, c, r in FOUR_LAYOUT
            ]
        return [(self.camera(camera, W / H), (0, 0, W, H))]

    # -- drawing ----------------------------------------------------------------------------------
    def render(self, camera: str | Camera = "front", wireframe: bool = False, shading: str | None = None) -> None:
        """Draw the current vertices into the linear (resolved) image."""
        t0 = time.perf_counter()
        ctx = self.ctx
        self.glc.make_current()
        ss = self.supersample
        bg = srgb_to_linear(self.background)
        fbo = self.fbo_scene
        fbo.use()
        ctx.enable_direct(_GL_FRAMEBUFFER_SRGB)
        fbo.clear(float(bg[0]), float(bg[1]), float(bg[2]), 1.0, depth=1.0)
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.CULL_FACE)
        shading = shading or self.shading
        prog = self.prog_gouraud if shading == "gouraud" else self.prog_phong
        vao = self.vao[shading]
        views = self.viewports(camera)
        for cam, (x, y, w, h) in views:
            fbo.viewport = (x * ss, y * ss, w * ss, h * ss)
            view = cam.view().astype("f4")
            proj = cam.projection(w / h).astype("f4")
            prog["u_view"].write(view.T.tobytes())
            prog["u_proj"].write(proj.T.tobytes())
            prog["u_ortho"].value = bool(cam.ortho)
            prog["u_back"].value = BACK_TINT
            prog["u_occlusion"].value = 1.0 if self.occlusion > 0 else 0.0
            prog["KEY_DIR"].value, prog["FILL_DIR"].value = self.lights
            for r in self.ranges:
                prog["u_kd"].value = r.kd
                prog["u_ks"].value = r.ks
                prog["u_shin"].value = r.shininess
                vao.render(ctx.TRIANGLES, vertices=r.count, first=r.first)
            if wireframe:
                self.prog_flat["u_mvp"].write((proj @ view).T.astype("f4").tobytes())
                self.prog_flat["u_color"].value = tuple(float(c) for c in srgb_to_linear(WIRE_COLOR))
                ctx.wireframe = True
                self.vao_flat.render(ctx.TRIANGLES)
                ctx.wireframe = False
        if len(views) > 1:  # thin separators between the quadrants
            line = tuple(float(c) for c in srgb_to_linear(np.asarray(self.background) * 0.7))
            W, H = self.render_size
            wl, hb = self.width // 2, self.height // 2
            fbo.clear(*line, 1.0, viewport=(wl * ss - (ss + 1) // 2, 0, ss, H))
            fbo.clear(*line, 1.0, viewport=(0, hb * ss - (ss + 1) // 2, W, ss))
        ctx.disable(ctx.DEPTH_TEST)
        if self.samples:
            ctx.copy_framebuffer(self.fbo_linear, self.fbo_scene)
        ctx.disable_direct(_GL_FRAMEBUFFER_SRGB)
        self.timings.draw += time.perf_counter() - t0

    def present(self, target=None, origin: tuple[int, int] = (0, 0)) -> None:
        """Box-filter the linear image and sRGB-encode it into ``target`` at ``origin``.

        ``target`` None is the offscreen sRGB image that :meth:`read` reads; any other framebuffer
        (a window's) gets the encoding done in the shader.
        """
        self.glc.make_current()
        ctx = self.ctx
        offscreen = target is None
        target = self.fbo_out if offscreen else target
        target.use()
        target.viewport = (origin[0], origin[1], self.width, self.height)
        self.tex_linear.use(0)
        prog, vao = (self.prog_final, self.vao_final) if offscreen else (self.prog_final_encode, self.vao_final_encode)
        prog["u_tex"].value = 0
        prog["u_origin"].value = tuple(int(o) for o in origin)
        ctx.disable(ctx.DEPTH_TEST)
        if offscreen:
            ctx.enable_direct(_GL_FRAMEBUFFER_SRGB)
        vao.render(ctx.TRIANGLES, vertices=3)
        if offscreen:
            ctx.disable_direct(_GL_FRAMEBUFFER_SRGB)

    def read(self) -> np.ndarray:
        """(H, W, 3) uint8 sRGB image of the last render, top row first (a new array)."""
        t0 = time.perf_counter()
        self.present()
        self.fbo_out.read_into(self._readbuf, components=3, alignment=1)
        img = np.frombuffer(self._readbuf, dtype=np.uint8).reshape(self.height, self.width, 3)[::-1].copy()
        self.timings.readback += time.perf_counter() - t0
        self.timings.frames += 1
        return img

    def image(self, vertices: np.ndarray | None = None, camera: str | Camera = "front", wireframe: bool = False) -> np.ndarray:
        """Convenience: set vertices (if given), render, read."""
        if vertices is not None:
            self.set_vertices(vertices)
        self.render(camera, wireframe=wireframe)
        return self.read()

    # -- ambient occlusion --------------------------------------------------------------------------
    def ambient_occlusion(self, vertices: np.ndarray, directions: int = 64, resolution: int = 256) -> np.ndarray:
        """(V,) float32 cosine-weighted visibility of each vertex (1 = unoccluded), from depth maps.

        The mesh is rendered orthographically from ``directions`` directions on the sphere; a vertex
        (nudged along its normal) is visible from a direction when it is not behind the depth there.
        """
        ctx = self.ctx
        self.glc.make_current()
        v = np.asarray(vertices, dtype=np.float32)
        n = self.normals(v)
        dirs = fibonacci_sphere(directions)
        centre = (self.lo + self.hi) / 2
        radius = float(np.linalg.norm(self.hi - self.lo) / 2) or 1.0
        R = int(resolution)
        cols = int(math.ceil(math.sqrt(directions)))
        rows = int(math.ceil(directions / cols))
        tex = ctx.texture((cols * R, rows * R), 1, dtype="f4")
        depth = ctx.depth_renderbuffer((cols * R, rows * R))
        fbo = ctx.framebuffer([tex], depth)
        prog = ctx.program(vertex_shader=DEPTH_VS, fragment_shader=DEPTH_FS)
        vbo = ctx.buffer(v.tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "3f", "in_pos")], index_buffer=self.ibo, index_element_size=4)
        fbo.use()
        fbo.clear(1.0, 1.0, 1.0, 1.0, depth=1.0)
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.CULL_FACE)
        mats = []
        for k, d in enumerate(dirs):
            up = np.array([0.0, 1.0, 0.0]) if abs(d[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
            view = _look_at(centre + d * 3 * radius, centre, up)
            proj = np.eye(4)
            proj[0, 0] = proj[1, 1] = 1 / radius
            # view z runs from -2r (near) to -4r (far): z_ndc = -(z + 3r) / r
            proj[2, 2] = -1 / radius
            proj[2, 3] = -3.0
            m = proj @ view
            mats.append(m)
            c, r = k % cols, k // cols
            fbo.viewport = (c * R, r * R, R, R)
            prog["u_mvp"].write(m.T.astype("f4").tobytes())
            vao.render(ctx.TRIANGLES)
        ctx.disable(ctx.DEPTH_TEST)
        maps = np.frombuffer(fbo.read(components=1, dtype="f4"), dtype=np.float32).reshape(rows * R, cols * R)
        for obj in (vao, vbo, prog, fbo, depth, tex):
            obj.release()

        # Nudge along the normal by ~1.5 texels, test against the depth map with a small bias.
        texel = 2 * radius / R
        p = v.astype(np.float64) + n * (1.5 * texel)
        ph = np.c_[p, np.ones(len(p))]
        vis_sum = np.zeros(len(v))
        w_sum = np.zeros(len(v))
        bias = 1.5 * texel / (2 * radius)  # in [0, 1] depth units
        for k, (d, m) in enumerate(zip(dirs, mats)):
            w = n @ d
            front = w > 0
            if not front.any():
                continue
            clip = ph[front] @ m.T
            x = (clip[:, 0] * 0.5 + 0.5) * R
            y = (clip[:, 1] * 0.5 + 0.5) * R
            z = clip[:, 2] * 0.5 + 0.5
            c, r = k % cols, k // cols
            xi = np.clip(x.astype(np.int64), 0, R - 1) + c * R
            yi = np.clip(y.astype(np.int64), 0, R - 1) + r * R
            visible = z <= maps[yi, xi] + bias
            vis_sum[front] += w[front] * visible
            w_sum[front] += w[front]
        ao = np.divide(vis_sum, w_sum, out=np.ones(len(v)), where=w_sum > 0)
        # Smooth once over the mesh (removes depth-map speckle): mean over the one-ring, half weight.
        ao = 0.5 * ao + 0.5 * self._ring_mean(ao)
        return ao.astype(np.float32)

    def _ring_mean(self, values: np.ndarray) -> np.ndarray:
        import scipy.sparse as sp

        t = self.mesh.triangles
        V = self.n_vertices
        i = np.concatenate([t[:, 0], t[:, 1], t[:, 2], t[:, 1], t[:, 2], t[:, 0]])
        j = np.concatenate([t[:, 1], t[:, 2], t[:, 0], t[:, 0], t[:, 1], t[:, 2]])
        A = sp.csr_matrix((np.ones(len(i)), (i, j)), shape=(V, V))
        A.data[:] = 1.0
        deg = np.asarray(A.sum(axis=1)).ravel()
        return np.divide(A @ values, deg, out=values.copy(), where=deg > 0)

    # -- clean-up ---------------------------------------------------------------------------------
    def release(self) -> None:
        """Release every GL object (and the context, if this renderer made it)."""
        if self.ctx is None:
            return
        self.glc.make_current()
        objs = [self.vao_final, self.vao_final_encode, self.prog_final_encode, self.vao_flat, *self.vao.values(), self.vbo_pos, self.vbo_nrm, self.ibo,
                self.prog_gouraud, self.prog_phong, self.prog_flat, self.prog_final,
                self.fbo_out, self.rb_out, self.fbo_scene, self.tex_linear]
        if self.samples:
            objs += [self.fbo_linear, self.rb_msaa, self.rb_msaa_depth]
        else:
            objs += [self.rb_depth]
        for obj in objs:
            obj.release()
        if self._own_context:
            self.glc.release()
        self.ctx = None
