"""Morph targets and joints from the rig (facs_engine.morphs): where the export equals the engine."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.api import load_library, load_rig, resolve_target
from facs_engine.intensity import AURef
from facs_engine.morphs import MorphRig, max_error


@pytest.fixture(scope="module")
def setup():
    lib = load_library()
    rig = load_rig(library=lib)
    return lib, rig, MorphRig(rig)


def _nonlinear_aus(rig) -> set[int]:
    nonlinear = {k for k, _ in rig._nonlinear}
    return {n for n in rig.au_numbers if any(rig.coefficients(*_unit(rig, n))[k] for k in nonlinear)}


def _unit(rig, n):
    a = np.zeros(len(rig.au_numbers))
    a[rig.au_numbers.index(n)] = 1.0
    return a, a


def test_one_target_per_au_side_named_by_side(setup):
    _, rig, mr = setup
    names = mr.target_names
    assert "AU12.L" in names and "AU12.R" in names and "AU4.L" in names and "AU4.R" in names
    assert len(names) == len(set(names))
    # Head and eye turns have no muscle part: they are joints only.
    assert not any(n.startswith(("AU51.", "AU61.")) for n in names)


def test_bilateral_is_the_sum_of_its_sides(setup):
    _, _, mr = setup
    both = mr.weights({AURef(4): 0.7})
    sides = mr.weights({AURef(4, "L"): 0.7}) + mr.weights({AURef(4, "R"): 0.7})
    assert np.array_equal(both, sides) and both.sum() == pytest.approx(1.4)


def test_linear_aus_match_the_engine_exactly(setup):
    _, rig, mr = setup
    skip = _nonlinear_aus(rig) | {n for n in rig.au_numbers if np.any(rig._rot[rig.au_numbers.index(n)])}
    checked = 0
    for n in rig.au_numbers:
        if n in skip or n in rig.unavailable:
            continue
        for ref in (AURef(n), AURef(n, "L")):
            assert max_error(mr, {ref: 0.8}) < 1e-4, ref
        checked += 1
    assert checked >= 15
    # A sum of linear AUs (social smile's AU12 with AU10 and AU20 on one side) is exact as well.
    assert max_error(mr, {AURef(12): 0.6, AURef(10, "L"): 0.4, AURef(20): 0.3}) < 1e-4


@pytest.mark.parametrize("au", [26, 27, 51, 52, 53, 54, 55, 56, 57, 58, 61, 62, 63, 64])
def test_joint_motions_within_a_tenth_of_a_millimetre(setup, au):
    _, rig, mr = setup
    # AU63/64 also turn a lid (the eyelid actuator, baked at full intensity): 0.02 cm there.
    bound = 0.02 if au in _nonlinear_aus(rig) else 0.01
    for v in (0.5, 1.0):
        assert max_error(mr, {AURef(au): v}) <= bound


def test_effective_weights_undo_a_linear_clamp(setup):
    _, rig, mr = setup
    nonlinear = {k for k, _ in rig._nonlinear}
    state = {AURef(23): 1.0, AURef(24): 1.0}  # orbicularis oris: -0.8 - 1.0 = -1.8, clamped to -1
    _, mask, _, _ = rig.solve(state)
    assert mask.any() and not (set(np.flatnonzero(mask)) & nonlinear)
    raw, eff = max_error(mr, state, effective=False), max_error(mr, state)
    assert eff < 0.25 * raw


def test_shipped_expressions_error_table(setup):
    """The figures docs/gltf.md reports: linear expressions exact, the lid AUs within their stated bound."""
    lib, rig, mr = setup
    errors = {name: max_error(mr, lib.expression_aus(name)) for name in lib.expressions}
    assert errors["neutral"] < 1e-5
    # Fitted weights (docs/gltf.md): fear (AU5E, the lid's arc) 0.108 cm, yawn (AU43 + AU27) 0.099,
    # pain (AU7 + AU43, clamped lid) 0.050 against 0.52 unfitted. Lid joints would take these down.
    assert max(errors.values()) < 0.12, errors
    assert max_error(mr, lib.expression_aus("pain"), effective=False) > 0.3
    assert sum(e <= 0.01 for e in errors.values()) >= 10, errors


def test_fitted_weights_follow_the_lid_at_partial_intensity(setup):
    """The lid turns on an arc, its target is the chord at full intensity: a blink's middle frames
    need the fit (0.09 cm with the plain weights)."""
    lib, rig, mr = setup
    states = resolve_target("blink", lib).states
    assert max(max_error(mr, s, effective=False) for s in states) > 0.05
    assert max(max_error(mr, s) for s in states) < 0.015
    # Fitted weights stay in [0, 1]: importers clamp to that range (Blender's shape-key sliders).
    for s in [*states, *resolve_target("yawn", lib).states]:
        c, _, _, _ = rig.solve(s)
        w = mr.effective_weights(mr.weights(s), c)
        assert w.min() >= 0.0 and w.max() <= 1.0 + 1e-9


def test_box_quadratic_matches_scipys_bounded_least_squares():
    from scipy.optimize import lsq_linear

    from facs_engine.morphs import box_quadratic

    rng = np.random.default_rng(7)
    for n in (1, 3, 12, 40):
        for _ in range(20):
            A = rng.normal(size=(n + 5, n))
            y = rng.normal(size=n + 5) * 2.0
            H, b = A.T @ A, A.T @ y
            ours = box_quadratic(H, b)
            ref = lsq_linear(A, y, bounds=(0.0, 1.0), method="bvls").x
            assert ours.min() >= 0.0 and ours.max() <= 1.0
            cost = lambda x: 0.5 * x @ H @ x - b @ x  # noqa: E731
            assert cost(ours) <= cost(ref) + 1e-9 * max(1.0, abs(cost(ref)))
