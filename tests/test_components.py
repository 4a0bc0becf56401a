"""Prefabricated components: the teeth row's incisal curve (``edge_rise``) and its limits."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from facs_engine.components import teeth_row
from facs_engine.models.face import TeethComponent


def _spec(**kw) -> TeethComponent:
    base = {"kind": "teeth", "attach": "skull", "count": 10, "arch_width": 3.2, "arch_depth": 1.3,
            "height": 1.2, "place": {"translate": [0.0, 0.0, 0.0]}}
    return TeethComponent.model_validate(base | kw)


def _crowns(spec: TeethComponent) -> tuple[np.ndarray, np.ndarray]:
    """(count,) x of each tooth's centre and (count,) its crown height, cm."""
    v = teeth_row(spec).vertices.reshape(spec.count, 8, 3)
    return v[:, :4, 0].mean(1), np.abs(v[:, 4:, 1].mean(1) - v[:, :4, 1].mean(1))


def test_flat_row_without_edge_rise():
    _, h = _crowns(_spec())
    assert np.allclose(h, 1.2)


@pytest.mark.parametrize("attach", ["skull", "jaw"])
def test_edge_rise_shortens_the_back_teeth_as_x_squared(attach):
    spec = _spec(edge_rise=0.6, attach=attach)
    x, h = _crowns(spec)
    assert np.allclose(h, 1.2 - 0.6 * (x / 1.6) ** 2)
    front, back = h[len(h) // 2], h[-1]
    assert front > 1.15 and back < 0.8  # the front incisors nearly full, the last teeth much shorter
    assert np.allclose(h, h[::-1])  # mirrored halves


def test_edge_rise_must_leave_a_crown():
    with pytest.raises(ValidationError, match=r"edge_rise \(.* cm\) must be less than height"):
        _spec(edge_rise=1.2)
    with pytest.raises(ValidationError):
        _spec(edge_rise=-0.1)
