"""Cameras in pure numpy: an orbit camera, the paper's four views framed on a head, the 2x2 layout.

Conventions (CONVENTIONS.md): world x toward the face's left (the viewer's right in the front view),
y up, z toward the viewer of the front view, centimetres. Matrices are (4, 4) float64, column vectors (``M @ p``), the
OpenGL clip conventions (NDC z in -1..1); upload them transposed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from facs_engine.errors import FacsError

VIEWS = ("front", "top", "side", "perspective")
CAMERAS = VIEWS + ("four",)
#: The 2x2 layout of ``four``: (view, column, row from the top).
FOUR_LAYOUT = (("front", 0, 0), ("side", 1, 0), ("top", 0, 1), ("perspective", 1, 1))
#: (yaw, pitch, orthographic) of each preset view.
VIEW_ANGLES = {"front": (0.0, 0.0, True), "top": (0.0, 90.0, True), "side": (90.0, 0.0, True), "perspective": (35.0, 18.0, False)}

#: A GL viewport: (x, y, width, height) in pixels, y from the bottom.
Viewport = tuple[int, int, int, int]


def look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """(4, 4) world -> view matrix of an eye at ``eye`` looking at ``target`` (view -z forward)."""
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

    def _memo(self, key, make: Callable[[], np.ndarray]) -> np.ndarray:
        """A copy of ``make()``, computed once per camera and key. A drawn frame asks for the same few
        matrices dozens of times (views, rectangles, picking), and numpy's small-array calls cost
        ~0.3 ms each time; the fields are frozen, so the matrices never change."""
        memo = self.__dict__.get("_matrices")
        if memo is None:
            memo = {}
            object.__setattr__(self, "_matrices", memo)  # not a field: equality, hash and replace() ignore it
        m = memo.get(key)
        if m is None:
            m = memo[key] = make()
        return m.copy()

    def view(self) -> np.ndarray:
        """(4, 4) world -> view matrix."""
        return self._memo("view", lambda: look_at(self.eye(), np.asarray(self.target, dtype=np.float64), self.up()))

    def projection(self, aspect: float) -> np.ndarray:
        """(4, 4) view -> clip matrix for a viewport of ``aspect`` = width / height."""
        return self._memo(("projection", float(aspect)), lambda: self._projection(float(aspect)))

    def _projection(self, aspect: float) -> np.ndarray:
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
        return self._memo(("matrix", float(aspect)), lambda: self.projection(aspect) @ self.view())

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

    def projection_toggled(self) -> "Camera":
        """Orthographic <-> perspective; to perspective at the distance that keeps the frame's height."""
        cam = replace(self, ortho=not self.ortho)
        if not cam.ortho:
            cam = replace(cam, distance=cam.half_height / math.tan(math.radians(cam.fov) / 2))
        return cam


def preset(view: str, lo: np.ndarray, hi: np.ndarray, aspect: float, margin: float = 1.08, points: np.ndarray | None = None) -> Camera:
    """The paper's view ``view`` (front, top, side, perspective) centred on the box ``lo``..``hi``.

    The frame fits the box's corners, or ``points`` (e.g. the rest vertices) when given, which frames
    the oblique perspective view tighter than the box would."""
    if view not in VIEW_ANGLES:
        raise FacsError(f"unknown camera {view!r}: choose one of {', '.join(CAMERAS)}")
    yaw, pitch, ortho = VIEW_ANGLES[view]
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


class Framing:
    """The preset views framed on one mesh's rest pose: ``camera(view, aspect)``, ``viewports``.

    ``rest``: (V, 3) rest vertices, cm; at most ~20k of them are kept to fit the frame.
    """

    def __init__(self, rest: np.ndarray):
        rest = np.asarray(rest, dtype=np.float64)
        self.lo, self.hi = rest.min(axis=0), rest.max(axis=0)
        step = max(1, len(rest) // 20000)
        self.points = rest[::step]
        self._cameras: dict[tuple[str, float], Camera] = {}  # the rest pose's framing, made once per view

    def camera(self, view: str, aspect: float) -> Camera:
        """The preset ``view`` framing the rest mesh for a viewport of ``aspect`` = width / height."""
        key = (view, float(aspect))
        if key not in self._cameras:
            self._cameras[key] = preset(view, self.lo, self.hi, aspect, points=self.points)
        return self._cameras[key]

    def viewports(self, camera: "str | Camera", width: int, height: int) -> list[tuple[Camera, Viewport]]:
        """(camera, viewport) per view of ``camera`` (a preset name, "four", or a Camera) in a W x H image."""
        return viewports(camera, width, height, self.camera)


def viewports(camera: "str | Camera", width: int, height: int, framed: Callable[[str, float], Camera]) -> list[tuple[Camera, Viewport]]:
    """(camera, (x, y, w, h) GL viewport, y from the bottom) per view of ``camera`` in a W x H image.

    ``framed(view, aspect)`` makes a preset camera (e.g. :meth:`Framing.camera`)."""
    W, H = width, height
    if isinstance(camera, Camera):
        return [(camera, (0, 0, W, H))]
    if camera == "four":
        wl, hb = W // 2, H // 2
        cols = ((0, wl), (wl, W - wl))
        rows = ((hb, H - hb), (0, hb))  # row 0 is the top half (GL y counts from the bottom)
        return [
            (framed(view, cols[c][1] / rows[r][1]), (cols[c][0], rows[r][0], cols[c][1], rows[r][1]))
            for view, c, r in FOUR_LAYOUT
        ]
    return [(framed(camera, W / H), (0, 0, W, H))]
