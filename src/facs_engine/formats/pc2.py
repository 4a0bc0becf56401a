"""PC2 point caches (Blender's Mesh Cache modifier, 3ds Max's Point Cache): one file of F frames of V points.

Layout (little-endian)::

    char[12]  "POINTCACHE2\\0"
    int32     version (1)
    int32     numPoints
    float32   startFrame
    float32   sampleRate       (frames between samples: 1.0 = one sample per frame)
    int32     numSamples
    float32   [numSamples][numPoints][3]   x y z

Positions are written as they are (the engine's cm, +Y up); a reader's axis conversion is the reader's.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from ..atomic import write_atomic

MAGIC = b"POINTCACHE2\0"
VERSION = 1
_HEADER = struct.Struct("<12siiffi")
HEADER_SIZE = _HEADER.size  # 32 bytes


def pc2_header(n_points: int, n_samples: int, start_frame: float = 0.0, sample_rate: float = 1.0) -> bytes:
    """The 32-byte header of a cache of ``n_samples`` frames of ``n_points`` points."""
    return _HEADER.pack(MAGIC, VERSION, int(n_points), float(start_frame), float(sample_rate), int(n_samples))


def pc2_frame(points: np.ndarray) -> bytes:
    """One sample: (V, 3) positions as little-endian float32."""
    return np.ascontiguousarray(points, dtype="<f4").tobytes()


def encode_pc2(frames: np.ndarray, start_frame: float = 0.0, sample_rate: float = 1.0) -> bytes:
    """A whole cache of (F, V, 3) positions."""
    f = np.asarray(frames)
    if f.ndim != 3 or f.shape[2] != 3:
        raise ValueError(f"encode_pc2 needs (F, V, 3) positions, got shape {f.shape}")
    return pc2_header(f.shape[1], f.shape[0], start_frame, sample_rate) + pc2_frame(f)


def write_pc2(path: str | Path, frames: np.ndarray, start_frame: float = 0.0, sample_rate: float = 1.0) -> int:
    """Write :func:`encode_pc2` atomically; returns the byte count."""
    return write_atomic(path, encode_pc2(frames, start_frame, sample_rate))


def read_pc2(path: str | Path) -> tuple[np.ndarray, float, float]:
    """(F, V, 3) float32 positions, start frame, sample rate of a PC2 file; ValueError if it is not one."""
    data = Path(path).read_bytes()
    if len(data) < HEADER_SIZE:
        raise ValueError(f"{path}: too short for a PC2 file")
    magic, version, n_points, start, rate, n_samples = _HEADER.unpack_from(data)
    if magic != MAGIC or version != VERSION:
        raise ValueError(f"{path}: not a PC2 version 1 file")
    want = HEADER_SIZE + n_samples * n_points * 12
    if len(data) != want:
        raise ValueError(f"{path}: {len(data)} bytes, the header says {want}")
    pts = np.frombuffer(data, dtype="<f4", offset=HEADER_SIZE).reshape(n_samples, n_points, 3)
    return pts.astype(np.float32), float(start), float(rate)
