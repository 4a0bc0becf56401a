"""facs_engine.intersect: the one segment–triangle test, its two touching rules, and the mesh checks."""

import numpy as np

from facs_engine.intersect import (mesh_intersections, rigidly_moved, segments_cross_triangles, self_intersections,
                                   sphere_clearance)

TRI = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])


def _cross(o, d, touching):
    P0, P1, P2 = (TRI[:, k] for k in range(3))
    return bool(segments_cross_triangles(np.array([o], float), np.array([d], float), P0, P1, P2, touching)[0])


def test_a_segment_through_the_interior_crosses_in_both_modes():
    assert _cross((0.2, 0.2, -1), (0, 0, 2), True) and _cross((0.2, 0.2, -1), (0, 0, 2), False)


def test_contact_counts_only_when_touching():
    ends_on = ((0.2, 0.2, -1), (0, 0, 1))      # the segment ends on the triangle
    on_edge = ((0.5, 0.0, -1), (0, 0, 2))      # through the triangle's edge
    for o, d in (ends_on, on_edge):
        assert _cross(o, d, True) and not _cross(o, d, False)


def test_a_segment_that_misses_crosses_in_neither_mode():
    assert not _cross((0.8, 0.8, -1), (0, 0, 2), True)
    assert not _cross((0.2, 0.2, 0.5), (0, 0, 1), True)


def _quad(z, shift=0.0):
    V = np.array([[0, 0, z], [1, 0, z], [1, 1, z], [0, 1, z]], float) + [shift, shift, 0]
    return V, np.array([[0, 1, 2], [0, 2, 3]])


def test_two_meshes_that_cross_and_two_that_do_not():
    Va, Ta = _quad(0.0)
    Vb = np.array([[0.5, 0.5, -1], [0.6, 0.5, 1], [0.5, 0.6, 1]], float)
    Tb = np.array([[0, 1, 2]])
    assert len(mesh_intersections(Va, Ta, Vb, Tb)) > 0
    assert len(mesh_intersections(Va, Ta, Vb + [0, 0, 3], Tb)) == 0


def test_self_intersection_ignores_neighbours_but_finds_a_fold_through_itself():
    Va, Ta = _quad(0.0)
    Vb = np.array([[0.5, 0.5, -1], [0.6, 0.5, 1], [0.5, 0.6, 1]], float)
    V = np.vstack([Va, Vb])
    assert len(self_intersections(Va, Ta)) == 0
    assert len(self_intersections(V, np.vstack([Ta, [[4, 5, 6]]]))) > 0


def test_sphere_clearance_is_negative_inside():
    V, T = _quad(0.0, shift=-0.5)
    assert abs(sphere_clearance(V, T, (0, 0, 1.5), 1.0) - 0.5) < 1e-9
    assert sphere_clearance(V, T, (0, 0, 0.5), 1.0) < 0


def test_rigidly_moved_follows_a_rotation_and_a_shift():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(20, 3))
    c, s = np.cos(0.4), np.sin(0.4)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    Y = X @ R.T + [1, 2, 3]
    p = np.array([0.5, -0.2, 0.1])
    assert np.allclose(rigidly_moved(X, Y, p), R @ p + [1, 2, 3])
