#!/usr/bin/env python
"""Design script of the shipped default face: writes ``default.yaml`` next to itself.

The head is built the way the paper's designer works (Zhan et al. 1998, §1.1): layer by layer from
the crown down, the same number m of points in every layer, on the designed half x >= 0 only (the
engine mirrors it). Each layer is first laid on a smooth "base" head (horizontal super-ellipse
sections through an axis at x = 0, z = ZC), then the face relief is added (brow ridge, orbit,
nose, cheekbones, lips, chin), and finally the cavities are placed as folds of the same sheet:

* eyes: the upper-lid rows run over the lid, round the lid margin (a crease row) and wrap the
  eyeball sphere from behind (the conjunctival sac), meeting the lower-lid rows at the back;
* nostrils: a shallow upward pocket under the nose tip in the columns beside the columella;
* mouth: the upper-lip rows curl in front of and over the upper teeth, the lower-lip rows under
  the lower teeth, both meeting at the back of the oral cavity.

Outside a cavity's columns its rows are ordinary skin rows, spread out so no quad collapses.

Units are centimetres; y up, z forward, x toward the face's left. Proportions follow common adult
anthropometric norms (Farkas): see README.md in this folder.

Run:  python au_library/faces/design_default.py      (numpy and ruamel.yaml; deterministic output)
"""

from __future__ import annotations

import io
import math
import sys
from pathlib import Path

import numpy as np
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import default_appearance  # noqa: E402  (the appearance section lives beside this script)

# --------------------------------------------------------------------------------------------
# Key proportions (cm)
# --------------------------------------------------------------------------------------------
ZC = -0.5                     # vertical axis of the head's meridians (about the ear's fore-aft position)
Y0, H_CRAN = 2.0, 10.0        # cranium super-ellipsoid: centre height, vertical half-axis -> crown y = 12
CROWN = (0.0, Y0 + H_CRAN, ZC)
EYE_C = np.array([3.15, 0.6, 7.1])   # eyeball centre: inter-pupil 6.3, eye line ~ half the head height
R_EYE = 1.2                   # eyeball radius (adult globe ~2.4 cm across)
Y_STOMION = -7.1              # lip line: ~1/3 of the way from subnasale (-4.8) to menton (-11)
MOUTH_CORNER_X = 2.5          # mouth width ~5 cm

# --------------------------------------------------------------------------------------------
# Layers (rows) from the crown down: (name, y at the face front)
# Close rows at brows, lids, nose and lips; wide ones over the cranium and neck.
# --------------------------------------------------------------------------------------------
ROWS = [
    ("cranium_0", 11.55), ("cranium_1", 10.85), ("cranium_2", 9.9), ("cranium_3", 8.75),
    ("hairline", 7.55), ("forehead_0", 6.35), ("forehead_1", 5.25), ("forehead_2", 4.3),
    ("forehead_3", 3.5),
    ("brow_top", 3.0), ("brow", 2.55), ("brow_low", 2.1),
    # upper lid (outer skin), its margin (crease), the socket fold, the lower lid margin and lid
    ("lid_sulcus", 1.75), ("lid_upper", 1.45), ("lid_pretarsal", 1.2), ("lid_margin_upper", 1.0),
    ("socket_u1", 0.9), ("socket_u2", 0.8), ("socket_back", 0.65), ("socket_l2", 0.5), ("socket_l1", 0.38),
    ("lid_margin_lower", 0.22), ("lid_lower", -0.15), ("lid_cheek", -0.65),
    ("malar", -1.3), ("cheek", -2.1),
    # nose: lower dorsum, tip, lobule underside, the nostril fold, subnasale
    ("nose_low", -2.85), ("nose_tip", -3.4), ("infratip", -3.9), ("nostril_in", -4.15),
    ("nostril_out", -4.45), ("subnasale", -4.8),
    # mouth: upper lip, its margin, the mouth fold (5 rows), lower lip margin, lower lip
    ("upper_lip", -5.55), ("upper_lip_border", -6.25), ("upper_vermilion", -6.7),
    ("lip_margin_upper", -6.95), ("mouth_u1", -7.0), ("mouth_u2", -7.05), ("mouth_back", -7.1),
    ("mouth_l2", -7.15), ("mouth_l1", -7.2), ("lip_margin_lower", -7.25),
    ("lower_vermilion", -7.65), ("lower_lip_border", -8.15),
    ("mentolabial", -8.85), ("chin", -9.7), ("chin_low", -10.5), ("menton", -11.0),
    ("submental_0", -11.3), ("submental_1", -11.6), ("submental_2", -11.95), ("throat", -12.5),
    ("neck_0", -14.0), ("neck_1", -15.5), ("neck_2", -17.0),
]
ROW = {name: i for i, (name, _) in enumerate(ROWS)}
Y_FRONT = np.array([y for _, y in ROWS])
N_ROWS = len(ROWS)

# Face columns: x at the eye line (the rest sweep round the side and back at even angles).
FACE_COL_X = [0.0, 0.35, 0.7, 1.05, 1.4, 1.75, 2.05, 2.5, 2.85, 3.15, 3.5, 3.85, 4.25, 4.6,
              5.1, 5.7, 6.3, 6.85]
M_COLS = 34
COL = {
    "midline": 0, "nostril_first": 1, "nostril_last": 3, "nose_wing": 4, "inner_canthus": 5,
    "eye_first": 6, "mouth_corner": 7, "pupil": 9, "eye_last": 12, "outer_canthus": 13,
    "last_face": 17, "back_midline": M_COLS - 1,
}
EYE_COLS = range(COL["inner_canthus"], COL["outer_canthus"] + 1)      # 5..13 (corners are pockets)
MOUTH_COLS = range(0, COL["mouth_corner"] + 1)                          # 0..7 (7 = the corner)
NOSE_COLS = range(0, COL["inner_canthus"] + 1)                          # 0..5

# --------------------------------------------------------------------------------------------
# Base head: horizontal super-ellipse sections (half-width W, front F, back B from the axis)
# --------------------------------------------------------------------------------------------
P_FRONT, P_BACK = 2.5, 2.2     # the face is flatter than the back of the head

# Below the brow: tabulated section sizes (bizygomatic ~13.5, bigonial ~10.5, neck ~11 wide).
_TAB_Y = [-17.0, -14.0, -12.5, -11.95, -11.6, -11.3, -11.0, -10.0, -8.5, -7.0, -5.0, -3.0, -1.0, 1.0, 3.0]
_TAB_W = [5.4, 4.85, 4.65, 4.7, 4.75, 4.85, 5.0, 5.2, 5.45, 5.85, 6.35, 6.85, 7.2, 7.45, None]
_TAB_F = [4.3, 4.1, 4.2, 4.9, 5.9, 7.2, 8.4, 9.5, 9.9, 10.15, 9.85, 9.5, 9.4, 9.6, None]
_TAB_B = [5.4, 5.3, 5.2, 5.2, 5.2, 5.22, 5.25, 5.4, 5.8, 6.4, 7.5, 8.6, 9.2, 9.5, None]


def _cranium(y: float) -> tuple[float, float, float]:
    """Section of the cranium super-ellipsoid (boxier than an ellipsoid: a vertical forehead)."""
    t = min(abs((y - Y0) / H_CRAN), 1.0)
    s = (1.0 - t ** 2.4) ** (1 / 2.4)
    return 7.6 * s, 9.9 * s, 9.6 * s


def section(y: float) -> tuple[float, float, float]:
    if y >= 3.0:
        return _cranium(y)
    w3, f3, b3 = _cranium(3.0)
    W = np.interp(y, _TAB_Y, _TAB_W[:-1] + [w3])
    F = np.interp(y, _TAB_Y, _TAB_F[:-1] + [f3])
    B = np.interp(y, _TAB_Y, _TAB_B[:-1] + [b3])
    return float(W), float(F), float(B)


# The face's sections: broad and flat at the brow, a rounder muzzle at the mouth, a narrow chin.
_P_Y = [-17.0, -12.0, -11.0, -9.5, -7.0, -4.0, -1.0, 1.0, 3.0]
_P_F = [2.1, 2.0, 1.8, 1.95, 2.05, 2.2, 2.35, 2.45, 2.5]


def base_radius(theta: float, y: float) -> float:
    W, F, B = section(y)
    s, c = math.sin(theta), math.cos(theta)
    if c >= 0:
        p = float(np.interp(y, _P_Y, _P_F))
        return (abs(s / W) ** p + abs(c / F) ** p) ** (-1 / p)
    return (abs(s / W) ** P_BACK + abs(c / B) ** P_BACK) ** (-1 / P_BACK)


def _g(x, y, cx, cy, sx, sy):
    return math.exp(-(((x - cx) / sx) ** 2) - ((y - cy) / sy) ** 2)


def _smooth(e0, e1, v):
    t = min(max((v - e0) / (e1 - e0), 0.0), 1.0)
    return t * t * (3 - 2 * t)


NOSE_Y = [-4.8, -3.9, -3.4, -2.85, -2.0, -1.0, 0.0, 1.0, 1.6]
NOSE_H = [0.0, 1.75, 2.45, 2.25, 1.8, 1.3, 0.8, 0.3, 0.0]        # nose projection above the face
NOSE_W = [1.9, 1.85, 1.75, 1.5, 1.25, 1.1, 1.0, 0.95, 0.9]        # half-width of the nose ridge


def relief(x: float, y: float) -> float:
    """Face relief (cm, outward) added to the base head on the front."""
    r = 0.0
    # brow ridge (supraorbital torus) and glabella
    r += 0.32 * _g(x, y, 2.4, 2.55, 3.0, 0.7)
    # orbit: the eye region sits back under the brow, above the cheekbone
    r -= 0.55 * _g(x, y, 3.2, 0.55, 1.9, 1.25)
    # temple hollow
    r -= 0.35 * _g(x, y, 6.3, 2.2, 1.0, 1.8)
    # cheekbone (malar eminence) and the soft cheek over it
    r += 0.5 * _g(x, y, 4.6, -1.7, 1.4, 1.1)
    # the cheek fullness lateral of the nasolabial fold; hollow under the cheekbone
    r += 0.28 * _g(x, y, 3.1, -4.2, 0.9, 1.1)
    r -= 0.3 * _g(x, y, 5.2, -5.6, 1.0, 1.4)
    # nose: a rounded ridge along the midline, with the alar wings at the base
    h = float(np.interp(y, NOSE_Y, NOSE_H))
    w = float(np.interp(y, NOSE_Y, NOSE_W))
    u = x / w
    if u < 1:
        r += h * (1 - u * u) ** 2
    r += 0.6 * _g(x, y, 1.35, -3.85, 0.45, 0.4)
    # lips (only within the mouth's width) and the recessed mouth corner: each lip's rolled red
    # bulges round its own middle, which follows the outline toward the corner (lip_outline), with
    # a slight ridge along the vermilion border (the "white roll")
    lipw = _smooth(MOUTH_CORNER_X + 0.35, MOUTH_CORNER_X - 0.6, x)
    up, lo = lip_outline(min(x, MOUTH_CORNER_X))
    ys = stomion_y(min(x, MOUTH_CORNER_X))
    r += lipw * (0.42 * _g(0, y, 0, ys + 0.55 * up, 1, 0.25 + 0.25 * up)
                 + 0.34 * _g(0, y, 0, ys - 0.6 * lo, 1, 0.22 + 0.25 * lo)
                 + 0.05 * _g(0, y, 0, ys + up, 1, 0.07) + 0.04 * _g(0, y, 0, ys - lo, 1, 0.07))
    r -= 0.25 * _g(x, y, MOUTH_CORNER_X, Y_STOMION, 0.55, 0.55)
    # philtrum groove
    r -= 0.08 * _g(x, y, 0, -5.7, 0.35, 0.6)
    # mentolabial sulcus and chin (pogonion)
    r -= 0.28 * _g(x, y, 0, -8.85, 1.7, 0.38)
    r += 0.75 * _g(x, y, 0, -9.9, 2.0, 0.9)
    # the lower border of the mandible: below it the skin falls back to the neck
    yb = -10.9 + 2.1 * min(x / 5.2, 1.1) ** 2
    r -= 0.9 * _smooth(yb + 0.1, yb - 1.0, y) * _smooth(0.6, 2.2, x) * _smooth(-12.4, -11.2, y)
    return r


def skin_point(theta: float, y: float) -> np.ndarray:
    """A point on the (fold-free) skin: base head plus relief, along the meridian theta."""
    rb = base_radius(theta, y)
    s, c = math.sin(theta), math.cos(theta)
    front = _smooth(0.05, 0.45, c)          # relief only on the face side of the head
    r = rb + front * relief(rb * s, y)
    return np.array([r * s, y, ZC + r * c])


def _theta_for_x(x: float, y: float) -> float:
    lo, hi = 0.0, math.pi / 2
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if base_radius(mid, y) * math.sin(mid) < x:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def column_angles() -> np.ndarray:
    """Meridian angles: face columns at the given x on the eye line; the rest evenly to the back."""
    th = [_theta_for_x(x, EYE_C[1]) if x > 0 else 0.0 for x in FACE_COL_X]
    n_back = M_COLS - len(th)
    t_last = th[-1]
    # grow the spacing gently from the face's to the back's
    steps = np.linspace(1.0, 1.6, n_back)
    steps = steps / steps.sum() * (math.pi - t_last)
    th += list(t_last + np.cumsum(steps))
    th[-1] = math.pi
    return np.array(th)


# --------------------------------------------------------------------------------------------
# Row heights per column: feature layout on the face, evenly spread away from a feature
# --------------------------------------------------------------------------------------------
def _band(first: str, last: str) -> tuple[int, int]:
    return ROW[first], ROW[last]


BANDS = {
    # band rows (inclusive), weights per column of the feature's own layout
    "eye": (_band("lid_sulcus", "lid_cheek"),
            {4: 0.75, 3: 0.4, 2: 0.15, 14: 0.75, 15: 0.45, 16: 0.2, **{j: 1.0 for j in EYE_COLS}}),
    "nose": (_band("nose_low", "subnasale"),
             {6: 0.6, 7: 0.35, 8: 0.15, **{j: 1.0 for j in NOSE_COLS}}),
    "mouth": (_band("upper_vermilion", "lower_vermilion"),
              {8: 0.7, 9: 0.45, 10: 0.25, 11: 0.1, **{j: 1.0 for j in MOUTH_COLS}}),
}


def row_heights(thetas: np.ndarray) -> np.ndarray:
    y = np.repeat(Y_FRONT[:, None], M_COLS, axis=1)
    for (i0, i1), wcol in BANDS.values():
        ya, yb = Y_FRONT[i0 - 1], Y_FRONT[i1 + 1]
        k = np.arange(i0, i1 + 1)
        uniform = ya + (yb - ya) * (k - (i0 - 1)) / (i1 + 1 - (i0 - 1))
        for j in range(M_COLS):
            w = wcol.get(j, 0.0)
            y[i0:i1 + 1, j] = w * Y_FRONT[i0:i1 + 1] + (1 - w) * uniform
    # Round the side and back of the head the face's detail rows are spread evenly between the
    # brow and the throat (no reason for close rows on the occiput).
    i0, i1 = ROW["brow"], ROW["throat"]
    even = np.linspace(Y_FRONT[i0], Y_FRONT[i1], i1 - i0 + 1)
    for j in range(M_COLS):
        w = _smooth(math.radians(55), math.radians(100), thetas[j])
        y[i0:i1 + 1, j] = (1 - w) * y[i0:i1 + 1, j] + w * even
    return y


# --------------------------------------------------------------------------------------------
# The cavities
# --------------------------------------------------------------------------------------------
# Eye rows: (row, angle from +z toward +y about the eye centre in the column's plane, deg;
#            thickness of the shell outside the eyeball, cm). None = the margin's angle.
EYE_SHELL = [
    ("lid_sulcus", 70.0, 0.62), ("lid_upper", 52.0, 0.36), ("lid_pretarsal", "mu+13", 0.17),
    # the upper margin sits a little further off the globe than the lower one, so a closed upper lid
    # lies just in front of the lower margin and hides the globe completely (no slit of sclera)
    ("lid_margin_upper", "mu", 0.11),
    # the socket rows lie well off the globe (they are hidden), so a closing lid that turns them
    # about the eye centre keeps every chord between them outside the eyeball
    ("socket_u1", 56.0, 0.16), ("socket_u2", 112.0, 0.45), ("socket_back", 180.0, 0.7),
    ("socket_l2", -115.0, 0.45), ("socket_l1", -58.0, 0.16),
    ("lid_margin_lower", "ml", 0.06), ("lid_lower", "ml-14", 0.22), ("lid_cheek", -58.0, 0.47),
]


def margin_heights(x: float) -> tuple[float, float]:
    """Upper and lower lid margin heights above the eye centre (palpebral fissure ~1 cm high,
    upper lid over the iris top, a slight upward canthal tilt laterally)."""
    tilt = 0.07 * (x - EYE_C[0])
    hu = 0.5 * max(0.0, 1 - ((x - 3.05) / 1.5) ** 2) ** 0.6
    hl = -0.46 * max(0.0, 1 - ((x - 3.25) / 1.5) ** 2) ** 0.6
    return hu + tilt, hl + tilt


def _shell_point(x: float, phi_deg: float, t: float) -> np.ndarray:
    dx = x - EYE_C[0]
    rho = math.sqrt(max((R_EYE + t) ** 2 - dx * dx, 1e-6))
    p = math.radians(phi_deg)
    return np.array([x, EYE_C[1] + rho * math.sin(p), EYE_C[2] + rho * math.cos(p)])


def build_eye(P: np.ndarray) -> None:
    """Lids and socket in the eye's columns (5..13). Columns 5 and 13 are the canthi: small pockets."""
    j_in, j_out = COL["inner_canthus"], COL["outer_canthus"]
    for j in range(COL["eye_first"], COL["eye_last"] + 1):
        x = FACE_COL_X[j]
        dx = x - EYE_C[0]
        hu, hl = margin_heights(x)
        rho_m = math.sqrt((R_EYE + 0.07) ** 2 - dx * dx)
        mu = math.degrees(math.asin(hu / rho_m))
        ml = math.degrees(math.asin(hl / rho_m))
        for name, phi, t in EYE_SHELL:
            if isinstance(phi, str):
                base = mu if phi.startswith("mu") else ml
                phi = base + (float(phi[2:]) if len(phi) > 2 else 0.0)
            P[ROW[name], j] = _shell_point(x, phi, t)
    # canthi: the fold closes to a small pocket, the lids run straight to the brow / cheek skin
    for j, centre, r_p in ((j_in, (0.0, 0.6), 0.22), (j_out, (0.12, 0.2), 0.2)):
        x = FACE_COL_X[j]
        cy, cz = EYE_C[1] + centre[0], EYE_C[2] + centre[1]
        ring = {"lid_margin_upper": 14, "socket_u1": 62, "socket_u2": 115, "socket_back": 180,
                "socket_l2": -115, "socket_l1": -62, "lid_margin_lower": -14}
        for name, phi in ring.items():
            p = math.radians(phi)
            P[ROW[name], j] = (x, cy + r_p * math.sin(p), cz + r_p * math.cos(p))
        top, mu = P[ROW["brow_low"], j], P[ROW["lid_margin_upper"], j]
        for name, s in (("lid_pretarsal", 0.25), ("lid_upper", 0.5), ("lid_sulcus", 0.75)):
            P[ROW[name], j] = mu + s * (top - mu) + (0, 0, 0.12 * math.sin(math.pi * s))
        bot, ml = P[ROW["malar"], j], P[ROW["lid_margin_lower"], j]
        for name, s in (("lid_lower", 0.33), ("lid_cheek", 0.66)):
            P[ROW[name], j] = ml + s * (bot - ml) + (0, 0, 0.1 * math.sin(math.pi * s))


# Mouth fold: (dy, dz) from the lip contact point at the midline, and at the corner (a small ring)
MOUTH_FOLD = ["lip_margin_upper", "mouth_u1", "mouth_u2", "mouth_back", "mouth_l2", "mouth_l1",
              "lip_margin_lower"]
# The margins 0.02 mm apart at the midline: at rest the lips meet. Where the teeth are (TEETH_FOLD),
# the inner lower lip behind the contact line runs 5 mm back level with it (mouth_l1: the lips'
# seal, so a ray through the contact line meets lip, not the upper incisors' edges behind it), then
# down in front of and under the lower incisors (mouth_l2) to a mouth back 1.6 cm below the lip line;
# out toward the corner (MOUTH_SIDE) the inner lower lip falls straight away as a plain fold.
MOUTH_MID = [(0.001, -0.1), (1.15, -0.95), (1.55, -3.1), (-1.6, -5.5), (-2.6, -1.9), (0.005, -0.5),
             (-0.001, -0.1)]
MOUTH_SIDE = [(0.001, -0.1), (1.15, -0.95), (1.55, -3.1), (0.0, -4.9), (-1.8, -3.1), (-1.35, -0.9),
              (-0.001, -0.1)]
TEETH_FOLD = (0.65, 0.85)  # fold depth share f over which MOUTH_SIDE turns into MOUTH_MID
UPPER_ARCH_WIDTH = 3.2    # cm, the upper teeth's arch
LOWER_ARCH = (2.7, 1.0)   # the lower teeth's arch width and depth, cm: mouth_l2 follows it back, so
                          # the floor stays under the back teeth when the jaw swings them back
_RING = [20, 65, 115, 180, -115, -65, -20]
MOUTH_CORNER = [(0.15 * math.sin(math.radians(a)), -0.22 + 0.15 * math.cos(math.radians(a))) for a in _RING]


def stomion_y(x: float) -> float:
    return Y_STOMION + 0.12 * (x / MOUTH_CORNER_X) ** 2


def build_mouth(P: np.ndarray, thetas: np.ndarray) -> None:
    xc = skin_point(thetas[COL["mouth_corner"]], stomion_y(MOUTH_CORNER_X))[0]
    for j in MOUTH_COLS:
        ys = stomion_y(FACE_COL_X[j])
        S = skin_point(thetas[j], ys)
        f = max(0.0, 1 - (S[0] / xc) ** 2) ** 0.4 if j < COL["mouth_corner"] else 0.0   # full depth well out to the sides
        up, lo = lip_outline(FACE_COL_X[j])
        up0, lo0 = lip_outline(0.0)
        g = _smooth(*TEETH_FOLD, f)
        arch = LOWER_ARCH[1] * (min(FACE_COL_X[j] / (LOWER_ARCH[0] / 2), 1.0)) ** 2
        for name, m, side, cor in zip(MOUTH_FOLD, MOUTH_MID, MOUTH_SIDE, MOUTH_CORNER):
            m = (m[0], m[1] - arch) if name == "mouth_l2" else m
            mid = (g * m[0] + (1 - g) * side[0], g * m[1] + (1 - g) * side[1])
            # the inner lip behind the red is as tall as the red above it: it tapers with the outline
            k = {"mouth_l1": max(lo / lo0, 0.85), "mouth_l2": max(lo / lo0, 0.85)}.get(name, 1.0)
            dy = cor[0] + f * (k * mid[0] - cor[0])
            if name in ("lip_margin_upper", "lip_margin_lower") and j < COL["mouth_corner"]:
                dy = mid[0]  # the lips meet along the whole line, not only at the midline
            if name == "mouth_l1":
                dy = g * m[0] + (1 - g) * dy  # the seal is level along the teeth, not tapered with the fold
            dz = cor[1] + f * (mid[1] - cor[1])
            P[ROW[name], j] = S + (0.0, dy, dz)


def build_nose(P: np.ndarray, thetas: np.ndarray) -> None:
    """Underside of the nose in columns 0..4: lobule, nostril fold (cols 1..3), subnasale."""
    for j in range(0, COL["nose_wing"] + 1):
        T = P[ROW["nose_tip"], j]
        S = P[ROW["subnasale"], j]
        # the underside runs from the tip back to the lip, bowing downward
        def curve(s):
            q = T + s * (S - T)
            return q + np.array([0.0, -0.38 * math.sin(math.pi * s) * (1 - 0.3 * s), 0.0])
        depth = {1: 0.32, 2: 0.45, 3: 0.36}.get(j, 0.0)     # nostril pocket height
        P[ROW["infratip"], j] = curve(0.25)
        P[ROW["nostril_in"], j] = curve(0.5) + (0.0, depth, 0.0)
        P[ROW["nostril_out"], j] = curve(0.75) + (0.0, 0.55 * depth, 0.0)


def lip_outline(x: float) -> tuple[float, float]:
    """Heights of the upper and lower vermilion borders above / below the lip line at x (cm).

    The upper border has a cupid's bow: two peaks about 0.55 cm off the midline with the philtral
    dip between them; both lips taper toward the corner (the red narrows to ~1.2 mm), the lower lip
    fuller than the upper, as in adult norms (upper red ~0.8-0.9 cm, lower ~1 cm at the midline)."""
    u = min(abs(x) / MOUTH_CORNER_X, 1.0)
    taper_u = (1 - u ** 2) ** 0.75
    taper_l = (1 - u ** 2) ** 0.4
    bow = 0.1 * math.exp(-((x - 0.55) / 0.32) ** 2) - 0.06 * math.exp(-(x / 0.2) ** 2)
    up = 0.18 + (0.68 + bow) * taper_u
    lo = 0.3 + 0.4 * taper_l
    return up, lo


def _lip_rows(Y: np.ndarray) -> None:
    """Shape the vermilion rows in the mouth's columns after lip_outline (the lips' red outline)."""
    for j in MOUTH_COLS:
        x = FACE_COL_X[j]
        ys = stomion_y(x)
        up, lo = lip_outline(x)
        Y[ROW["upper_lip_border"], j] = ys + up
        Y[ROW["upper_vermilion"], j] = ys + 0.06 + 0.45 * (up - 0.06)
        Y[ROW["lower_vermilion"], j] = ys - lo
    # the columns just outside the corner blend back to the rows' own heights
    for j, w in ((COL["mouth_corner"] + 1, 0.5), (COL["mouth_corner"] + 2, 0.2)):
        for name in ("upper_lip_border", "upper_vermilion"):
            Y[ROW[name], j] = w * Y[ROW[name], COL["mouth_corner"]] + (1 - w) * Y[ROW[name], j]


def build_lattice() -> tuple[np.ndarray, np.ndarray]:
    thetas = column_angles()
    Y = row_heights(thetas)
    _lip_rows(Y)
    P = np.zeros((N_ROWS, M_COLS, 3))
    for i in range(N_ROWS):
        for j in range(M_COLS):
            P[i, j] = skin_point(thetas[j], Y[i, j])
    build_eye(P)
    build_nose(P, thetas)
    build_mouth(P, thetas)
    P[:, 0, 0] = 0.0
    P[:, -1, 0] = 0.0
    return P, thetas


# --------------------------------------------------------------------------------------------
# Anatomy: landmarks, components, jaw, neck, muscles (all on the designed half)
# --------------------------------------------------------------------------------------------
def _nearest_row(P: np.ndarray, j: int, y: float) -> int:
    return int(np.argmin(np.abs(P[:, j, 1] - y)))


def landmarks(P: np.ndarray, thetas: np.ndarray) -> dict[str, tuple[int, int]]:
    j_gonion = int(np.argmin(np.abs(np.degrees(thetas) - 74.0)))   # the mandible's angle, in front of the ear
    return {
        "inner_brow": (ROW["brow"], 5),
        "mid_brow": (ROW["brow"], 9),
        "outer_brow": (ROW["brow"], 13),
        "glabella": (ROW["brow_low"], 0),
        "upper_lid_centre": (ROW["lid_margin_upper"], COL["pupil"]),
        "lower_lid_centre": (ROW["lid_margin_lower"], COL["pupil"]),
        "inner_eye_corner": (ROW["lid_margin_upper"], COL["inner_canthus"]),
        "outer_eye_corner": (ROW["lid_margin_upper"], COL["outer_canthus"]),
        "nasion": (ROW["lid_upper"], 0),
        "nose_tip": (ROW["nose_tip"], 0),
        "nostril_wing": (ROW["infratip"], COL["nose_wing"]),
        "subnasale": (ROW["subnasale"], 0),
        "upper_lip_centre": (ROW["upper_vermilion"], 0),
        "lower_lip_centre": (ROW["lower_vermilion"], 0),
        "mouth_corner": (ROW["lip_margin_upper"], COL["mouth_corner"]),
        "cheek": (ROW["malar"], 12),
        "nasolabial": (ROW["subnasale"], 8),
        "upper_lip_lateral": (ROW["upper_lip_border"], 5),
        "chin": (ROW["chin"], 0),
        "menton": (ROW["menton"], 0),
        "jaw_angle": (_nearest_row(P, j_gonion, -8.8), j_gonion),
    }


def _r(v) -> list[float]:
    return [round(float(a), 3) for a in v]


def components(P: np.ndarray) -> dict:
    lip = P[ROW["lip_margin_upper"], 0]
    return {
        "eye": {"kind": "eye", "radius": R_EYE, "iris_radius": 0.6, "pupil_radius": 0.25,
                "iris_color": [0.32, 0.42, 0.26], "place": {"translate": _r(EYE_C)}, "mirror": True},
        # upper incisors 1.5 cm behind the lip contact, 12 mm of crown, their edges 3 mm below the lip
        # line (behind the lower lip at rest; they show under the upper lip once the lips part, as
        # a person's do), rising 6 mm toward the last teeth (the incisal curve: out where the
        # lips' seal ends they stay above the lip line); the lower edges 4.5 mm below it (the rest
        # position's freeway space), so the lower lip covers them until the jaw drops far
        "upper_teeth": {"kind": "teeth", "attach": "skull", "count": 10, "arch_width": UPPER_ARCH_WIDTH,
                        "arch_depth": 1.3, "height": 1.2, "edge_rise": 0.6,
                        "place": {"translate": _r(lip + (0.0, 0.9, -1.5))}},
        "lower_teeth": {"kind": "teeth", "attach": "jaw", "count": 8, "arch_width": LOWER_ARCH[0],
                        "arch_depth": LOWER_ARCH[1], "height": 0.9,
                        "place": {"translate": _r(lip + (0.0, -1.35, -1.75))}},
    }


# A fixed hinge standing in for the condyles' rotation plus forward glide: just in front of the ear,
# a little below the joints themselves (about the instantaneous centre of an opening jaw).
JAW_PIVOT = (0.0, -3.2, 1.0)
NECK_PIVOT = (0.0, -9.5, -2.0)   # lower cervical spine, behind the throat


#: The open mouth's outline: its height at x is (1 - (x/corner)^2)^JAW_LENS of the midline's, between a
#: parabola's pointed ends (1) and an ellipse's (0.5); outside the corner the blend dies over 3 columns.
JAW_LENS = 0.75
JAW_CORNER_OUT = (1.0, 0.8, 0.6, 0.42, 0.27, 0.15, 0.06)   # col 8 turns with the corner's 3 mm ring, so no thin triangle flips


def jaw_corner(P: np.ndarray) -> dict:
    """The lips' meeting at the corner: the margins there turn with half the jaw's angle, so the corner
    stays a point. Toward the midline the upper lip soon takes almost none of the jaw's turn (it keeps
    off the upper incisors, which show under it) and the lower lip rises to the full turn, together
    opening a lens: height (1 - (x/corner)^2)^JAW_LENS of the midline's (the corner's own column gets 1)."""
    c = COL["mouth_corner"]
    x = P[ROW["lip_margin_upper"], :c, 0]
    t = np.clip(x / MOUTH_CORNER_X, 0.0, 1.0)
    closed = 1.0 - (1.0 - t ** 2) ** JAW_LENS   # 1 - height: the upper's and the lower's factors average it
    upper = closed ** 2   # rising later than the lower lip's: the upper incisors show beside the midline
    lower = np.clip(2.0 * closed - upper, 0.0, 1.0)
    # The fold's rows between the margins lie over the teeth (which turn rigidly with the skull or the
    # jaw, and sheared fold rows beside them flip under AU15+27): only the corner's ring blends.
    out = (1.0, *JAW_CORNER_OUT)

    def listed(f) -> list[float]:
        return [round(float(v), 3) for v in (*f, *out)]

    return {"rows": [ROW["lip_margin_upper"], ROW["lip_margin_lower"]],
            "col_factors": listed(lower), "upper_col_factors": listed(upper), "fold_col_factors": listed([0.0] * c),
            "fade_rows": 4, "weight": 0.5}


def jaw(P: np.ndarray, thetas: np.ndarray, lm: dict) -> dict:
    return {
        "pivot": list(JAW_PIVOT), "axis": [1.0, 0.0, 0.0],
        # lower lip from the lower half of the mouth fold, chin, under the chin; to the jaw angle
        # The block runs past the jaw angle and into the throat with long falloffs, so a wide-open
        # jaw (AU27) shears the cheek and compresses the skin under the chin instead of folding it.
        "block": {"rows": [ROW["mouth_back"], ROW["neck_0"]], "cols": [0, lm["jaw_angle"][1] + 5]},
        "falloff_rows": 1, "falloff_bottom_rows": 6, "falloff_cols": 9, "max_open_deg": 30.0,
        "lip_corner": jaw_corner(P),
    }


def _inward(p, depth: float) -> list[float]:
    """A point ``depth`` under the skin point p (toward the head's axis)."""
    p = np.asarray(p, float)
    d = np.array([p[0], 0.0, p[2] - ZC])
    return _r(p - depth * d / np.linalg.norm(d))


def muscles_of(P: np.ndarray) -> dict:
    def at(row: str, col: int) -> np.ndarray:
        return P[ROW[row], col]

    def block(r0: str, r1: str, c0: int, c1: int) -> dict:
        return {"rows": [ROW[r0], ROW[r1]], "cols": [c0, c1]}

    def fib(bone, skin) -> dict:
        return {"bone": _r(bone), "skin": _r(skin)}

    corner = at("lip_margin_upper", COL["mouth_corner"])
    mus = {}
    # AU1: the medial fibres of frontalis rise from the galea over the forehead to the inner brow.
    mus["frontalis_medial"] = {
        "fibres": [fib(_inward(at("hairline", k), 0.4), at("brow", k)) for k in (4, 7)],
        "max_stretch": 0.3, "radius": 2.2, "block": block("forehead_0", "lid_upper", 0, 10)}
    # AU2: the lateral fibres, over the outer third of the brow.
    mus["frontalis_lateral"] = {
        "fibres": [fib(_inward(at("hairline", k), 0.4), at("brow", k)) for k in (11, 14)],
        "max_stretch": 0.3, "radius": 2.2, "block": block("forehead_0", "lid_upper", 6, 17)}
    # AU4: corrugator from the medial superciliary arch pulls the brow in (and a little down);
    # depressor supercilii from the medial orbital rim pulls the inner brow down;
    # procerus from the nasal bones pulls the glabella down (midline, one muscle for both sides).
    mus["corrugator_supercilii"] = {
        "fibres": [fib(_inward(at("lid_sulcus", 3), 0.8), at("brow", 9))],
        "max_stretch": 0.2, "radius": 2.0, "block": block("forehead_2", "lid_sulcus", 0, 13)}
    mus["depressor_supercilii"] = {
        "fibres": [fib(_inward(at("lid_margin_upper", 4), 0.6), at("brow", 5))],
        "max_stretch": 0.2, "radius": 1.6, "block": block("forehead_2", "lid_upper", 0, 9)}
    mus["procerus"] = {
        "side": "midline",
        "fibres": [fib(_inward(at("socket_back", 0), 0.4), at("brow", 0))],
        "max_stretch": 0.2, "radius": 1.2, "block": block("forehead_3", "lid_upper", 0, 5)}
    # AU6: the orbital part of orbicularis oculi lifts the cheek and lower-lid skin toward the eye
    # (modelled as linear fibres whose bone end lies above and medial of the cheek skin).
    cheek = at("malar", 11)
    crow = at("lid_cheek", 15)
    mus["orbicularis_oculi_orbital"] = {
        "fibres": [fib(cheek + (-0.6, 2.3, 0.35), cheek), fib(crow + (-0.8, 1.4, 0.4), crow)],
        "max_stretch": 0.2, "radius": 1.9, "block": block("malar", "nose_tip", 6, 17)}
    # AU10: levator labii superioris from the infraorbital margin down to the upper lip; its
    # alaeque nasi slip from the frontal process of the maxilla to the nose wing.
    mus["levator_labii_superioris"] = {
        "fibres": [fib(_inward(at("malar", 6), 0.5), at("upper_lip_border", 3)),
                   fib(_inward(at("lid_cheek", 3), 0.5), at("subnasale", 4))],
        "max_stretch": 0.2, "radius": 1.9, "block": block("nose_low", "mouth_u2", 0, 10)}
    # AU12: zygomaticus major from the zygomatic bone (toward the ear) to the mouth corner.
    zyg = _inward(at("cheek", 15), 0.5)
    mus["zygomaticus_major"] = {
        "fibres": [fib(zyg, corner)],
        "max_stretch": 0.2, "radius": 2.1, "block": block("cheek", "mentolabial", 1, 16)}
    # AU15: depressor anguli oris from the mandible's lower border to the mouth corner.
    dao = _inward(at("chin", 10), 0.4)
    mus["depressor_anguli_oris"] = {
        "fibres": [fib(dao, corner)],
        "max_stretch": 0.2, "radius": 2.0, "block": block("upper_lip_border", "chin", 2, 14)}
    # ---- the rest of the FACS inventory ------------------------------------------------------
    # Eyelids (AU5, 7, 41-46, 63/64): the lids turn about the eyeball centre (plugins/eyelid.py),
    # so the lid slides over the globe instead of cutting into it. Row weights run from the block's
    # first row: the tarsal plate, the margin and the conjunctiva behind it turn rigidly (1.0), the
    # lid skin toward the brow / cheek and the socket behind the globe follow less.
    lid_cols = [COL["inner_canthus"], COL["outer_canthus"]]
    upper = block("brow_low", "socket_back", *lid_cols)            # rows 11..18
    lower = block("socket_back", "malar", *lid_cols)               # rows 18..24
    centre = EYE_C
    eye_fibre = [fib(centre, at("lid_margin_upper", COL["pupil"]))]   # documents the axis: eye centre -> lid
    eye_fibre_lo = [fib(centre, at("lid_margin_lower", COL["pupil"]))]
    lid_common = {"margin": "upper_lid_centre", "opposite": "lower_lid_centre", "gap": 0.03}
    # AU5 (c < 0: raises the upper lid by angle_deg); AU41 (c > 0: relaxation, the lid droops).
    mus["levator_palpebrae"] = {
        "kind": "eyelid", "fibres": eye_fibre, "max_stretch": 0.6, "radius": 1.3, "block": upper,
        "params": {"lid": "upper", **lid_common, "mode": "angle", "angle_deg": 20.0,
                   "row_weights": [0.0, 0.25, 0.6, 1.0, 1.0, 1.0, 0.85, 0.5]}}
    # AU6/AU7: the lower lid rises (a share of the opening; never past the upper lid); the lid-cheek
    # skin below follows in a long taper (a short one left a lit ledge, a pale patch under the eye).
    mus["orbicularis_oculi_palpebral_lower"] = {
        "kind": "eyelid", "fibres": eye_fibre_lo, "max_stretch": 0.0, "radius": 1.3, "block": lower,
        "params": {"lid": "lower", "margin": "lower_lid_centre", "opposite": "upper_lid_centre",
                   "gap": 0.03, "mode": "aperture", "fraction": 0.5,
                   "row_weights": [0.4, 0.8, 1.0, 1.0, 0.85, 0.65, 0.3]}}
    # AU7/42/43/45/46: the upper lid closes onto the lower lid's margin wherever that is now.
    mus["orbicularis_oculi_palpebral"] = {
        "kind": "eyelid", "fibres": eye_fibre, "max_stretch": 0.0, "radius": 1.3, "block": upper,
        "params": {"lid": "upper", **lid_common, "gap": 0.008, "mode": "aperture", "fraction": 1.0,
                   "row_weights": [0.08, 0.3, 0.62, 1.0, 1.0, 1.0, 0.85, 0.5]}}
    # AU9: levator labii superioris alaeque nasi, from the frontal process of the maxilla beside the
    # nasal root down to the nose wing and the upper lip beside it; nasalis bulges the side of the
    # nose (the paper's extension, c > 0) for the wrinkles over the dorsum.
    wing = at("infratip", COL["nose_wing"])
    mus["levator_labii_alaeque_nasi"] = {
        "fibres": [fib(_inward(at("lid_upper", 2), 0.5), wing),
                   fib(_inward(at("lid_margin_upper", 3), 0.5), at("upper_lip", 3))],
        "max_stretch": 0.2, "radius": 1.7, "block": block("lid_cheek", "upper_lip_border", 0, 8)}
    mus["nasalis"] = {
        "fibres": [fib(_inward(at("malar", k), 0.5), at("malar", k)) for k in (1, 3)],
        "max_stretch": 0.8, "radius": 1.0, "block": block("lid_margin_lower", "nose_low", 0, 5)}
    # AU11: zygomaticus minor, from the zygomatic bone under the orbit to the upper lip above the
    # corner: lifts the lateral upper lip, deepens the nasolabial furrow.
    mus["zygomaticus_minor"] = {
        "fibres": [fib(_inward(at("malar", 11), 0.5), at("upper_lip_border", 5))],
        "max_stretch": 0.2, "radius": 1.6, "block": block("cheek", "upper_vermilion", 1, 12)}
    # AU13: levator anguli oris (caninus), from the canine fossa almost straight down to the corner.
    mus["levator_anguli_oris"] = {
        "fibres": [fib(_inward(at("nose_tip", 7), 0.6), corner)],
        "max_stretch": 0.2, "radius": 1.6, "block": block("nose_low", "mentolabial", 2, 12)}
    # AU14: buccinator, from the alveolar processes at the molars forward to the modiolus: pulls
    # the corner back into the cheek (the dimple).
    mus["buccinator"] = {
        "fibres": [fib(corner + (0.55, 0.1, -2.0), corner)],
        "max_stretch": 0.2, "radius": 1.3, "block": block("upper_lip", "mentolabial", 3, 14)}
    # AU16: depressor labii inferioris, from the oblique line of the mandible up to the lower lip.
    mus["depressor_labii_inferioris"] = {
        "fibres": [fib(_inward(at("chin_low", 3), 0.5), at("lower_vermilion", 1))],
        "max_stretch": 0.2, "radius": 2.0, "block": block("mouth_l1", "chin", 0, 8)}
    # AU17: mentalis. Its fibres run from the incisive fossa down into the chin's skin; contracted,
    # the chin's soft tissue rises and pushes the lower lip up. Modelled with the paper's bulging
    # (c > 0 extends from a bone point below the chin): the chin boss swells up and out and the
    # lips are pushed up; the second fibre ends at the lip contact, so both margins rise together
    # (the upper one a little more) and the lips never pass through each other, even with AU24.
    mus["mentalis"] = {
        "fibres": [fib(_inward(at("menton", 1), 0.6), at("chin", 1)),
                   fib(_inward(at("chin", 0), 0.6), at("lip_margin_upper", 0))],
        "max_stretch": 0.6, "radius": 1.6, "block": block("upper_lip", "menton", 0, 6)}
    # AU20: risorius, from the fascia over the masseter, horizontally to the corner; platysma from
    # the neck to the corner and the lower lip (down and out).
    mus["risorius"] = {
        "fibres": [fib(corner + (3.2, 0.05, -1.4), corner)],
        "max_stretch": 0.2, "radius": 2.0, "block": block("upper_lip", "chin", 1, 16)}
    mus["platysma"] = {
        "fibres": [fib(_inward(at("submental_1", 8), 0.4), corner)],
        "max_stretch": 0.2, "radius": 2.0, "block": block("upper_vermilion", "menton", 1, 16)}
    # AU18/22/23/24/28: orbicularis oris as Waters' elliptical sphincter (plugins/sphincter.py),
    # centred on the lip contact at the midline. The main ring tightens toward the lip line and
    # narrows the mouth (c < 0; c > 0 relaxes it: lips part, AU25); the marginal part on the red of
    # the lips rolls them in and back (c < 0, AU28) or everts and pushes them out (c > 0, AU22);
    # the incisivii draw the corners toward the midline and push the lips forward (AU18 pucker).
    stomion = (0.0, Y_STOMION, float(at("lip_margin_upper", 0)[2]))
    ring_fibre = [fib((0.0, Y_STOMION, stomion[2] - 0.8), stomion)]
    lips = block("subnasale", "mentolabial", 0, 13)
    mus["orbicularis_oris"] = {
        "kind": "sphincter", "side": "midline", "fibres": ring_fibre, "max_stretch": 0.6, "radius": 3.3,
        "block": lips, "params": {"semi_axes": [3.8, 1.9, 2.5], "gain": [0.28, 0.55, 0.0], "push": [0.0, 0.0, -0.05]}}
    mus["orbicularis_oris_marginalis"] = {
        "kind": "sphincter", "side": "midline", "fibres": ring_fibre, "max_stretch": 1.0, "radius": 3.0,
        "block": lips, "params": {"semi_axes": [4.0, 2.0, 0.9], "gain": [0.08, 0.86, 0.0], "push": [0.0, 0.0, -0.8]}}
    mus["incisivii"] = {
        "kind": "sphincter", "side": "midline", "fibres": ring_fibre, "max_stretch": 0.2, "radius": 3.3,
        "block": lips, "params": {"semi_axes": [3.8, 2.0, 2.5], "gain": [0.75, 0.15, 0.0], "push": [0.0, 0.0, 1.0]}}
    for v in mus.values():
        v.setdefault("side", "bilateral")
    return mus


# --------------------------------------------------------------------------------------------
# Output
# --------------------------------------------------------------------------------------------
def _leafy(v) -> bool:
    """Written on one line (flow style): a scalar, a list of scalars or of such lists, a dict of those."""
    if isinstance(v, dict):
        return all(not isinstance(a, dict) and _leafy(a) for a in v.values())
    if isinstance(v, (list, tuple)):
        return all(not isinstance(a, (list, tuple)) or all(not isinstance(b, (list, tuple, dict)) for b in a) for a in v) \
            and not any(isinstance(a, dict) for a in v)
    return True


def _node(v):
    """Plain data -> ruamel.yaml nodes: leafy dicts and short lists in flow style, the rest as blocks."""
    if isinstance(v, dict):
        out = CommentedMap((k, _node(a)) for k, a in v.items())
        if _leafy(v):
            out.fa.set_flow_style()
        return out
    if isinstance(v, (list, tuple)):
        out = CommentedSeq(_node(a) for a in v)
        if _leafy(v):
            out.fa.set_flow_style()
        return out
    if isinstance(v, (float, np.floating)):
        return round(float(v), 3)
    if isinstance(v, np.integer):
        return int(v)
    return v


HEADER = """GENERATED by au_library/faces/design_default.py -- do not edit by hand:
change the design script and rerun `python au_library/faces/design_default.py`.
The default head: a layered regular lattice (Zhan et al. 1998, s1.1), designed half x >= 0,
{n} layers (rows) from the crown down x {m} points (cols), front midline col 0, back midline col {last}.
Row and column roles: see README.md beside this file."""


def face_document() -> CommentedMap:
    """The face file as ruamel.yaml's commented tree (data, flow styles and comments)."""
    P, thetas = build_lattice()
    lm = landmarks(P, thetas)
    n, m, _ = P.shape
    rows = CommentedSeq()
    for i in range(n):
        row = CommentedSeq(CommentedSeq(_r(P[i, j])) for j in range(m))
        for pt in row:
            pt.fa.set_flow_style()
        row.fa.set_flow_style()
        rows.append(row)
        rows.yaml_set_comment_before_after_key(i, before=f"{i} {ROWS[i][0]}", indent=4)
    lattice = CommentedMap([("crown", _node(list(CROWN))), ("creases", _node([ROW["lid_margin_upper"]])), ("rows", rows)])
    lattice.yaml_add_eol_comment("the upper-lid margin (its normals stay sharp)", "creases")
    muscles = CommentedMap()
    for name, mu in muscles_of(P).items():
        entry = {"kind": mu["kind"]} if mu.get("kind", "linear") != "linear" else {}
        entry.update(side=mu["side"], fibres=mu["fibres"], max_stretch=mu["max_stretch"], radius=mu["radius"],
                     block=mu["block"])
        if mu.get("params"):
            entry["params"] = mu["params"]
        node = _node(entry)
        b = mu["block"]
        node.yaml_add_eol_comment(f"rows {ROWS[b['rows'][0]][0]}..{ROWS[b['rows'][1]][0]}", "block")
        muscles[name] = node
    lips = [{"rows": [ROW["upper_lip_border"], ROW["lower_vermilion"]], "cols": [0, COL["mouth_corner"]]}]
    doc = CommentedMap([
        ("schema_version", 1),
        ("face", "default"),
        ("description", "Default adult head, about 23 cm crown to chin, with eye sockets, nostrils and mouth "
                        "modelled as folds of the lattice sheet; eyes and teeth as components."),
        ("unit", "cm"),
        ("lattice", lattice),
        ("landmarks", _node({k: {"row": r, "col": c} for k, (r, c) in lm.items()})),
        ("components", _node(components(P))),
        ("skin_materials", _node({"lips": lips})),
        ("jaw", _node(jaw(P, thetas, lm))),
        ("neck", _node({"pivot": list(NECK_PIVOT)})),
        ("muscles", muscles),
    ])
    doc["landmarks"].fa.set_block_style()
    doc["components"].fa.set_block_style()
    doc["skin_materials"].fa.set_block_style()
    doc["neck"].fa.set_block_style()
    doc.yaml_add_eol_comment("the red of the lips: upper border to lower vermilion, out to the mouth corner", "skin_materials")
    doc.yaml_set_start_comment(HEADER.format(n=n, m=m, last=m - 1))
    return doc


def face_yaml() -> str:
    """The face file's text (ruamel.yaml's emitter; rows on one line each)."""
    yaml = YAML()
    yaml.width = 1 << 16
    yaml.indent(mapping=2, sequence=4, offset=2)
    buf = io.StringIO()
    yaml.dump(face_document(), buf)
    # Colour and wrinkle maps: a separate module, written as its own text (comments and layout kept).
    return buf.getvalue() + "\n".join(default_appearance.appearance_lines(ROW, COL)) + "\n"


def main() -> None:
    out = HERE / "default.yaml"
    out.write_text(face_yaml(), encoding="utf-8")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
