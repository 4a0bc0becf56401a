"""The shipped FACS inventory on the default face: every AU at intensity E does what the FACS manual
describes, in the head's axes (y up, z forward, x toward the face's left), by at least a stated share
of the head's height; no pose makes the skin cross itself or enter an eyeball; bilateral AUs keep the
face mirror-symmetric and unilateral ones (L/R) move only their side.

Magnitudes are fractions of the head height H (crown to menton, about 23 cm): 0.01 H is about 2.3 mm.
"""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.intersect import eye_clearance, self_intersections

UPPER_FACE = [1, 2, 4, 5, 6, 7, 41, 42, 43, 44, 45, 46]
LOWER_FACE = [9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 20, 22, 23, 24, 25, 26, 27, 28]
HEAD_EYES = [51, 52, 53, 54, 55, 56, 57, 58, 61, 62, 63, 64]
INVENTORY = UPPER_FACE + LOWER_FACE + HEAD_EYES
EMOTIONS = ["happiness", "sadness", "surprise", "fear", "anger", "disgust", "contempt"]


# ``lib`` and ``rig`` (the shipped library, the default face's rig) come from conftest.py.


@pytest.fixture(scope="module")
def H(rig):
    rest = rig.rest[: rig.mesh.n_skin]
    return float(rest[:, 1].max() - rig.landmark(rig.rest, "menton")[1])


_poses: dict = {}


def pose(rig, aus):
    key = aus if isinstance(aus, str) else tuple(sorted((str(k), v) for k, v in aus.items()))
    if key not in _poses:
        _poses[key] = rig.pose(aus).vertices
    return _poses[key]


def lm(rig, aus, name):
    return rig.landmark(pose(rig, aus), name).astype(np.float64)


def move(rig, aus, name):
    """Motion of a landmark from rest at ``aus``, cm."""
    return lm(rig, aus, name) - rig.landmark(rig.rest, name).astype(np.float64)


def lid_gap(rig, aus, side="L"):
    return float(np.linalg.norm(lm(rig, aus, f"upper_lid_centre.{side}") - lm(rig, aus, f"lower_lid_centre.{side}")))


def lip_margin_gap(rig, aus):
    """Vertical opening between the lip margins at the midline (the crease rows of the mouth fold), cm."""
    sk = rig.mesh.skin
    v = pose(rig, aus) if aus else rig.rest
    up, lo = rig.face.landmarks["upper_lip_centre"], rig.face.landmarks["lower_lip_centre"]
    # the margins are the rows next to the fold: one below the upper vermilion, one above the lower
    return float(v[sk.index(up.row + 1, 0), 1] - v[sk.index(lo.row - 1, 0), 1])


def red_height(rig, aus):
    """Height of the lips' red parts at the midline (upper to lower lip centre), cm."""
    v = pose(rig, aus) if aus else rig.rest
    return float(rig.landmark(v, "upper_lip_centre")[1] - rig.landmark(v, "lower_lip_centre")[1])


def mouth_width(rig, aus):
    v = pose(rig, aus) if aus else rig.rest
    return float(rig.landmark(v, "mouth_corner.L")[0] - rig.landmark(v, "mouth_corner.R")[0])


# -- the inventory is complete ----------------------------------------------------------------------
def test_the_inventory_is_complete(lib, rig):
    assert set(INVENTORY) <= set(rig.action_units)
    assert not rig.unavailable
    for n in INVENTORY:
        au = rig.action_units[n]
        assert au.name and au.description, f"AU{n} needs its FACS name and a description"
    for name in EMOTIONS + ["duchenne_smile", "social_smile", "pain", "blink", "yawn"]:
        assert name in lib.expressions
    for e in EMOTIONS:
        assert f"{e}_event" in lib.timelines


@pytest.mark.parametrize("n", INVENTORY)
def test_every_modelled_au_moves_something_at_E_and_trace_is_small(rig, n):
    e = np.abs(pose(rig, f"AU{n}E") - rig.rest).max()
    a = np.abs(pose(rig, f"AU{n}A") - rig.rest).max()
    assert e > 0.1 and a < 0.45 * e


# -- upper face -------------------------------------------------------------------------------------
def test_au1_raises_inner_brow_more_than_outer(rig, H):
    inner, outer = move(rig, "AU1", "inner_brow.L")[1], move(rig, "AU1", "outer_brow.L")[1]
    assert inner > 0.015 * H and inner > outer + 0.01 * H


def test_au2_raises_outer_brow_more_than_inner(rig, H):
    inner, outer = move(rig, "AU2", "inner_brow.L")[1], move(rig, "AU2", "outer_brow.L")[1]
    assert outer > 0.015 * H and outer > inner + 0.01 * H


def test_au4_lowers_and_draws_brows_together(rig, H):
    d = move(rig, "AU4", "inner_brow.L")
    assert d[1] < -0.01 * H and d[0] < -0.008 * H
    assert move(rig, "AU4", "mid_brow.L")[0] < -0.01 * H
    gap0 = rig.landmark(rig.rest, "inner_brow.L")[0] - rig.landmark(rig.rest, "inner_brow.R")[0]
    gap = lm(rig, "AU4", "inner_brow.L")[0] - lm(rig, "AU4", "inner_brow.R")[0]
    assert gap < gap0 - 0.015 * H


def test_au5_raises_the_upper_lid(rig, H):
    assert move(rig, "AU5", "upper_lid_centre.L")[1] > 0.006 * H
    assert lid_gap(rig, "AU5") > lid_gap(rig, {}) + 0.006 * H


@pytest.mark.parametrize("aus", ["AU43", "AU45", "L46"])
def test_closing_brings_the_upper_lid_onto_the_lower(rig, aus):
    side = "L"
    assert lid_gap(rig, aus, side) < 0.1  # cm: under 1 mm
    assert move(rig, aus, f"upper_lid_centre.{side}")[1] < -0.6


def test_lid_aus_close_the_eye_by_increasing_amounts(rig):
    g = [lid_gap(rig, {})] + [lid_gap(rig, a) for a in ("AU41", "AU7", "AU44", "AU42", "AU43")]
    assert g[0] > g[1] and g[0] > g[2] > g[3] > g[4] > g[5]


def test_au6_raises_the_cheek_and_narrows_the_eye_from_below(rig, H):
    assert move(rig, "AU6", "cheek.L")[1] > 0.012 * H
    assert move(rig, "AU6", "lower_lid_centre.L")[1] > 0.004 * H
    assert abs(move(rig, "AU6", "upper_lid_centre.L")[1]) < 0.001 * H


def test_au7_raises_the_lower_lid(rig, H):
    assert move(rig, "AU7", "lower_lid_centre.L")[1] > 0.01 * H
    assert lid_gap(rig, "AU7") < 0.7 * lid_gap(rig, {})


def test_au63_au64_lids_follow_the_eyes(rig):
    assert move(rig, "AU63", "upper_lid_centre.L")[1] > 0.05
    assert move(rig, "AU64", "upper_lid_centre.L")[1] < -0.1


# -- lower face -------------------------------------------------------------------------------------
def test_au9_raises_the_nostril_wing(rig, H):
    assert move(rig, "AU9", "nostril_wing.L")[1] > 0.015 * H


def test_au10_raises_upper_lip_centre_more_than_corners(rig, H):
    centre, corner = move(rig, "AU10", "upper_lip_centre")[1], move(rig, "AU10", "mouth_corner.L")[1]
    assert centre > 0.015 * H and centre > corner + 0.01 * H


def test_au11_lifts_the_lateral_upper_lip(rig, H):
    d = move(rig, "AU11", "upper_lip_lateral.L")
    assert d[1] > 0.015 * H and d[0] > 0
    assert abs(move(rig, "AU11", "mouth_corner.L")[1]) < 0.5 * d[1]


def test_au12_moves_mouth_corner_up_and_out(rig, H):
    d = move(rig, "AU12", "mouth_corner.L")
    assert d[1] > 0.02 * H and d[0] > 0.01 * H


def test_au13_pulls_the_corner_up_more_steeply_than_au12(rig, H):
    d13, d12 = move(rig, "AU13", "mouth_corner.L"), move(rig, "AU12", "mouth_corner.L")
    assert d13[1] > 0.015 * H and abs(d13[0]) / d13[1] < d12[0] / d12[1]


def test_au14_pulls_the_corner_back(rig, H):
    d = move(rig, "AU14", "mouth_corner.L")
    assert d[2] < -0.015 * H and abs(d[1]) < 0.003 * H


def test_au15_moves_mouth_corner_down(rig, H):
    assert move(rig, "AU15", "mouth_corner.L")[1] < -0.015 * H


def test_au16_lowers_the_lower_lip_and_parts_the_lips(rig, H):
    assert move(rig, "AU16", "lower_lip_centre")[1] < -0.02 * H
    assert lip_margin_gap(rig, "AU16") > lip_margin_gap(rig, None) + 0.01 * H


def test_au17_raises_the_lower_lip_and_the_chin_boss(rig, H):
    assert move(rig, "AU17", "lower_lip_centre")[1] > 0.01 * H
    d = move(rig, "AU17", "chin")
    assert d[1] > 0.01 * H and d[2] > 0  # up, and bulging forward
    assert lip_margin_gap(rig, "AU17") > 0  # the lips still do not pass through each other


def test_au18_puckers(rig, H):
    assert mouth_width(rig, "AU18") < mouth_width(rig, None) - 0.03 * H
    assert move(rig, "AU18", "upper_lip_centre")[2] > 0.02 * H
    assert move(rig, "AU18", "lower_lip_centre")[2] > 0.02 * H


def test_au20_stretches_the_corners_sideways(rig, H):
    d = move(rig, "AU20", "mouth_corner.L")
    assert d[0] > 0.02 * H and abs(d[1]) < 0.3 * d[0]


def test_au22_funnels_the_lips_forward_and_open(rig, H):
    for lip in ("upper_lip_centre", "lower_lip_centre"):
        assert move(rig, "AU22", lip)[2] > 0.025 * H
    assert red_height(rig, "AU22") > red_height(rig, None) + 0.005 * H
    assert mouth_width(rig, "AU22") < mouth_width(rig, None)


def test_au23_narrows_and_au24_presses_the_lips(rig, H):
    h0 = red_height(rig, None)
    assert red_height(rig, "AU23") < 0.7 * h0
    assert mouth_width(rig, "AU23") < mouth_width(rig, None) - 0.005 * H
    assert red_height(rig, "AU24") < red_height(rig, "AU23") and red_height(rig, "AU24") < 0.45 * h0
    # pressed, not apart: the margins stay in contact (closer than at rest), never crossing
    assert 0 < lip_margin_gap(rig, "AU24") <= lip_margin_gap(rig, None)
    assert move(rig, "AU24", "upper_lip_centre")[2] < 0


def test_au25_parts_the_lips_without_the_jaw(rig, H):
    assert lip_margin_gap(rig, "AU25") > lip_margin_gap(rig, None) + 0.015 * H
    assert rig.pose("AU25").rotations["jaw"] == 0.0


def test_au26_au27_lower_the_chin_by_increasing_amounts_with_the_lower_teeth(rig, H):
    d26, d27 = move(rig, "AU26", "chin")[1], move(rig, "AU27", "chin")[1]
    assert d26 < -0.05 * H and d27 < d26 - 0.03 * H
    s, e = rig.mesh.part("lower_teeth").vertices
    t26 = (pose(rig, "AU26")[s:e, 1] - rig.rest[s:e, 1]).mean()
    t27 = (pose(rig, "AU27")[s:e, 1] - rig.rest[s:e, 1]).mean()
    assert t26 < -0.02 * H and t27 < t26 - 0.02 * H


def test_au28_sucks_the_lips_in(rig, H):
    assert red_height(rig, "AU28") < 0.5 * red_height(rig, None)
    for lip in ("upper_lip_centre", "lower_lip_centre"):
        assert move(rig, "AU28", lip)[2] < -0.01 * H


# -- head and eyes ----------------------------------------------------------------------------------
def test_au51_au52_turn_the_head(rig, H):
    assert move(rig, "AU51", "nose_tip")[0] > 0.1 * H  # toward the face's left (+x)
    assert move(rig, "AU52", "nose_tip")[0] < -0.1 * H


def test_au53_au54_au55_au56_move_the_head(rig, H):
    assert move(rig, "AU53", "nose_tip")[1] > 0.05 * H and move(rig, "AU54", "nose_tip")[1] < -0.05 * H
    assert move(rig, "AU55", "inner_brow.L")[0] > 0.05 * H and move(rig, "AU56", "inner_brow.L")[0] < -0.05 * H


def test_au57_au58_move_the_head_forward_and_back_with_the_neck_bending(rig, H):
    for aus, sign in (("AU57", 1), ("AU58", -1)):
        v = pose(rig, aus)
        d = move(rig, aus, "nose_tip")
        assert sign * d[2] > 0.08 * H and abs(d[1]) < 0.01 * H  # along z, not a nod
        assert np.allclose(v[rig.mesh.skin.crown], rig.rest[rig.mesh.skin.crown] + [0, 0, sign * 2.5], atol=1e-4)
        bottom = rig.mesh.skin.row[: rig.mesh.n_skin] == rig.face.lattice.shape[0] - 1
        assert np.abs(v[: rig.mesh.n_skin][bottom] - rig.rest[: rig.mesh.n_skin][bottom]).max() < 1e-6


def _pupil(rig, v, side="L"):
    s, e = rig.mesh.part(f"eye.{side}").vertices
    k = s + int(np.argmax(rig.rest[s:e, 2]))  # the front pole of the eye at rest: the pupil centre
    return v[k].astype(np.float64)


@pytest.mark.parametrize("aus, axis, sign", [("AU61", 0, 1), ("AU62", 0, -1), ("AU63", 1, 1), ("AU64", 1, -1)])
def test_au61_to_au64_turn_the_eyes(rig, aus, axis, sign):
    for side in ("L", "R"):
        d = _pupil(rig, pose(rig, aus), side) - _pupil(rig, rig.rest, side)
        assert sign * d[axis] > 0.3  # cm, the pupil on a 1.2 cm eyeball
    skin = pose(rig, "AU61")[: rig.mesh.n_skin]
    assert np.array_equal(skin, rig.rest[: rig.mesh.n_skin])  # AU61/62 move only the eyes


# -- geometry: self-intersection, eyeballs, symmetry ------------------------------------------------
def test_the_intersection_test_finds_a_crossing(rig):
    v = rig.rest[: rig.mesh.n_skin].astype(np.float64).copy()
    T = rig.mesh.skin.triangles
    assert len(self_intersections(v, T)) == 0
    lip = rig.face.landmarks["lower_lip_centre"]
    v[rig.mesh.skin.index(lip.row - 1, 0), 1] += 0.8  # push the lower lip margin up through the upper lip
    assert len(self_intersections(v, T)) > 0


POSES = [f"AU{n}" for n in INVENTORY] + [f"expr:{e}" for e in EMOTIONS] + [
    "expr:contempt_trace", "expr:duchenne_smile", "expr:social_smile", "expr:pain", "expr:blink", "expr:yawn",
    "expr:viseme_a", "expr:viseme_o", "expr:viseme_u", "expr:viseme_m", "expr:viseme_f",
    "AU4+AU6+AU7+AU43", "AU5+AU7", "AU6+AU7+AU43", "AU12+AU25+AU26", "AU17+AU24", "AU18+AU27",
]


def _posed(rig, lib, name):
    return pose(rig, lib.expression_aus(name[5:]) if name.startswith("expr:") else name)


@pytest.mark.parametrize("name", POSES)
def test_no_self_intersection_and_no_skin_in_the_eyes(rig, lib, name):
    v = _posed(rig, lib, name)
    hits = self_intersections(v[: rig.mesh.n_skin], rig.mesh.skin.triangles)
    assert len(hits) == 0, f"{name}: {len(hits)} crossing triangle pairs"
    assert eye_clearance(rig, v) > 0.0, f"{name}: skin inside an eyeball"


def test_every_shipped_expression_is_covered(lib):
    covered = {p[5:] for p in POSES if p.startswith("expr:")} | {"happiness", "neutral"}
    assert set(lib.expressions) <= covered


ASYMMETRIC = {51, 52, 55, 56, 61, 62}  # turning the head or the eyes to one side


@pytest.mark.parametrize("n", [n for n in INVENTORY if n not in ASYMMETRIC])
def test_bilateral_aus_keep_the_face_mirror_symmetric(rig, n):
    v = pose(rig, f"AU{n}")[: rig.mesh.n_skin].astype(np.float64)
    assert np.abs(v[rig.mesh.skin.mirror] * [-1, 1, 1] - v).max() < 1e-4


#: AUs that only move skin (no jaw or head rotation, which have no side): L/R versions must keep to their side.
SKIN_ONLY = [n for n in INVENTORY if n not in (26, 27, 51, 52, 53, 54, 55, 56, 57, 58, 61, 62)]


def test_skin_only_list_matches_the_library(rig):
    for n in INVENTORY:
        r = rig.action_units[n].rotations
        skin_only = bool(rig.action_units[n].muscles) and not (r.jaw or r.head_yaw or r.head_pitch or r.head_roll)
        assert skin_only == (n in SKIN_ONLY), f"AU{n}"


@pytest.mark.parametrize("n", SKIN_ONLY)
@pytest.mark.parametrize("side", ["L", "R"])
def test_unilateral_aus_move_only_their_side(rig, n, side):
    v = pose(rig, f"{side}{n}")[: rig.mesh.n_skin]
    moved = np.linalg.norm(v - rig.rest[: rig.mesh.n_skin], axis=1) > 1e-6
    s = rig.mesh.skin.side
    own, other = (1, -1) if side == "L" else (-1, 1)
    assert moved[s == own].any() and not moved[s == other].any()
