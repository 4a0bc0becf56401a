"""Resampling, gap filling, One-Euro smoothing and the rotation helpers."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.capture.gating import fill_gaps
from facs_engine.capture.headpose import euler_xyz, rig_angles
from facs_engine.capture.one_euro import one_euro
from facs_engine.capture.resample import frame_times, resample
from facs_engine.transforms import axis_angle_matrix


def test_frame_times_keep_the_last_sample():
    np.testing.assert_allclose(frame_times(0.0, 1.0, 4.0), [0, 0.25, 0.5, 0.75, 1.0])
    assert len(frame_times(0.0, 0.999, 4.0)) == 4


def test_linear_and_nearest():
    t = np.array([0.0, 0.1, 0.3])
    v = np.array([[0.0], [1.0], [3.0]])
    ot, lin = resample(t, v, 10.0, "linear")
    np.testing.assert_allclose(ot, [0.0, 0.1, 0.2, 0.3])
    np.testing.assert_allclose(lin[:, 0], [0.0, 1.0, 2.0, 3.0])
    t2 = np.array([0.0, 0.12, 0.3])
    _, near = resample(t2, v, 10.0, "nearest")  # 0, .1, .2, .3
    np.testing.assert_allclose(near[:, 0], [0, 1, 1, 3])


def test_fill_gaps():
    t = np.arange(6.0)
    v = np.array([[0.0], [1.0], [9.0], [9.0], [4.0], [9.0]])
    valid = np.array([True, True, False, False, True, False])
    np.testing.assert_allclose(fill_gaps(t, v, valid, "interpolate")[:, 0], [0, 1, 2, 3, 4, 4])
    np.testing.assert_allclose(fill_gaps(t, v, valid, "hold")[:, 0], [0, 1, 1, 1, 4, 4])
    lead = np.array([False, True, True, True, True, True])
    assert fill_gaps(t, v, lead, "hold")[0, 0] == 1.0
    assert not fill_gaps(t, v, np.zeros(6, bool)).any()


def test_one_euro_steadies_noise_and_follows_a_step():
    rng = np.random.default_rng(0)
    t = np.arange(300) / 30.0
    noisy = 0.5 + rng.normal(scale=0.05, size=(300, 1))
    out = one_euro(t, noisy, min_cutoff=1.0, beta=0.0)
    assert out[50:].std() < noisy[50:].std() / 2
    step = np.r_[np.zeros(30), np.ones(60)][:, None]
    out = one_euro(t[:90], step, min_cutoff=1.0, beta=5.0)
    assert out[29, 0] == 0.0 and out[-1, 0] > 0.99  # no change before the step, and it arrives


@pytest.mark.parametrize("angles", [(0.3, 0.0, 0.0), (0.0, -0.4, 0.0), (0.0, 0.0, 0.2), (0.2, -0.3, 0.1)])
def test_euler_matches_openface_order(angles):
    rx, ry, rz = angles
    X, Y, Z = (np.eye(3)[i] for i in range(3))
    want = axis_angle_matrix(X, rx) @ axis_angle_matrix(Y, ry) @ axis_angle_matrix(Z, rz)
    np.testing.assert_allclose(euler_xyz(np.array([rx]), np.array([ry]), np.array([rz]))[0], want, atol=1e-12)


def test_rig_angles_invert_the_rigs_order():
    X, Y, Z = (np.eye(3)[i] for i in range(3))
    yaw, pitch, roll = 25.0, -12.0, 7.0
    R = axis_angle_matrix(Y, np.radians(yaw)) @ axis_angle_matrix(X, -np.radians(pitch)) @ axis_angle_matrix(Z, -np.radians(roll))
    got = [float(a[0]) for a in rig_angles(R[None])]
    np.testing.assert_allclose(got, [yaw, pitch, roll], atol=1e-9)
