"""The default face's appearance section (colour layers and wrinkle regions), for design_default.py.

Kept apart from the geometry so the two can change independently. Coordinates are (u, v) =
(design column, design row) of the default lattice, written from the design script's row and column
names (``ROW``, ``COL``), so they follow when rows are added or renamed. See docs/appearance.md.
"""

from __future__ import annotations


def appearance_lines(ROW: dict[str, int], COL: dict[str, int]) -> list[str]:
    """YAML lines of the face file's ``appearance:`` section."""

    def v(name: str, d: float = 0.0) -> float:
        return round(ROW[name] + d, 3)

    def pts(*p) -> str:
        return "[" + ", ".join(f"[{round(a, 3)}, {b}]" for a, b in p) + "]"

    mc = COL["mouth_corner"]        # 7
    oc = COL["outer_canthus"]       # 13
    ic = COL["inner_canthus"]       # 5
    pupil = COL["pupil"]            # 9
    wing = COL["nose_wing"]         # 4
    return [
        "appearance:   # colour and wrinkle maps over (u, v) = (design col, design row); docs/appearance.md",
        "  base_color: [0.86, 0.66, 0.56]",
        "  layers:",
        "    # subtle regional tints first, then the features",
        "    cheeks:",
        f"      shape: {{kind: blob, center: [{pupil + 2}, {v('malar', 0.5)}], sigma: [2.6, 1.6]}}",
        "      color: [0.89, 0.57, 0.52]",
        "      opacity: 0.35",
        "    nose:",
        f"      shape: {{kind: blob, center: [0, {v('nose_tip')}], sigma: [1.8, 1.1]}}",
        "      color: [0.88, 0.58, 0.52]",
        "      opacity: 0.3",
        "    lids:   # faintly pink-brown, never dark (dark lids read as a squint)",
        f"      shape: {{kind: blob, center: [{pupil}, {v('lid_upper')}], sigma: [2.8, 1.0]}}",
        "      color: [0.82, 0.60, 0.56]",
        "      opacity: 0.3",
        "    lips:   # the vermilion: cupid's bow on the upper border, corners that taper",
        "      shape:",
        "        kind: outline",
        "        points: " + pts(
            (0, v("upper_lip_border", 0.4)), (0.7, v("upper_lip_border", 0.15)), (1.3, v("upper_lip_border", -0.05)),
            (2.3, v("upper_lip_border", 0.2)), (4.3, v("upper_lip_border", 0.75)), (6.0, v("upper_vermilion", 0.7)),
            (mc + 0.15, v("mouth_u1")), (mc + 0.3, v("mouth_back")), (mc + 0.15, v("mouth_l1")),
            (6.0, v("lip_margin_lower", 0.6)), (4.0, v("lower_vermilion", 0.55)), (2.0, v("lower_lip_border", -0.05)),
            (0, v("lower_lip_border", 0.05)),
        ),
        "        softness: 0.35",
        "      color: [0.74, 0.41, 0.40]",
        "      opacity: 0.95",
        f"      fade: [[0, 1.0], [{mc - 2.0}, 1.0], [{mc + 0.3}, 0.45]]",
        "    eyebrows:   # a hair band along the brow ridge: sparse head, dense body, thin fading tail",
        "      shape:",
        "        kind: band",
        "        points: " + pts(
            (ic - 0.8, v("brow", 0.25)), (ic + 1.5, v("brow", -0.15)), (pupil + 1.0, v("brow_top", 0.55)),
            (oc - 0.5, v("brow_top", 0.6)), (oc + 2.0, v("brow", 0.45)),
        ),
        "        width: [1.0, 1.1, 1.0, 0.8, 0.35]",
        "        density: [0.45, 0.85, 0.9, 0.75, 0.3]",
        "        softness: 0.3",
        "      color: [0.22, 0.15, 0.11]",
        "      opacity: 0.9",
        "  wrinkles:",
        "    forehead_lines_medial:   # AU1: horizontal lines over the middle of the forehead",
        f"      pattern: {{kind: lines, origin: [0, {v('forehead_2', 0.3)}], spacing: 0.7, width: 0.09, bend: -0.006}}",
        "      area:",
        "        kind: outline",
        "        points: " + pts((0, v("forehead_0", 0.8)), (5.0, v("forehead_0", 0.9)), (7.5, v("forehead_2", 0.2)),
                                (5.5, v("brow_top", -0.3)), (0, v("brow_top", -0.4))),
        "        softness: 1.2",
        "      depth: 0.05",
        "      darken: 0.3",
        "    forehead_lines_lateral:   # AU2: the same lines over the outer forehead",
        f"      pattern: {{kind: lines, origin: [0, {v('forehead_2', 0.3)}], spacing: 0.7, width: 0.09, bend: -0.006}}",
        f"      area: {{kind: blob, center: [{pupil + 1}, {v('forehead_2', 0.1)}], sigma: [2.4, 0.9]}}",
        "      depth: 0.05",
        "      darken: 0.3",
        "    glabella_furrows:   # AU4: vertical furrows between the brows",
        f"      pattern: {{kind: lines, origin: [0.9, {v('brow')}], angle_deg: 84, spacing: 1.0, width: 0.12, count: 1}}",
        f"      area: {{kind: blob, center: [0.9, {v('brow', 0.3)}], sigma: [0.9, 1.3]}}",
        "      depth: 0.09",
        "      darken: 0.4",
        "    brow_bulge:   # AU4: skin bunched above the inner brow",
        f"      pattern: {{kind: bulge, center: [{ic - 1.5}, {v('brow_top', -0.2)}], sigma: [1.6, 0.7], angle_deg: -15}}",
        "      depth: 0.12",
        "    nose_bridge_lines:   # AU9: horizontal wrinkles across the root of the nose",
        f"      pattern: {{kind: lines, origin: [0, {v('socket_back')}], angle_deg: 8, spacing: 1.5, width: 0.2, count: 3, bend: 0.03}}",
        "      area:",
        "        kind: outline",
        "        points: " + pts((0, v("lid_margin_upper")), (wing - 1.0, v("lid_margin_upper", 0.5)),
                                (wing - 0.6, v("lid_margin_lower", 0.5)), (0, v("lid_margin_lower", 0.8))),
        "        softness: 1.0",
        "      depth: 0.035",
        "      darken: 0.25",
        "    nose_side_lines:   # AU9: oblique wrinkles down the side of the nose",
        f"      pattern: {{kind: lines, origin: [{wing}, {v('lid_lower')}], angle_deg: 62, spacing: 0.85, width: 0.12, count: 3, bend: 0.04}}",
        f"      area: {{kind: blob, center: [{wing - 0.5}, {v('lid_cheek', 0.5)}], sigma: [0.9, 1.4]}}",
        "      depth: 0.05",
        "      darken: 0.3",
        "    crows_feet:   # AU6: a few uneven, branching lines from the outer eye corner, strongest near it",
        "      pattern:",
        "        kind: strokes",
        "        strokes:",
        *_crows_feet(oc, v("socket_back")),
        "      depth: 0.03",
        "      darken: 0.32",
        "    lower_lid_bulge:   # AU6: the bulge under the lower lid, with the furrow below it",
        "      pattern:",
        "        kind: fold",
        "        points: " + pts((ic + 1.0, v("lid_cheek", 0.2)), (pupil, v("lid_cheek", 0.5)), (oc - 0.5, v("lid_cheek", 0.1))),
        "        width: 0.22",
        "        strength: [0.4, 1.0, 0.5]",
        "        bulge: 0.3",   # a low roll: a high one lights as a pale, faceted patch under the eye
        "        bulge_side: left",
        "        bulge_width: 0.7",
        "      depth: 0.06",
        "      darken: 0.2",
        "    nasolabial_fold:   # AU11, AU12, AU13: from beside the nose wing down and out, ~9 mm lateral of the mouth corner",
        "      pattern:",
        "        kind: fold",
        # set in cm on the rest face: (1.9, -4.2) (2.4, -5.2) (3.0, -6.3) (3.2, -6.75) (3.35, -7.2) (3.45, -7.9)
        "        points: " + pts((wing + 1.4, v("nostril_in", 0.2)), (wing + 2.75, v("subnasale", 0.4)),
                                (wing + 4.8, v("upper_lip_border", -0.1)), (mc + 2.55, v("lip_margin_upper", 0.1)),
                                (mc + 3.2, v("mouth_back", 0.15)), (mc + 3.9, v("lip_margin_lower", 0.9))),
        "        width: [0.35, 0.5, 0.6, 0.6, 0.55, 0.35]",
        "        strength: [0.6, 1.0, 1.0, 0.9, 0.6, 0.15]",
        "        bulge: 0.3",   # the cheek's roll over the fold; broad slopes show the lattice's triangles
        "        bulge_side: left",
        "        bulge_width: 0.8",
        "      depth: 0.22",
        "      darken: 0.4",
        "    chin_dimpling:   # AU17: the chin boss's uneven 'peach-pit' dimpling: a few broad, shallow dimples",
        "      pattern:",
        "        kind: strokes",
        "        strokes:",
        *_chin_dimples(v("chin")),
        "      area:",
        "        kind: outline",
        "        points: " + pts((0, v("mentolabial", 0.4)), (2.4, v("mentolabial", 0.6)), (3.4, v("chin", 0.6)),
                                (2.6, v("chin_low", 0.7)), (0, v("chin_low", 0.9))),
        "        softness: 0.8",
        "      depth: 0.04",
        "      darken: 0.12",
        "    mentolabial_furrow:   # AU17: the furrow under the lower lip deepens",
        "      pattern:",
        "        kind: fold",
        "        points: " + pts((0, v("mentolabial", -0.1)), (2.5, v("mentolabial", -0.2)), (4.0, v("lower_lip_border", 0.3))),
        "        width: 0.25",
        "        strength: [1.0, 0.8, 0.2]",
        "      depth: 0.1",
        "      darken: 0.35",
        "    dimple:   # AU14: the dimple beside the tightened mouth corner",
        # rows are ~0.15 cm apart beside the mouth (0.5+ cm above and below it): sigma 1.6 rows is ~2.5 mm,
        # a pit ~1 cm tall, not a crease from the nose to the jaw
        f"      pattern: {{kind: dimple, center: [{mc + 2.0}, {v('mouth_back')}], sigma: [0.65, 1.6]}}",
        "      depth: 0.3",
        "      darken: 0.6",
    ]


#: Crow's feet drawn in cm from the outer canthus: (x lateral, y down) points and a strength per point
#: (0 tapers a tip). Three main lines (level, rising, falling), a low one curving toward the cheek,
#: two short branches; none starts at the canthus itself (the skin there folds into the lids).
CROWS_FEET_CM = [
    ([(0.35, 0.0), (0.8, -0.06), (1.3, -0.14), (1.8, -0.1)], [1.0, 0.8, 0.4, 0.0]),
    ([(0.4, -0.14), (0.8, -0.36), (1.2, -0.62), (1.5, -0.85)], [0.8, 0.6, 0.3, 0.0]),
    ([(0.4, 0.14), (0.85, 0.33), (1.25, 0.62), (1.55, 0.92)], [0.9, 0.7, 0.35, 0.0]),
    ([(0.5, 0.34), (0.8, 0.7), (1.05, 1.1)], [0.55, 0.35, 0.0]),
    ([(0.95, -0.08), (1.3, 0.12), (1.6, 0.24)], [0.5, 0.3, 0.0]),
    ([(0.85, -0.4), (1.2, -0.4), (1.5, -0.47)], [0.4, 0.25, 0.0]),
]
#: the default lattice near the outer canthus: cm lateral at columns 13..16 on the eye line, and cm
#: per row there (rows 14..22 of the eye band are ~0.2 cm apart outside the eye's columns)
_CANTHUS_COL_CM = [(0.0, 0.0), (0.41, 1.0), (1.32, 2.0), (2.46, 3.0)]
_ROW_CM = 0.2
CROWS_FEET_HALF_WIDTH_CM = 0.045


def _crows_feet(oc: int, v0: float) -> list[str]:
    """YAML lines of the crow's feet strokes, converted from cm to (u, v) round the canthus
    (column ``oc``, row ``v0``); each point's groove half-width is set so it is the same in cm
    whatever the stroke's direction (a cell is ~0.9 cm wide but 0.2 cm tall here)."""
    import numpy as np

    xs, cs = zip(*_CANTHUS_COL_CM)

    def uv(x, y):
        return (oc + float(np.interp(x, xs, cs)), v0 + y / _ROW_CM)

    out = []
    for pts, strength in CROWS_FEET_CM:
        P = [uv(x, y) for x, y in pts]
        widths = []
        for k in range(len(pts)):
            a, b = (k - 1, k) if k else (0, 1)
            (x0, y0), (x1, y1) = pts[a], pts[b]
            su = (float(np.interp(max(x0, x1), xs, cs)) - float(np.interp(min(x0, x1), xs, cs))) / max(abs(x1 - x0), 1e-6)
            M = np.array([su, 1.0 / _ROW_CM])  # cells per cm along u and v
            t = np.array([x1 - x0, y1 - y0]) / np.hypot(x1 - x0, y1 - y0)
            d = M * t  # the stroke's direction in (u, v)
            n_uv = np.array([-d[1], d[0]]) / np.linalg.norm(d)
            # a point 1 cm off the stroke (across it, in cm) lies this many cells off it in (u, v)
            cells_per_cm = abs(float((M * np.array([-t[1], t[0]])) @ n_uv))
            widths.append(round(CROWS_FEET_HALF_WIDTH_CM * cells_per_cm, 3))
        coords = ", ".join(f"[{round(a, 3)}, {round(b, 3)}]" for a, b in P)
        out += [f"          - points: [{coords}]", f"            width: {widths}", f"            strength: {strength}"]
    return out


#: AU17's chin dimples: (u0, dv0, u1, dv1, half-width, strength) of short strokes round the chin row
#: (dv in rows from it). Cells are ~0.37 cm wide and ~1 cm tall on the chin, so a half-width of 0.12
#: rows is ~1.2 mm (a dimple ~5 mm tall) and a stroke 0.6 cells long ~2.2 mm: dimples ~4-5 mm across, uneven in size, spacing
#: and tilt, as the mentalis puckers the skin over the chin boss (not a regular grid, which reads as
#: stubble or a quilt).
CHIN_DIMPLES = [
    (0.0, -0.1, 0.0, 0.1, 0.5, 0.6),      # on the midline: across u, so one dimple, not two
    (0.75, -0.3, 1.35, -0.22, 0.12, 0.8),
    (1.7, 0.1, 2.2, 0.3, 0.13, 0.6),
    (0.35, 0.45, 0.95, 0.55, 0.14, 1.0),
    (1.4, 0.85, 1.85, 1.05, 0.12, 0.6),
    (0.3, 1.15, 0.8, 1.25, 0.12, 0.6),
]


def _chin_dimples(v_chin: float) -> list[str]:
    out = []
    for u0, d0, u1, d1, w, k in CHIN_DIMPLES:
        out += [f"          - {{points: [[{u0}, {round(v_chin + d0, 3)}], [{u1}, {round(v_chin + d1, 3)}]], width: {w}, strength: {k}}}"]
    return out
