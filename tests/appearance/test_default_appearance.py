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
