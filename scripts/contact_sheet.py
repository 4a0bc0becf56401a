"""Contact sheets for the gallery scripts: images laid out on white, with small burnt-in labels.

Images are (H, W, 3) uint8 sRGB arrays, as ``SceneRenderer.image`` returns them.
"""

from __future__ import annotations

import numpy as np


def gap(h: int, w: int = 8) -> np.ndarray:
    """A white spacer (h, w, 3)."""
    return np.full((h, w, 3), 255, np.uint8)


def label(img: np.ndarray, text: str) -> np.ndarray:
    """Burn a small label into the image's top-left corner, in place (5x7 bitmap font, no dependencies)."""
    x0, y0, s = 6, 6, 2
    for ch in text.upper():
        glyph = FONT.get(ch, FONT["?"])
        for gy, row in enumerate(glyph):
            for gx, bit in enumerate(row):
                if bit == "#":
                    img[y0 + gy * s:y0 + gy * s + s, x0 + gx * s:x0 + gx * s + s] = (20, 20, 20)
        x0 += 6 * s
        if x0 > img.shape[1] - 6 * s:
            break
    return img


FONT = {}
_SRC = {
    "A": " ### #   ##   #######   ##   ##   #", "B": "#### #   ##### #   ##   ##   ##### ",
    "C": " ### #   ##    #    #    #   # ### ", "D": "#### #   ##   ##   ##   ##   ##### ",
    "E": "######    ###  #    #    #    #####", "F": "######    ###  #    #    #    #    ",
    "G": " ### #   ##    # ####   ##   # ### ", "H": "#   ##   #######   ##   ##   ##   #",
    "I": " ###   #    #    #    #    #   ### ", "J": "  ###   #    #    #    ##   # ### ",
    "K": "#   ##  # ###  #  # #   ##   ##   #", "L": "#    #    #    #    #    #    #####",
    "M": "#   ### ### # ##   ##   ##   ##   #", "N": "#   ###  ## # ##  ###   ##   ##   #",
    "O": " ### #   ##   ##   ##   ##   # ### ", "P": "#### #   ##   ##### #    #    #    ",
    "Q": " ### #   ##   ##   ## # ##  #  ## #", "R": "#### #   ##   ##### # #  #  # #   #",
    "S": " ####    #     ###     #    #####  ", "T": "#####  #    #    #    #    #    #  ",
    "U": "#   ##   ##   ##   ##   ##   # ### ", "V": "#   ##   ##   ##   ##   # # #   #  ",
    "W": "#   ##   ##   ## # ## # ## # # # # ", "X": "#   ##   # # #   #   # # #   ##   #",
    "Y": "#   ##   # # #   #    #    #    #  ", "Z": "#####    #   #   #   #   #    #####",
    "0": " ### #   ##  ### # ###  ##   # ### ", "1": "  #   ##    #    #    #    #   ### ",
    "2": " ### #   #    #   #   #   #   #####", "3": " ### #   #    #  ##     ##   # ### ",
    "4": "   #   ##  # # #  # #####   #    # ", "5": "######    ####     #    ##   # ### ",
    "6": " ### #    #    #### #   ##   # ### ", "7": "#####    #   #   #   #    #    #   ",
    "8": " ### #   ##   # ### #   ##   # ### ", "9": " ### #   ##   # ####    #    # ### ",
    "+": "       #    #  #####  #    #       ", "-": "               #####               ",
    " ": " " * 35, "?": " ### #   #   #   #    #         #  ", "_": " " * 30 + "#####",
    ".": " " * 27 + " ##   ##  ", "(": "   #   #   #    #    #     #     # ", ")": " #     #     #    #    #   #   #   ",
    ":": "      ##   ##        ##   ##       ",
}
for k, v in _SRC.items():
    v = v.ljust(35)
    FONT[k] = [v[i * 5:(i + 1) * 5] for i in range(7)]


def sheet(rows: list[list[np.ndarray]], spacing: int = 6) -> np.ndarray:
    """Rows of images -> one image on white, ``spacing`` pixels between cells."""
    h = max(i.shape[0] for row in rows for i in row)
    w = max(sum(i.shape[1] for i in row) + spacing * (len(row) - 1) for row in rows)
    canvas = np.full((len(rows) * h + spacing * (len(rows) - 1), w, 3), 255, np.uint8)
    for ri, row in enumerate(rows):
        x = 0
        for img in row:
            canvas[ri * (h + spacing):ri * (h + spacing) + img.shape[0], x:x + img.shape[1]] = img
            x += img.shape[1] + spacing
    return canvas


def grid(cells: list[np.ndarray], cols: int, spacing: int = 6) -> np.ndarray:
    """Cells row by row, ``cols`` to a row (the last row padded with white)."""
    rows = [cells[i:i + cols] for i in range(0, len(cells), cols)]
    blank = np.full_like(cells[0], 255)
    rows[-1] = rows[-1] + [blank] * (cols - len(rows[-1]))
    return sheet(rows, spacing)
