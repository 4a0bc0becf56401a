"""Rotation helpers: conventions (right hand, x then y then z) and the axis-angle round trip."""

import numpy as np
import pytest

from facs_engine.transforms import axis_angle_matrix, euler_matrix, rotate_weighted, rotation_axis_angle


def test_right_hand_rule():
    # A quarter turn about +z takes +x to +y; about +x takes +y to +z.
    assert axis_angle_matrix([0, 0, 2.0], np.pi / 2) @ [1, 0, 0] == pytest.approx([0, 1, 0], abs=1e-15)
    assert axis_angle_matrix([1.0, 0, 0], np.pi / 2) @ [0, 1, 0] == pytest.approx([0, 0, 1], abs=1e-15)


def test_euler_turns_about_x_then_y_then_z():
    rx, ry, rz = (axis_angle_matrix(a, np.radians(d)) for a, d in (([1, 0, 0], 30), ([0, 1, 0], -50), ([0, 0, 1], 70)))
    assert euler_matrix((30, -50, 70)) == pytest.approx(rz @ ry @ rx, abs=1e-14)


@pytest.mark.parametrize(
    "axis, angle",
    [([0, 1, 0], 0.3), ([1, -2, 0.5], 2.0), ([0, 0, 1], np.pi), ([1, 1, 0], np.pi - 1e-7), ([0.2, 0.1, 1], 1e-9)],
)
def test_axis_angle_round_trip(axis, angle):
    R = axis_angle_matrix(axis, angle)
    k, a = rotation_axis_angle(R)
    assert np.linalg.norm(k) == pytest.approx(1.0)
    assert axis_angle_matrix(k, a) == pytest.approx(R, abs=1e-12)
    assert a == pytest.approx(angle, abs=1e-12)


def test_identity_is_the_x_axis_and_no_angle():
    k, a = rotation_axis_angle(np.eye(3))
    assert k.tolist() == [1, 0, 0] and a == 0.0


def test_weighted_turn_is_the_rotation_of_each_points_angle():
    rng = np.random.default_rng(1)
    pts, angles = rng.normal(size=(5, 3)), rng.uniform(-3, 3, 5)
    axis = np.array([0.6, 0.0, 0.8])
    expected = [axis_angle_matrix(axis, a) @ p for p, a in zip(pts, angles)]
    assert rotate_weighted(pts, axis, angles) == pytest.approx(np.array(expected), abs=1e-13)


def test_weighted_turn_about_a_pivot_with_shared_angles():
    rng = np.random.default_rng(2)
    pts = rng.normal(size=(40, 3)).astype(np.float32)
    axis = np.array([0.0, 0.6, 0.8])
    pivot = np.array([1.0, -2.0, 0.5])
    levels = np.array([0.0, 0.3, -1.2])
    index = rng.integers(0, 3, len(pts))
    got = rotate_weighted(pts, axis, levels, pivot, dtype=np.float32, index=index)
    expected = [axis_angle_matrix(axis, levels[i]) @ (p - pivot) + pivot for p, i in zip(pts.astype(np.float64), index)]
    assert got.dtype == np.float32
    np.testing.assert_allclose(got, expected, atol=2e-6)
    assert np.array_equal(got[index == 0], pts[index == 0])  # no turn: exactly in place
