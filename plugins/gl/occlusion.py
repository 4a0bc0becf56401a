"""Per-vertex ambient occlusion: cosine-weighted visibility from many directions, from depth maps.

Baked once from the rest pose (see :class:`~facs_engine_plugins.gl.scene.SceneRenderer`): it darkens
the inside of the mouth fold, the nostrils and the eye sockets. The depth maps are drawn with GL; the
visibility test and the smoothing are numpy.
"""

from __future__ import annotations

import math

import numpy as np

from . import shaders
from .camera import look_at

#: Least occlusion factor per part group: the bake sees the mouth and lids closed, so the teeth and
#: eyeballs would stay black once they open; the skin's cavities keep their full darkening. (A
#: lighting preset's ``occlusion_floor`` replaces these; they are the ``studio`` preset's.)
OCCLUSION_FLOOR = {"teeth": 0.7, "eyes": 0.55}


def fibonacci_sphere(n: int) -> np.ndarray:
    """(n, 3) unit vectors spread evenly over the sphere."""
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    r = np.sqrt(1 - z * z)
    phi = k * math.pi * (3 - math.sqrt(5))
    return np.c_[r * np.cos(phi), z, r * np.sin(phi)]


def ambient_occlusion(ctx, ibo, vertices: np.ndarray, normals: np.ndarray, triangles: np.ndarray,
                      lo: np.ndarray, hi: np.ndarray, directions: int = 64, resolution: int = 256) -> np.ndarray:
    """(V,) float32 cosine-weighted visibility of each vertex (1 = unoccluded).

    ``ctx``: a current moderngl context; ``ibo``: its int32 index buffer of ``triangles`` (T, 3);
    ``vertices``/``normals``: (V, 3) cm / unit; ``lo``..``hi``: the bounding box. The mesh is drawn
    orthographically from ``directions`` directions on the sphere into one atlas of depth maps; a
    vertex (nudged along its normal) is visible from a direction when it is not behind the depth there.
    """
    v = np.asarray(vertices, dtype=np.float32)
    n = normals
    dirs = fibonacci_sphere(directions)
    centre = (lo + hi) / 2
    radius = float(np.linalg.norm(hi - lo) / 2) or 1.0
    R = int(resolution)
    cols = int(math.ceil(math.sqrt(directions)))
    rows = int(math.ceil(directions / cols))
    tex = ctx.texture((cols * R, rows * R), 1, dtype="f4")
    depth = ctx.depth_renderbuffer((cols * R, rows * R))
    fbo = ctx.framebuffer([tex], depth)
    prog = shaders.program(ctx, "depth")
    vbo = ctx.buffer(v.tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "3f", "in_pos")], index_buffer=ibo, index_element_size=4)
    try:
        fbo.use()
        fbo.clear(1.0, 1.0, 1.0, 1.0, depth=1.0)
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.CULL_FACE)
        mats = []
        for k, d in enumerate(dirs):
            up = np.array([0.0, 1.0, 0.0]) if abs(d[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
            view = look_at(centre + d * 3 * radius, centre, up)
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
    finally:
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
    ao = 0.5 * ao + 0.5 * ring_mean(triangles, ao)
    return ao.astype(np.float32)


def ring_mean(triangles: np.ndarray, values: np.ndarray) -> np.ndarray:
    """(V,) mean of ``values`` over each vertex's one-ring neighbours (its own value where it has none)."""
    import scipy.sparse as sp

    t = triangles
    V = len(values)
    i = np.concatenate([t[:, 0], t[:, 1], t[:, 2], t[:, 1], t[:, 2], t[:, 0]])
    j = np.concatenate([t[:, 1], t[:, 2], t[:, 0], t[:, 0], t[:, 1], t[:, 2]])
    A = sp.csr_matrix((np.ones(len(i)), (i, j)), shape=(V, V))
    A.data[:] = 1.0
    deg = np.asarray(A.sum(axis=1)).ravel()
    return np.divide(A @ values, deg, out=values.copy(), where=deg > 0)


def with_floors(ao: np.ndarray, parts, floors: dict[str, float] | None = None) -> np.ndarray:
    """``ao`` with each part group's floor applied (a new array; ``parts``: FaceMesh.parts;
    ``floors``: group -> least factor, default :data:`OCCLUSION_FLOOR`)."""
    floors = OCCLUSION_FLOOR if floors is None else floors
    out = np.array(ao, dtype=np.float32)
    for part in parts:
        floor = floors.get(part.group, 0.0)
        a, b = part.vertices
        out[a:b] = floor + (1.0 - floor) * out[a:b]
    return out
