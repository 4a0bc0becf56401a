"""AU intensities -> per-frame wrinkle weights (a (W,) vector), from the AU files' ``wrinkles:``."""

from __future__ import annotations

import numpy as np
import pytest
from appearance_data import APPEARANCE

from facs_engine.appearance import WrinkleDriver, channel_names
from facs_engine.library import Library
from facs_engine.models.action_unit import ActionUnit
from facs_engine.models.appearance import Appearance


def au(n: int, **wrinkles) -> ActionUnit:
    return ActionUnit(au=n, name=f"AU {n}", wrinkles=wrinkles)


@pytest.fixture
def driver() -> WrinkleDriver:
    app = Appearance.model_validate(APPEARANCE)
    return WrinkleDriver.compile(app, {1: au(1, forehead=1.0), 2: au(2, forehead=0.6, crow=0.5), 12: au(12, fold=0.8, nowhere=1.0)})


def w(driver, name):
    return driver.channels.index(name)


def test_channels_are_each_region_s_two_halves(driver):
    assert driver.channels == channel_names(Appearance.model_validate(APPEARANCE))
    assert driver.channels[:4] == ("forehead.L", "forehead.R", "crow.L", "crow.R")


def test_weights_scale_with_intensity_and_sum_then_clamp(driver):
    x = driver.weights({"AU1": 0.5})
    assert x.dtype == np.float32 and x.shape == (len(driver.channels),)
    assert x[w(driver, "forehead.L")] == x[w(driver, "forehead.R")] == pytest.approx(0.5)
    assert np.count_nonzero(x) == 2
    y = driver.weights({"AU1": 0.8, "AU2": 1.0})  # 0.8 + 0.6 -> clamped to 1
    assert y[w(driver, "forehead.L")] == 1.0 and y[w(driver, "crow.R")] == pytest.approx(0.5)
    assert not driver.weights({}).any()


def test_one_sided_aus_drive_one_half(driver):
    x = driver.weights({"L12": 1.0})
    assert x[w(driver, "fold.L")] == pytest.approx(0.8) and x[w(driver, "fold.R")] == 0.0
    y = driver.weights({"AU12": 0.5, "R12": 0.5})
    assert y[w(driver, "fold.L")] == pytest.approx(0.4) and y[w(driver, "fold.R")] == pytest.approx(0.8)


def test_regions_the_face_lacks_are_reported_not_fatal(driver):
    assert driver.missing == {12: ["nowhere"]}
    assert WrinkleDriver.compile(None, {12: au(12, fold=1.0)}).weights({"AU12": 1}).shape == (0,)


def test_shipped_aus_name_regions_of_the_default_face():
    lib = Library.load()
    face = lib.face("default")
    aus = lib.action_units()
    d = WrinkleDriver.compile(face.appearance, aus)
    assert d.missing == {}
    expect = {
        1: "forehead_lines_medial", 2: "forehead_lines_lateral", 4: "glabella_furrows", 6: "crows_feet",
        9: "nose_bridge_lines", 11: "nasolabial_fold", 12: "nasolabial_fold", 13: "nasolabial_fold",
        14: "dimple", 17: "chin_dimpling",
    }
    for n, region in expect.items():
        x = d.weights({f"AU{n}": 1.0})
        assert x[d.channels.index(f"{region}.L")] > 0.4, n
    assert {"brow_bulge", "lower_lid_bulge", "nose_side_lines"} <= {c.split(".")[0] for c in d.channels}
    assert not d.weights({"AU12": 0.0, "AU26": 1.0}).any()
