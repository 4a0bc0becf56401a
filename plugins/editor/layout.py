"""The editor's four views (the paper's front, top, side and perspective), laid out in a 2x2 grid
whose centre splitter moves, or one view maximised; their cameras, framed once and then panned,
zoomed or (perspective) orbited. Pure numpy: rectangles and cameras, no GL.

Rectangles are (x, y, w, h) in framebuffer pixels with y from the *top* of the window (as the
mouse reports); :func:`gl_viewport` turns one into a GL viewport (y from the bottom).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from facs_engine_plugins.gl.camera import VIEWS, Camera, Framing

Rect = tuple[int, int, int, int]
#: The 2x2 grid: view -> (column, row from the top), as the viewer's ``four`` layout.
GRID = {"front": (0, 0), "side": (1, 0), "top": (0, 1), "perspective": (1, 1)}
#: Splitter positions are kept between these fractions of the area.
SPLIT_RANGE = (0.15, 0.85)


def gl_viewport(rect: Rect, framebuffer_height: int) -> tuple[int, int, int, int]:
    x, y, w, h = rect
    return x, framebuffer_height - y - h, w, h


@dataclass
class Layout:
    """The views' area ``area`` (x, y, w, h), the splitter at fractions ``split`` = (sx, sy), and the
    maximised view (None: all four)."""

    area: Rect = (0, 0, 800, 600)
    split: tuple[float, float] = (0.5, 0.5)
    maximised: str | None = None
    gap: int = 2

    def rects(self) -> dict[str, Rect]:
        """View name -> rectangle of the views shown."""
        x, y, w, h = self.area
        if self.maximised:
            return {self.maximised: (x, y, max(w, 8), max(h, 8))}
        cx = int(round(w * self.split[0]))
        cy = int(round(h * self.split[1]))
        g = self.gap
        cols = ((x, max(cx - g, 8)), (x + cx + g, max(w - cx - g, 8)))
        rows = ((y, max(cy - g, 8)), (y + cy + g, max(h - cy - g, 8)))
        return {v: (cols[c][0], rows[r][0], cols[c][1], rows[r][1]) for v, (c, r) in GRID.items()}

    def view_at(self, px: float, py: float) -> str | None:
        for name, (x, y, w, h) in self.rects().items():
            if x <= px < x + w and y <= py < y + h:
                return name
        return None

    def on_splitter(self, px: float, py: float, tolerance: int = 4) -> bool:
        if self.maximised:
            return False
        x, y, w, h = self.area
        if not (x <= px < x + w and y <= py < y + h):
            return False
        cx, cy = x + w * self.split[0], y + h * self.split[1]
        return abs(px - cx) <= tolerance + self.gap or abs(py - cy) <= tolerance + self.gap

    def move_splitter(self, px: float, py: float) -> None:
        x, y, w, h = self.area
        lo, hi = SPLIT_RANGE
        self.split = (float(np.clip((px - x) / max(w, 1), lo, hi)), float(np.clip((py - y) / max(h, 1), lo, hi)))

    def toggle_maximised(self, view: str) -> None:
        self.maximised = None if self.maximised == view else view


@dataclass
class ViewCameras:
    """A camera per view, framed on ``framing`` (the rest mesh); ``camera(view, aspect)`` keeps each
    view's pan, zoom and orbit while the aspect follows its rectangle."""

    framing: Framing
    cameras: dict[str, Camera] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.reset()

    def reset(self, view: str | None = None) -> None:
        for v in [view] if view else VIEWS:
            self.cameras[v] = self.framing.camera(v, 1.0)

    def camera(self, view: str, aspect: float) -> Camera:
        """The view's camera for a rectangle of ``aspect`` = w / h: orthographic views keep the frame's
        height, so a wide rectangle shows more to the sides."""
        cam = self.cameras[view]
        if cam.ortho and aspect < 1.0:
            return replace(cam, half_height=cam.half_height / aspect)  # a tall view: keep the width
        return cam

    def pan(self, view: str, dx: float, dy: float, height_px: int) -> None:
        """Move by (dx, dy) pixels of a view ``height_px`` tall."""
        self.cameras[view] = self.cameras[view].panned(-dx * 2.0 / height_px, dy * 2.0 / height_px)

    def zoom(self, view: str, steps: float) -> None:
        self.cameras[view] = self.cameras[view].zoomed(0.9**steps)

    def orbit(self, view: str, dx: float, dy: float, size_px: tuple[int, int]) -> None:
        """Orbit the perspective view (the orthographic ones keep the paper's fixed directions)."""
        if self.cameras[view].ortho:
            return
        w, h = size_px
        self.cameras[view] = self.cameras[view].orbited(-dx * 180.0 / w, dy * 180.0 / h)
