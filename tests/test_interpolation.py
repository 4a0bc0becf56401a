"""Interpolation profiles and the time base: fractions end exactly on 1, lerp ends exactly on its ends."""

import numpy as np

from facs_engine.interpolation import lerp, steps
from facs_engine.timebase import DEFAULT_FPS, frame_count, frame_time


def test_linear_steps_end_exactly():
    s = steps(24)
    assert len(s) == 24 and s[-1] == 1.0
    assert np.allclose(np.diff(s), 1 / 24)
    e = steps(10, "ease_in_out")
    assert e[-1] == 1.0 and np.all(np.diff(e) > 0)
    assert e[0] < 1 / 10  # slow start


def test_lerp_is_exact_at_both_ends():
    a, b = np.float32([0.1, -0.3, 0.7]).astype(np.float64), np.float32([-1.0, 0.2, 0.35]).astype(np.float64)
    assert np.array_equal(lerp(a, b, 0.0), a) and np.array_equal(lerp(a, b, 1.0), b)
    assert np.allclose(lerp(a, b, 0.25), a + 0.25 * (b - a))


def test_time_base():
    assert DEFAULT_FPS == 24.0
    assert frame_count(1.0, 24) == 24 and frame_count(0.01, 24) == 1 and frame_count(0.5, 30) == 15
    assert frame_time(0, 24) == 0.0 and frame_time(12, 24) == 0.5
