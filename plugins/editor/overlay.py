"""The lattice and the edit state drawn over a shaded view (moderngl lines and points).

Drawn into a :class:`SceneRenderer`'s scene framebuffer after its ``render`` and before its
``present``, so the scene's depth buffer hides what is behind the head. The lattice's own lines are
drawn where they are seen; the highlights (current row, block, fibres, points) also dimly where they
are hidden, so a selection behind the head stays in sight. Colours are sRGB (the target stores sRGB).

What is drawn (:meth:`LatticeOverlay.build`): the lattice's rows and columns on both halves, the
current row highlighted, crease rows, the selected muscle's block, fibres (bone -> skin) and its
radius ``a`` as three circles about each skin point, the selected points, the landmarks.
"""

from __future__ import annotations

import numpy as np

from facs_engine.lattice import LEFT, RIGHT

ROW = (0.30, 0.55, 0.85, 0.55)
COL = (0.25, 0.45, 0.70, 0.40)
CURRENT = (1.00, 0.85, 0.20, 1.0)
CREASE = (0.95, 0.35, 0.35, 0.9)
BLOCK = (1.00, 0.50, 0.10, 1.0)
FIBRE = (0.95, 0.15, 0.70, 1.0)
BONE = (0.90, 0.90, 0.95, 1.0)
SPHERE = (0.95, 0.40, 0.80, 0.7)
SELECTED = (0.20, 1.00, 0.90, 1.0)
LANDMARK = (0.95, 0.20, 0.95, 1.0)
LANDMARK_ON = (1.0, 1.0, 1.0, 1.0)
#: How much of a colour's alpha the hidden parts keep.
HIDDEN = 0.28

_VERT = """
#version 330
uniform mat4 u_mvp;
uniform float u_bias;
uniform float u_size;
in vec3 in_pos;
in vec4 in_col;
out vec4 v_col;
void main() {
    gl_Position = u_mvp * vec4(in_pos, 1.0);
    gl_Position.z -= u_bias * gl_Position.w;  // drawn just in front of the surface it lies on
    gl_PointSize = u_size;
    v_col = in_col;
}
"""
_FRAG = """
#version 330
uniform float u_alpha;
in vec4 v_col;
out vec4 f_col;
void main() { f_col = vec4(v_col.rgb, v_col.a * u_alpha); }
"""


def _segments(a: np.ndarray, b: np.ndarray, color) -> tuple[np.ndarray, np.ndarray]:
    pos = np.stack([a, b], axis=1).reshape(-1, 3)
    return pos, np.tile(np.asarray(color, np.float32), (len(pos), 1))


def _circle(centre: np.ndarray, radius: float, axis: int, n: int = 40) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0, 2 * np.pi, n + 1)
    u, v = [(1, 2), (0, 2), (0, 1)][axis]
    pts = np.tile(np.asarray(centre, np.float64), (n + 1, 1))
    pts[:, u] += radius * np.cos(t)
    pts[:, v] += radius * np.sin(t)
    return pts[:-1], pts[1:]


class LatticeOverlay:
    """GL buffers of the overlay for one face; :meth:`build` from an edit session, :meth:`draw` per view."""

    def __init__(self, ctx):
        self.ctx = ctx
        self.prog = ctx.program(vertex_shader=_VERT, fragment_shader=_FRAG)
        self.lines = ctx.buffer(reserve=1 << 16, dynamic=True)
        self.marks = ctx.buffer(reserve=1 << 14, dynamic=True)
        self.points = ctx.buffer(reserve=1 << 12, dynamic=True)
        self.vao_lines = ctx.vertex_array(self.prog, [(self.lines, "3f 4f", "in_pos", "in_col")])
        self.vao_marks = ctx.vertex_array(self.prog, [(self.marks, "3f 4f", "in_pos", "in_col")])
        self.vao_points = ctx.vertex_array(self.prog, [(self.points, "3f 4f", "in_pos", "in_col")])
        self.n_lines = self.n_marks = self.n_points = 0

    def build(self, session, skin: np.ndarray) -> None:
        """Rebuild the geometry from ``session`` with the skin drawn at ``skin`` (V_skin, 3)."""
        rig = session.rig
        if rig is None:
            self.n_lines = self.n_marks = self.n_points = 0
            return
        topo = rig.mesh.skin
        n, m = topo.n_rows, topo.n_cols
        ring = topo.ring  # (n, 2m - 2) vertex indices round each row
        P = np.asarray(skin, dtype=np.float64)[: topo.n_vertices]
        creases = set(session.doc.get(("lattice", "creases")) if session.doc.has(("lattice", "creases")) else [])
        parts_pos, parts_col = [], []

        def add(a, b, color):
            pos, col = _segments(a, b, color)
            parts_pos.append(pos)
            parts_col.append(col)

        # The lattice: every row round the head, every column, the crown's fan (one colour per row).
        row_pos = np.stack([P[ring], P[np.roll(ring, -1, axis=1)]], axis=2).reshape(-1, 3)
        row_col = np.tile(np.asarray(ROW, np.float32), (n, 1))
        for i in creases:
            if 0 <= i < n:
                row_col[i] = CREASE
        row_col = np.repeat(row_col, 2 * ring.shape[1], axis=0)
        add(P[ring[:-1]].reshape(-1, 3), P[ring[1:]].reshape(-1, 3), COL)
        add(np.repeat(P[topo.crown][None], ring.shape[1], 0), P[ring[0]], COL)
        parts_pos.insert(0, row_pos)
        parts_col.insert(0, row_col)
        self._upload_lines(self.lines, parts_pos, parts_col, "lines")
        # The highlights.
        parts_pos, parts_col = [], []
        if 0 <= session.row < n:
            add(P[ring[session.row]], P[np.roll(ring[session.row], -1)], CURRENT)
        if session.muscle is not None and session.muscle in rig.face.muscles:
            self._muscle(rig, session.muscle, P, add)
        self._upload_lines(self.marks, parts_pos, parts_col, "marks")

        pts, cols = [], []
        landmarks = session.doc.data.get("landmarks") or {}
        for name, lm in landmarks.items():
            try:
                v = topo.index(int(lm["row"]), int(lm["col"]))
            except (IndexError, KeyError, TypeError, ValueError):
                continue
            color = LANDMARK_ON if name == session.landmark else LANDMARK
            pts += [P[v], P[topo.mirror[v]]]
            cols += [color, color]
        # The selection last, so it is drawn over a landmark on the same crossing.
        for p in session.selection:
            if p[0] < 0:
                pts.append(P[topo.crown])
            else:
                v = topo.index(*p)
                pts += [P[v], P[topo.mirror[v]]]
            cols += [SELECTED] * (len(pts) - len(cols))
        data = np.c_[np.asarray(pts, np.float32).reshape(-1, 3), np.asarray(cols, np.float32).reshape(-1, 4)]
        self._write(self.points, data, "points")

    def _muscle(self, rig, name: str, P: np.ndarray, add) -> None:
        mu = rig.face.muscles[name]
        topo = rig.mesh.skin
        (r0, r1), (c0, c1) = mu.block.rows, mu.block.cols
        for side in (LEFT, RIGHT):
            grid = np.array([[topo.index(r, c, side) for c in range(c0, c1 + 1)] for r in range(r0, r1 + 1)])
            if grid.shape[1] > 1:
                add(P[grid[:, :-1]].reshape(-1, 3), P[grid[:, 1:]].reshape(-1, 3), BLOCK)
            if grid.shape[0] > 1:
                add(P[grid[:-1]].reshape(-1, 3), P[grid[1:]].reshape(-1, 3), BLOCK)
        mirror = np.array([-1.0, 1.0, 1.0])
        for f in mu.fibres:
            for s in (1.0, -1.0):
                k = mirror if s < 0 else np.ones(3)
                bone, skin = np.asarray(f.bone) * k, np.asarray(f.skin) * k
                add(bone[None], skin[None], FIBRE)
                for axis in range(3):
                    a, b = _circle(skin, mu.radius, axis)
                    add(a, b, SPHERE)

    def _upload_lines(self, buf, parts_pos, parts_col, what: str) -> None:
        if not parts_pos:
            setattr(self, f"n_{what}", 0)
            return
        data = np.c_[np.concatenate(parts_pos).astype(np.float32), np.concatenate(parts_col).astype(np.float32)]
        self._write(buf, data, what)

    def _write(self, buf, data: np.ndarray, what: str) -> None:
        raw = np.ascontiguousarray(data, dtype=np.float32).tobytes()
        if len(raw) > buf.size:
            buf.orphan(max(len(raw), 2 * buf.size))
        if raw:
            buf.write(raw)
        setattr(self, f"n_{what}", len(data))

    def draw(self, fbo, camera, size: tuple[int, int], point_size: float = 7.0) -> None:
        """Draw into ``fbo`` (the scene framebuffer, its depth still the shaded face's) for ``camera``."""
        ctx = self.ctx
        w, h = size
        fbo.use()
        mvp = camera.matrix(w / h).astype("f4")
        self.prog["u_mvp"].write(mvp.T.tobytes())
        self.prog["u_bias"].value = 0.002 if camera.ortho else 0.0005
        ctx.enable(ctx.BLEND | ctx.DEPTH_TEST | ctx.PROGRAM_POINT_SIZE)
        ctx.blend_func = ctx.SRC_ALPHA, ctx.ONE_MINUS_SRC_ALPHA
        fbo.depth_mask = False  # the overlay never hides the surface or itself
        self.prog["u_size"].value = point_size
        for func, alpha in ((">", HIDDEN), ("<=", 1.0)):
            ctx.depth_func = func
            self.prog["u_alpha"].value = alpha
            if self.n_lines and alpha == 1.0:
                self.vao_lines.render(ctx.LINES, vertices=self.n_lines)
            if self.n_marks:
                self.vao_marks.render(ctx.LINES, vertices=self.n_marks)
            if self.n_points:
                self.vao_points.render(ctx.POINTS, vertices=self.n_points)
        ctx.depth_func = "<"
        fbo.depth_mask = True
        ctx.disable(ctx.BLEND | ctx.DEPTH_TEST | ctx.PROGRAM_POINT_SIZE)

    def release(self) -> None:
        for obj in (self.vao_lines, self.vao_marks, self.vao_points, self.lines, self.marks, self.points, self.prog):
            obj.release()
