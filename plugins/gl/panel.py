"""The viewer's side panel, drawn in GL: a 5x7 bitmap font and rectangles in one draw call.

:class:`QuadBatch` is the immediate-mode drawing (rectangles, text); :class:`SliderPanel` lays out
the title, the play state, the scrub bar, a scrolling list of the :mod:`.sliders` and the key help,
and finds the slider under the mouse. (A GUI toolkit can replace this module: the sliders are data.)
"""

from __future__ import annotations

import numpy as np

from . import shaders
from .sliders import Slider, Sliders

PANEL_WIDTH = 300  # window pixels

# -- a 5x7 bitmap font (upper case; lower case is shown upper case) ----------------------------------
_FONT_ROWS = {
    "A": ".###.|#...#|#...#|#####|#...#|#...#|#...#", "B": "####.|#...#|#...#|####.|#...#|#...#|####.",
    "C": ".###.|#...#|#....|#....|#....|#...#|.###.", "D": "####.|#...#|#...#|#...#|#...#|#...#|####.",
    "E": "#####|#....|#....|####.|#....|#....|#####", "F": "#####|#....|#....|####.|#....|#....|#....",
    "G": ".###.|#...#|#....|#.###|#...#|#...#|.####", "H": "#...#|#...#|#...#|#####|#...#|#...#|#...#",
    "I": ".###.|..#..|..#..|..#..|..#..|..#..|.###.", "J": "..###|...#.|...#.|...#.|...#.|#..#.|.##..",
    "K": "#...#|#..#.|#.#..|##...|#.#..|#..#.|#...#", "L": "#....|#....|#....|#....|#....|#....|#####",
    "M": "#...#|##.##|#.#.#|#.#.#|#...#|#...#|#...#", "N": "#...#|#...#|##..#|#.#.#|#..##|#...#|#...#",
    "O": ".###.|#...#|#...#|#...#|#...#|#...#|.###.", "P": "####.|#...#|#...#|####.|#....|#....|#....",
    "Q": ".###.|#...#|#...#|#...#|#.#.#|#..#.|.##.#", "R": "####.|#...#|#...#|####.|#.#..|#..#.|#...#",
    "S": ".####|#....|#....|.###.|....#|....#|####.", "T": "#####|..#..|..#..|..#..|..#..|..#..|..#..",
    "U": "#...#|#...#|#...#|#...#|#...#|#...#|.###.", "V": "#...#|#...#|#...#|#...#|#...#|.#.#.|..#..",
    "W": "#...#|#...#|#...#|#.#.#|#.#.#|#.#.#|.#.#.", "X": "#...#|#...#|.#.#.|..#..|.#.#.|#...#|#...#",
    "Y": "#...#|#...#|.#.#.|..#..|..#..|..#..|..#..", "Z": "#####|....#|...#.|..#..|.#...|#....|#####",
    "0": ".###.|#...#|#..##|#.#.#|##..#|#...#|.###.", "1": "..#..|.##..|..#..|..#..|..#..|..#..|.###.",
    "2": ".###.|#...#|....#|...#.|..#..|.#...|#####", "3": "#####|...#.|..#..|...#.|....#|#...#|.###.",
    "4": "...#.|..##.|.#.#.|#..#.|#####|...#.|...#.", "5": "#####|#....|####.|....#|....#|#...#|.###.",
    "6": "..##.|.#...|#....|####.|#...#|#...#|.###.", "7": "#####|....#|...#.|..#..|.#...|.#...|.#...",
    "8": ".###.|#...#|#...#|.###.|#...#|#...#|.###.", "9": ".###.|#...#|#...#|.####|....#|...#.|.##..",
    ".": ".....|.....|.....|.....|.....|.##..|.##..", ":": ".....|.##..|.##..|.....|.##..|.##..|.....",
    "/": ".....|....#|...#.|..#..|.#...|#....|.....", "-": ".....|.....|.....|#####|.....|.....|.....",
    "+": ".....|..#..|..#..|#####|..#..|..#..|.....", "_": ".....|.....|.....|.....|.....|.....|#####",
    "%": "##...|##..#|...#.|..#..|.#...|#..##|...##", "(": "...#.|..#..|.#...|.#...|.#...|..#..|...#.",
    ")": ".#...|..#..|...#.|...#.|...#.|..#..|.#...", "=": ".....|.....|#####|.....|#####|.....|.....",
    "<": "...#.|..#..|.#...|#....|.#...|..#..|...#.", ">": ".#...|..#..|...#.|....#|...#.|..#..|.#...",
    ",": ".....|.....|.....|.....|.##..|..#..|.#...", "?": ".###.|#...#|....#|...#.|..#..|.....|..#..",
    "|": "..#..|..#..|..#..|..#..|..#..|..#..|..#..", "'": "..#..|..#..|.....|.....|.....|.....|.....",
    " ": ".....|.....|.....|.....|.....|.....|.....",
}  # fmt: skip
GLYPHS = "".join(_FONT_ROWS)


def font_atlas() -> np.ndarray:
    """(7, 6 * len(GLYPHS)) uint8 atlas, one 6-pixel cell per glyph (5 columns + 1 blank), 255 = ink."""
    atlas = np.zeros((7, 6 * len(GLYPHS)), dtype=np.uint8)
    for k, ch in enumerate(GLYPHS):
        for r, line in enumerate(_FONT_ROWS[ch].split("|")):
            for c, px in enumerate(line):
                if px == "#":
                    atlas[r, 6 * k + c] = 255
    return atlas


#: Colours of the panel, sRGB (the window framebuffer is written as is).
PANEL_BG = (0.16, 0.17, 0.19, 1.0)
_TEXT = (0.90, 0.91, 0.93, 1.0)
_DIM = (0.55, 0.57, 0.62, 1.0)
_TRACK = (0.30, 0.32, 0.36, 1.0)
_FILL = (0.35, 0.60, 0.90, 1.0)
_FILL_LIVE = (0.95, 0.62, 0.25, 1.0)
_KNOB = (0.95, 0.95, 0.97, 1.0)



class QuadBatch:
    """Immediate-mode 2-D drawing in window pixels (y down): rectangles and text, one draw call."""

    MAX_QUADS = 16384
    SCALE = 2  # font pixels per glyph pixel

    def __init__(self, ctx):
        self.ctx = ctx
        self.prog = shaders.program(ctx, "panel")
        atlas = font_atlas()
        self.font = ctx.texture((atlas.shape[1], atlas.shape[0]), 1, atlas.tobytes(), alignment=1)
        self.vbo = ctx.buffer(reserve=self.MAX_QUADS * 6 * 8 * 4, dynamic=True)
        self.vao = ctx.vertex_array(self.prog, [(self.vbo, "2f 2f 4f", "in_pos", "in_uv", "in_color")])
        self._quads: list[np.ndarray] = []
        self._n = 0
        self._index = {ch: k for k, ch in enumerate(GLYPHS)}

    def begin(self) -> None:
        self._quads = []
        self._n = 0

    def _add(self, x0, y0, x1, y1, u0, v0, u1, v1, color) -> None:
        if self._n >= self.MAX_QUADS:
            return
        c = tuple(color)
        self._quads.append(np.array([
            [x0, y0, u0, v0, *c], [x1, y0, u1, v0, *c], [x1, y1, u1, v1, *c],
            [x0, y0, u0, v0, *c], [x1, y1, u1, v1, *c], [x0, y1, u0, v1, *c],
        ], dtype=np.float32))  # fmt: skip
        self._n += 1

    def rect(self, x: float, y: float, w: float, h: float, color) -> None:
        self._add(x, y, x + w, y + h, -1, -1, -1, -1, color)

    def text(self, x: float, y: float, s: str, color=_TEXT, scale: int | None = None) -> float:
        """Draw ``s`` with its top-left at (x, y); returns the x after it."""
        k = scale or self.SCALE
        for ch in s.upper():
            g = self._index.get(ch, self._index["?"])
            # texelFetch coordinates: the cell's texels, v from the top row (row 0 of the atlas).
            self._add(x, y, x + 5 * k, y + 7 * k, 6 * g, 0, 6 * g + 5, 7, color)
            x += 6 * k
        return x

    @staticmethod
    def text_width(s: str, scale: int = SCALE) -> int:
        return 6 * scale * len(s)

    def end(self, width: int, height: int) -> None:
        if not self._quads:
            return
        data = np.concatenate(self._quads)
        self.vbo.write(data.tobytes())
        ctx = self.ctx
        ctx.enable(ctx.BLEND)
        ctx.blend_func = ctx.SRC_ALPHA, ctx.ONE_MINUS_SRC_ALPHA
        ctx.disable(ctx.DEPTH_TEST)
        self.font.use(0)
        self.prog["u_font"].value = 0
        self.prog["u_size"].value = (float(width), float(height))
        self.vao.render(ctx.TRIANGLES, vertices=len(data))
        ctx.disable(ctx.BLEND)

    def release(self) -> None:
        for o in (self.vao, self.vbo, self.font, self.prog):
            o.release()


class SliderPanel:
    """The panel's layout and drawing over ``sliders``; ``scroll`` is the list's offset in pixels."""

    def __init__(self, ctx, sliders: Sliders):
        self.batch = QuadBatch(ctx)
        self.sliders = sliders
        self.scroll = 0.0
        self._list_view = (0.0, 0.0, 0.0, 0)  # (top, bottom, row height, rows) of the last draw

    @property
    def row_height(self) -> float:
        return self._list_view[2]

    def draw(self, fw: int, fh: int, s: float, title: str, status: str, live: bool) -> None:
        """Header (``title``, ``status``, scrub bar), a scrolling list of one-line sliders, key help at
        the bottom; ``fw`` x ``fh`` framebuffer pixels, ``s`` framebuffer pixels per window pixel."""
        p = self.batch
        p.begin()
        k = max(1, int(round(QuadBatch.SCALE * s)))
        lh = 9 * k  # text line height
        pad = 10 * s
        width = PANEL_WIDTH * s
        th = 6 * s  # track height
        p.rect(0, 0, width, fh, PANEL_BG)
        for sl in self.sliders:
            sl.rect = (0, 0, 0, 0)
        y = pad
        p.text(pad, y, title[:22], _TEXT, k)
        y += lh + 2 * s
        p.text(pad, y, status, _DIM, k)
        y += lh + 2 * s
        self._draw_track(self.sliders.get("scrub"), pad, y, width - 2 * pad, th, s, live)
        y += th + 10 * s

        small = max(1, k // 2 + (1 if k > 2 else 0))
        help_lines = ["SPACE PLAY  </> STEP  L LOOP", "1-4 VIEW  F FOUR  W WIRE", "S SHOT  Z ZERO  P PANEL  Q QUIT"]
        help_top = fh - pad - (7 * small + 4 * s) * len(help_lines)
        # The list: section headings and one row per slider (label left, track right), scrolled.
        rows = self._rows()
        row_h = lh + 5 * s
        top, bottom = y, help_top - 4 * s
        self._list_view = (top, bottom, row_h, len(rows))
        max_scroll = max(0.0, len(rows) * row_h - (bottom - top))
        self.scroll = float(np.clip(self.scroll, 0.0, max_scroll))
        label_w = QuadBatch.text_width("AU00 0.00 E", k) + 8 * s
        for n, (heading, sl) in enumerate(rows):
            ry = top + n * row_h - self.scroll
            if ry < top - 0.5 or ry + row_h > bottom + 0.5:
                continue
            if sl is None:
                p.text(pad, ry + 2 * s, heading, _DIM, small if len(heading) > 20 else k)
                continue
            if sl.kind == "au":
                label = f"{sl.label:<4s} {sl.value:4.2f} {sl.letter}"
            else:
                label = f"{sl.label[:9].upper():<9s}"
            p.text(pad, ry, label, _TEXT, k)
            self._draw_track(sl, pad + label_w, ry + (lh - th) / 2 - s, width - 2 * pad - label_w, th, s, live)
        if max_scroll > 0:  # a scroll bar
            frac = (bottom - top) / (len(rows) * row_h)
            bar_h = max(12 * s, (bottom - top) * frac)
            bar_y = top + (bottom - top - bar_h) * (self.scroll / max_scroll)
            p.rect(width - 4 * s, bar_y, 3 * s, bar_h, _TRACK)
        hy = help_top
        for line in help_lines:
            p.text(pad, hy, line, _DIM, small)
            hy += 7 * small + 4 * s
        p.end(fw, fh)

    def _rows(self) -> list[tuple[str, Slider | None]]:
        rows: list[tuple[str, Slider | None]] = []
        for kind, heading in (("au", "ACTION UNITS (WHEEL SCROLLS)"), ("expression", "EXPRESSIONS")):
            items = self.sliders.of_kind(kind)
            if items:
                rows.append((heading, None))
                rows += [("", sl) for sl in items]
        return rows

    def _draw_track(self, sl: Slider, x: float, y: float, w: float, th: float, s: float, live: bool) -> None:
        p = self.batch
        sl.rect = (x, y, w, th)
        p.rect(x, y, w, th, _TRACK)
        fill = _FILL_LIVE if (live and sl.kind != "scrub") else _FILL
        p.rect(x, y, w * sl.value, th, fill)
        if sl.kind == "au":
            for t in range(1, 6):  # ticks at the FACS letters A..E (0.2 .. 1.0)
                p.rect(x + w * t / 5 - s, y + th, 2 * s, 3 * s, _DIM)
        p.rect(x + w * sl.value - 2 * s, y - 3 * s, 4 * s, th + 6 * s, _KNOB)

    def scroll_to(self, key: str) -> None:
        """Scroll the list so the slider ``key`` is in view (the next draw shows it)."""
        top, bottom, row_h, _ = self._list_view
        if not row_h:
            return
        keys = [sl.key if sl is not None else None for _, sl in self._rows()]
        if key not in keys:
            return
        y = keys.index(key) * row_h
        if y < self.scroll:
            self.scroll = y
        elif y + row_h > self.scroll + (bottom - top):
            self.scroll = y + row_h - (bottom - top)

    def slider_at(self, x: float, y: float) -> Slider | None:
        """The slider whose track (with a small margin) is under framebuffer pixel (x, y), if any."""
        for sl in self.sliders:
            rx, ry, rw, rh = sl.rect
            if rw and rx - 6 <= x <= rx + rw + 6 and ry - 8 <= y <= ry + rh + 8:
                return sl
        return None

    @staticmethod
    def value_at(sl: Slider, x: float) -> float:
        """The value 0..1 of ``sl`` at framebuffer x."""
        rx, _, rw, _ = sl.rect
        return float(np.clip((x - rx) / rw, 0.0, 1.0))

    def release(self) -> None:
        self.batch.release()
