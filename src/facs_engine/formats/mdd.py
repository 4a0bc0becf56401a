"""MDD point caches (LightWave's format; Blender's Mesh Cache modifier reads it): F frames of V points.

Layout (big-endian)::

    int32     numFrames
    int32     numPoints
    float32   [numFrames]              time of each frame, seconds
    float32   [numFrames][numPoints][3] x y z

Blender plays MDD frames by index (time mode "Frame"), like PC2.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from ..atomic import write_atomic


def mdd_header(times: np.ndarray, n_points: int) -> bytes:
    """Header of a cache whose frames are at ``times`` (F,) seconds, ``n_points`` points each."""
    t = np.asarray(times, dtype=">f4")
    return struct.pack(">ii", len(t), int(n_points)) + t.tobytes()


def mdd_frame(points: np.ndarray) -> bytes:
    """One frame: (V, 3) positions as big-endian float32."""
    return np.ascontiguousarray(points, dtype=">f4").tobytes()


def encode_mdd(frames: np.ndarray, times: np.ndarray) -> bytes:
    """A whole cache of (F, V, 3) positions at (F,) ``times`` seconds."""
    f = np.asarray(frames)
    if f.ndim != 3 or f.shape[2] != 3 or len(times) != f.shape[0]:
        raise ValueError(f"encode_mdd needs (F, V, 3) positions and F times, got {f.shape} and {len(times)}")
    return mdd_header(times, f.shape[1]) + mdd_frame(f)


def write_mdd(path: str | Path, frames: np.ndarray, times: np.ndarray) -> int:
    """Write :func:`encode_mdd` atomically; returns the byte count."""
    return write_atomic(path, encode_mdd(frames, times))


def read_mdd(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(F, V, 3) float32 positions and (F,) float32 times of an MDD file; ValueError if malformed."""
    data = Path(path).read_bytes()
    if len(data) < 8:
        raise ValueError(f"{path}: too short for an MDD file")
    n_frames, n_points = struct.unpack_from(">ii", data)
    want = 8 + 4 * n_frames + 12 * n_frames * n_points
    if n_frames < 0 or n_points < 0 or len(data) != want:
        raise ValueError(f"{path}: {len(data)} bytes, the header says {want}")
    times = np.frombuffer(data, dtype=">f4", count=n_frames, offset=8).astype(np.float32)
    pts = np.frombuffer(data, dtype=">f4", offset=8 + 4 * n_frames).reshape(n_frames, n_points, 3)
    return pts.astype(np.float32), times
