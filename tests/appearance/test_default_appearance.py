"""The shipped default face's appearance: lips, brows and every shipped AU's wrinkles are where they belong."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.appearance import WrinkleDriver, bake_appearance
from facs_engine.appearance.grid import sample_bilinear
from facs_engine.appearance.preview import front_preview, unwrap_preview
from facs_engine.library import Library
from facs_engine.rig import Rig

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def baked():
    lib = Library.load()
    rig = Rig(lib.face("default"), lib.action_units())
    return rig, bake_appearance(rig.face, rig.mesh), WrinkleDriver.compile(rig.face.appearance, rig.action_units)


def colour_at(b, u, v):
    s, t = b.domain.to_st(np.array([u], float), np.array([v], float))
    return sample_bilinear(b.color, np.stack([s, t], 1))[0, :3]


def test_lips_and_brows_are_painted(baked):
    rig, b, _ = baked
    skin = colour_at(b, 4.0, 20.0 - 15.0)  # forehead, plain skin
    lips = colour_at(b, 2.0, 34.0)  # upper vermilion
    brow = colour_at(b, 8.0, 9.6)
    assert lips[0] - lips[1] > skin[0] - skin[1] + 20  # redder
    assert brow.sum() < 0.6 * skin.sum()  # hair-dark
    philtrum, bow_peak = colour_at(b, 0.0, 33.2), colour_at(b, 1.3, 33.2)
    assert np.abs(philtrum - skin).sum() < np.abs(bow_peak - skin).sum()  # the cupid's bow dips at the midline


def test_neutral_has_no_wrinkles_and_each_au_shows_its_own(baked):
    rig, b, driver = baked
    assert not driver.weights({}).any()
    assert not b.wrinkles.compose(driver.weights({"AU26": 1.0})).any()
    grid = b.wrinkles.grid
    u, v = grid.uv()
    where = {1: (6, 9), 4: (8, 12), 6: (14, 24), 9: (14, 26), 12: (28, 38), 14: (33, 43), 17: (43, 48)}
    for n, (v0, v1) in where.items():
        comp = b.wrinkles.compose(driver.weights({f"AU{n}": 1.0}))
        changed = np.abs(comp[..., 3]) > 1e-4
        assert changed.sum() > 200, n
        rows = v[changed]
        assert v0 <= np.median(rows) <= v1, (n, np.median(rows))
        # one-sided: an L-only AU leaves the right side of the face smooth
        assert not b.wrinkles.compose(driver.weights({f"L{n}": 1.0}), "R").any(), n


def test_previews_show_the_wrinkles(baked):
    rig, b, driver = baked
    n, m = rig.mesh.skin.n_rows, rig.mesh.skin.n_cols
    half = rig.rest[: n * m].reshape(n, m, 3)
    w = driver.weights({"AU4": 1.0})
    a = front_preview(b, half, np.zeros_like(w), size=128, per_cell=10)
    c = front_preview(b, half, w, size=128, per_cell=10)
    assert a.shape == (128, 128, 3) and (a != c).any()
    diff = np.abs(a.astype(int) - c.astype(int)).sum(-1) > 6
    ys = np.flatnonzero(diff.any(axis=1))
    assert ys.max() < 64  # AU4's furrows are in the upper half of the face
    assert unwrap_preview(b, w, (-5, 5, 8, 13)).ndim == 3


def _rest_xyz(rig, u, v):
    """(N, 3) rest position (cm) of design coordinates (u, v) on the designed half: bilinear in the lattice."""
    sk, rest = rig.mesh.skin, rig.rest
    n, m = sk.n_rows, sk.n_cols
    half = rest[: n * m].reshape(n, m, 3) if sk.index(1, 0) == m else np.array([[rest[sk.index(r, c)] for c in range(m)] for r in range(n)])
    u, v = np.clip(np.asarray(u, float), 0, m - 1.001), np.clip(np.asarray(v, float), 0, n - 1.001)
    c, r = np.floor(u).astype(int), np.floor(v).astype(int)
    fu, fv = (u - c)[:, None], (v - r)[:, None]
    return (half[r, c] * (1 - fu) * (1 - fv) + half[r, c + 1] * fu * (1 - fv)
            + half[r + 1, c] * (1 - fu) * fv + half[r + 1, c + 1] * fu * fv)


def _changed_xyz(rig, b, driver, aus, eps=0.005):
    """Rest positions of the texels an AU visibly changes (height > eps cm or darkening > 2 eps)."""
    comp = b.wrinkles.compose(driver.weights({aus: 1.0}))
    u, v = b.wrinkles.grid.uv()
    hit = (np.abs(comp[..., 3]) > eps) | (comp[..., 2] > 2 * eps)
    return _rest_xyz(rig, u[hit], v[hit]), comp, (u, v)


def test_au14_and_au17_change_the_skin_only_round_the_mouth_corner_and_the_chin(baked):
    rig, b, driver = baked
    corner = rig.landmark(rig.rest, "mouth_corner.L")
    p, _, _ = _changed_xyz(rig, b, driver, "AU14")
    assert len(p) > 200 and np.linalg.norm(p - corner, axis=1).max() < 2.0  # the dimple beside the corner
    p, _, _ = _changed_xyz(rig, b, driver, "AU17")
    lip = rig.landmark(rig.rest, "lower_lip_centre")
    assert len(p) > 200 and p[:, 1].max() < lip[1] and (np.abs(p[:, 0]) < 3.5).all()  # below the red, on the chin


def test_au17_dimples_the_chin_boss_with_a_few_broad_dimples_not_stubble(baked):
    """The mentalis puckers the chin boss into a few uneven dimples (FACS: 'wrinkled, dimpled'), not a
    fine grid of pits that reads as stubble: few local minima of the chin's height, each a few mm across."""
    from scipy.ndimage import label

    rig, b, driver = baked
    i = b.wrinkles.regions.index("chin_dimpling")
    w = np.zeros(2 * len(b.wrinkles.regions), np.float32)
    w[2 * i] = 1.0
    h = b.wrinkles.compose(w)[..., 3]
    pits = (h < -0.3 * rig.face.appearance.wrinkles["chin_dimpling"].depth)
    count = label(pits)[1]
    assert 4 <= count <= 16, count
    area_cm2 = pits.sum() * np.prod(b.wrinkles.grid.cell) * 0.37 * 1.0  # cells ~0.37 x ~1 cm on the chin
    assert area_cm2 / count > 0.03  # each dimple > ~2 mm across


def test_nasolabial_fold_runs_lateral_of_the_mouth_corner(baked):
    """AU12's fold passes ~1 cm lateral of the mouth corner (it does not run into the corner)."""
    rig, b, driver = baked
    comp = b.wrinkles.compose(driver.weights({"AU12": 1.0}))
    u, v = b.wrinkles.grid.uv()
    corner = rig.face.landmarks["mouth_corner"]
    row = np.argmin(np.abs(v[:, 0] - corner.row))
    h = comp[row, :, 3]
    deepest = np.argmin(h)
    x_fold = _rest_xyz(rig, u[row, deepest:deepest + 1], v[row, deepest:deepest + 1])[0, 0]
    x_corner = rig.landmark(rig.rest, "mouth_corner.L")[0]
    assert 0.6 <= x_fold - x_corner <= 1.4
    at_corner = np.argmin(np.abs(u[row] - corner.col))
    assert abs(h[at_corner]) < 0.2 * abs(h[deepest])


def test_crows_feet_are_strongest_near_the_outer_eye_corner(baked):
    rig, b, driver = baked
    p, comp, (u, v) = _changed_xyz(rig, b, driver, "AU6")
    canthus = rig.landmark(rig.rest, "outer_eye_corner.L")
    i = b.wrinkles.regions.index("crows_feet")
    w = np.zeros(2 * len(b.wrinkles.regions), np.float32)
    w[2 * i] = 1.0
    dark = b.wrinkles.compose(w)[..., 2]
    hit = dark > 0.02
    d = np.linalg.norm(_rest_xyz(rig, u[hit], v[hit]) - canthus, axis=1)
    near, far = dark[hit][d < 0.8], dark[hit][(d > 1.2)]
    assert d.min() > 0.2 and d.max() < 2.5  # off the lids, within ~2 cm of the corner
    assert near.size and far.size and near.mean() > far.mean()
