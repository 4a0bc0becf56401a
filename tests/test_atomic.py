"""The core's atomic writer: whole files or none, normal permissions, used by schema and subdivide."""

from __future__ import annotations

import os
import stat

import numpy as np
import pytest

import facs_engine.atomic as atomic
from facs_engine.atomic import write_atomic


def test_write_atomic(tmp_path):
    target = tmp_path / "x.bin"
    assert write_atomic(target, b"hello") == 5
    assert target.read_bytes() == b"hello"
    assert write_atomic(target, [b"ab", bytearray(b"cd"), np.frombuffer(b"ef", np.uint8)], fsync=True) == 6
    assert target.read_bytes() == b"abcdef"

    def chunks():
        yield b"partial"
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError):
        write_atomic(target, chunks())
    assert target.read_bytes() == b"abcdef"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.bin"]

    with pytest.raises(ValueError):
        with atomic.atomic_writer(tmp_path / "y.bin") as f:
            f.write(b"123")
            raise ValueError
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.bin"]


def test_temp_names_are_recognised(tmp_path):
    tmp = atomic.temp_name(tmp_path / "frame_0001.obj")
    assert tmp.parent == tmp_path and atomic.is_temp_name(tmp.name) and tmp.name.startswith(".frame_0001.obj.")
    assert not atomic.is_temp_name("frame_0001.obj")


@pytest.fixture
def umask_027():
    old = os.umask(0o027)
    yield
    os.umask(old)


def _mode(path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.mark.skipif(os.name != "posix", reason="POSIX permission bits")
def test_files_get_the_permissions_open_would_give(tmp_path, umask_027):
    write_atomic(tmp_path / "a.txt", b"x")
    (tmp_path / "b.txt").write_bytes(b"x")
    assert _mode(tmp_path / "a.txt") == _mode(tmp_path / "b.txt") == 0o640


@pytest.mark.skipif(os.name != "posix", reason="POSIX permission bits")
def test_schema_and_subdivide_write_atomically_with_normal_permissions(tmp_path, umask_027):
    from conftest import tiny_face_dict

    from facs_engine.models.face import FaceRig
    from facs_engine.schema import write_schemas
    from facs_engine.subdivision_cli import write_face_yaml

    written = write_schemas(tmp_path / "schema")
    assert written and all(_mode(p) == 0o640 for p in written)
    out = write_face_yaml(FaceRig.model_validate(tiny_face_dict()), tmp_path / "face" / "tiny.yaml")
    assert _mode(out) == 0o640  # was 0600 (tempfile.mkstemp)
    assert sorted(p.name for p in out.parent.iterdir()) == ["tiny.yaml"]
