"""PC2 and MDD point caches: the documented byte layouts, round trips, malformed files refused."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from facs_engine.formats import mdd, pc2


@pytest.fixture
def frames():
    return np.random.default_rng(0).normal(size=(4, 7, 3)).astype(np.float32)


def test_pc2_layout(frames, tmp_path):
    data = pc2.encode_pc2(frames, start_frame=2.0, sample_rate=0.5)
    magic, version, points, start, rate, samples = struct.unpack_from("<12siiffi", data)
    assert (magic, version, points, start, rate, samples) == (b"POINTCACHE2\0", 1, 7, 2.0, 0.5, 4)
    assert len(data) == 32 + 4 * 7 * 12
    np.testing.assert_array_equal(np.frombuffer(data, "<f4", offset=32).reshape(4, 7, 3), frames)
    pc2.write_pc2(tmp_path / "a.pc2", frames)
    back, start, rate = pc2.read_pc2(tmp_path / "a.pc2")
    np.testing.assert_array_equal(back, frames)
    assert (start, rate) == (0.0, 1.0)


def test_mdd_layout(frames, tmp_path):
    times = np.arange(4) / 24.0
    data = mdd.encode_mdd(frames, times)
    assert struct.unpack_from(">ii", data) == (4, 7)
    np.testing.assert_allclose(np.frombuffer(data, ">f4", count=4, offset=8), times, rtol=1e-7)
    np.testing.assert_array_equal(np.frombuffer(data, ">f4", offset=24).reshape(4, 7, 3), frames)
    mdd.write_mdd(tmp_path / "a.mdd", frames, times)
    back, t = mdd.read_mdd(tmp_path / "a.mdd")
    np.testing.assert_array_equal(back, frames)
    np.testing.assert_allclose(t, times, rtol=1e-7)


def test_truncated_caches_are_refused(frames, tmp_path):
    (tmp_path / "a.pc2").write_bytes(pc2.encode_pc2(frames)[:-4])
    (tmp_path / "a.mdd").write_bytes(mdd.encode_mdd(frames, np.arange(4.0))[:-4])
    with pytest.raises(ValueError, match="header says"):
        pc2.read_pc2(tmp_path / "a.pc2")
    with pytest.raises(ValueError, match="header says"):
        mdd.read_mdd(tmp_path / "a.mdd")
    (tmp_path / "b.pc2").write_bytes(b"POINTCACHE3\0" + bytes(20))
    with pytest.raises(ValueError, match="not a PC2"):
        pc2.read_pc2(tmp_path / "b.pc2")
