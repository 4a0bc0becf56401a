"""OBJ and MTL writing as free functions: objects, texture coordinates, token kinds, MTL blocks."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.formats.obj import FaceRun, face_block, mtl_text, obj_bytes, write_obj


def test_obj_bytes_objects_uv_and_normals(tmp_path):
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5], [6, 5, 5], [5, 6, 5]], dtype=np.float32)
    tris = np.array([[0, 1, 2], [3, 4, 5]])
    runs = [FaceRun(0, 1, "skin", "skin", "skin"), FaceRun(1, 2, "eyes", "eyes", "sclera")]
    text = obj_bytes(v, tris, runs, normals=np.tile([[0, 0, 1.0]], (6, 1)), uv=[[0, 0], [1, 0], [0, 1]],
                     precision=2, mtllib="x.mtl", header="test").decode()
    assert text.splitlines() == [
        "# test", "mtllib x.mtl",
        "v 0.00 0.00 0.00", "v 1.00 0.00 0.00", "v 0.00 1.00 0.00", "v 5.00 5.00 5.00", "v 6.00 5.00 5.00", "v 5.00 6.00 5.00",
        *["vn 0.00 0.00 1.00"] * 6,
        "vt 0.000000 0.000000", "vt 1.000000 0.000000", "vt 0.000000 1.000000",
        "o skin", "g skin", "usemtl skin", "f 1/1/1 2/2/2 3/3/3",
        "o eyes", "g eyes", "usemtl sclera", "f 4//4 5//5 6//6",
    ]
    assert write_obj(tmp_path / "a.obj", v, tris) == (tmp_path / "a.obj").stat().st_size
    assert (tmp_path / "a.obj").read_text().endswith("o mesh\ng mesh\nusemtl default\nf 1 2 3\nf 4 5 6\n")


def test_face_block_statements_only_where_values_change():
    tris = np.arange(12).reshape(4, 3)
    runs = [FaceRun(0, 1, "a", "a", "m1"), FaceRun(1, 2, "a", "a", "m2"), FaceRun(2, 4, "b", "b", "m2")]
    text = face_block(tris, runs, normals=False, n_uv=3).decode()
    assert text == "o a\ng a\nusemtl m1\nf 1/1 2/2 3/3\nusemtl m2\nf 4 5 6\no b\ng b\nusemtl m2\nf 7 8 9\nf 10 11 12\n"
    with pytest.raises(ValueError, match="cover"):
        face_block(tris, runs[:2])


def test_mtl_text():
    text = mtl_text({"skin": ((0.5, 0.25, 1.0), 0.1, 20.0)}, "hdr")
    assert text == "# hdr\n\nnewmtl skin\nKa 0.1000 0.0500 0.2000\nKd 0.5000 0.2500 1.0000\nKs 0.1000 0.1000 0.1000\nNs 20.0\nd 1.0\nillum 2\n"
