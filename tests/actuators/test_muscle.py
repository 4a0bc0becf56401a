"""The paper's muscle formula (eqs. 3-5) against hand-computed values."""

import math

import numpy as np
import pytest

from facs_engine.actuators.muscle import bending, displacement, muscle_vectors


def test_muscle_vector_is_skin_minus_bone():
    assert muscle_vectors([[1, 2, 3]], [[4, 6, 8]]).tolist() == [[3, 4, 5]]


@pytest.mark.parametrize(
    "r, expected",
    [(0.0, 1.0), (1.0, math.cos(math.pi / 4)), (0.5, math.cos(math.pi / 8)), (2.0, 0.0), (2.0001, 0.0), (5.0, 0.0)],
)
def test_bending_cosine_falloff(r, expected):
    a = 2.0
    skin = np.array([[0.0, 0.0, 0.0]])
    b = bending(np.array([[r, 0.0, 0.0]]), skin, a)
    assert b.shape == (1, 1)
    assert b[0, 0] == pytest.approx(expected, abs=1e-12)


def test_displacement_hand_computed():
    # One fibre from (0,0,-4) to (0,0,0): m = (0,0,4); a point at distance a/2 moves by c cos(pi/4) m.
    bone, skin = np.array([[0.0, 0, -4]]), np.array([[0.0, 0, 0]])
    p = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [3.0, 0, 0]])
    d = displacement(p, bone, skin, radius=2.0, c=-0.5)
    assert d[0] == pytest.approx([0, 0, -0.5 * math.cos(math.pi / 4) * 4])
    assert d[1] == pytest.approx([0, 0, -2.0])
    assert d[2].tolist() == [0, 0, 0]


def test_two_fibres_sum():
    bone = np.array([[0.0, 0, -1], [0.0, -1, 0]])
    skin = np.zeros((2, 3))
    d = displacement(np.zeros((1, 3)), bone, skin, radius=1.0, c=1.0)
    assert d[0] == pytest.approx([0, 1, 1])
