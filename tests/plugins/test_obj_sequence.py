"""The ``obj`` back end: file layout, OBJ content, number formatting, atomic writes, manifest, options."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import facs_engine.atomic as atomic
from facs_engine.backend import run_backend
from facs_engine.errors import FacsError
from facs_engine.face_mesh import build_face_mesh
from facs_engine.frame import Frame, SequenceInfo
from facs_engine.normals import VertexNormals
from facs_engine.formats.obj import format_int_lines, format_row_blocks, format_rows
from facs_engine_plugins.obj_sequence import ObjSequence

ACTUATORS = ("cheek_puller.L", "cheek_puller.R", "brow_midline")


# -- helpers ------------------------------------------------------------------------------------------
@pytest.fixture
def mesh(tiny_face):
    return build_face_mesh(tiny_face)


def make_info(mesh, frame_count: int, face: str = "tiny", creases=(2,)) -> SequenceInfo:
    return SequenceInfo("smile test", 24.0, frame_count, mesh, face, ACTUATORS, creases=tuple(creases))


def make_frames(mesh, count: int, seed: int = 1) -> list[Frame]:
    rng = np.random.default_rng(seed)
    frames = []
    for i in range(count):
        v = (mesh.rest + rng.normal(scale=0.05, size=mesh.rest.shape)).astype(np.float32)
        intens = {"AU6": round(0.1 * i, 3), "L12": 0.5}
        coeffs = np.full(len(ACTUATORS), 0.1 * i, dtype=np.float32)
        clamped = ("cheek_puller.L",) if i == 1 else ()
        frames.append(Frame(i, i / 24.0, v, intens, coeffs, clamped, {"jaw": 2.0 * i}))
    return frames


def backend(out: Path, **options) -> ObjSequence:
    return ObjSequence(ObjSequence.parse_options(options), out)


def run(out: Path, mesh, frames, frame_count=None, **options) -> ObjSequence:
    b = backend(out, **options)
    run_backend(b, make_info(mesh, len(frames) if frame_count is None else frame_count), frames)
    return b


def parse_obj(path: Path) -> dict:
    """A small strict OBJ reader: v, vn, vt, f (v/vt/vn, v//vn, v/vt or v), o, g, usemtl, mtllib, comments."""
    out = {"v": [], "vn": [], "vt": [], "f": [], "objects": [], "groups": [], "usemtl": [], "mtllib": [],
           "f_object": [], "f_group": [], "f_mtl": []}
    obj = group = mtl = None
    for line in path.read_text().splitlines():
        if not line or line.startswith("#"):
            continue
        assert line == line.strip(), f"odd spacing: {line!r}"
        key = line.split(" ", 1)[0]
        # v and vn numbers are right-aligned in columns (runs of blanks); every other statement has single ones
        assert key in ("v", "vn") or "  " not in line, f"odd spacing: {line!r}"
        rest = line.split()[1:] if key in ("v", "vn") else line.split(" ")[1:]
        if key in ("v", "vn"):
            assert len(rest) == 3
            out[key].append([float(x) for x in rest])
        elif key == "vt":
            assert len(rest) == 2
            out[key].append([float(x) for x in rest])
        elif key == "f":
            out["f"].append(rest)
            out["f_object"].append(obj)
            out["f_group"].append(group)
            out["f_mtl"].append(mtl)
        elif key == "o":
            obj = rest[0]
            out["objects"].append(obj)
        elif key == "g":
            group = rest[0]
            out["groups"].append(group)
        elif key == "usemtl":
            mtl = rest[0]
            out["usemtl"].append(mtl)
        elif key == "mtllib":
            out["mtllib"].append(rest[0])
        else:
            raise AssertionError(f"unexpected OBJ statement {line!r}")
    return out


def obj_files(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.glob("*.obj"))


# -- layout and content -------------------------------------------------------------------------------
def test_files_are_zero_padded_and_complete(tmp_path, mesh):
    frames = make_frames(mesh, 3)
    run(tmp_path, mesh, frames)
    assert obj_files(tmp_path) == ["frame_0000.obj", "frame_0001.obj", "frame_0002.obj"]
    assert (tmp_path / "tiny.mtl").is_file()
    assert (tmp_path / "manifest.json").is_file()
    assert not [p for p in tmp_path.iterdir() if atomic.is_temp_name(p.name)]


def test_padding_grows_with_frame_count(tmp_path, mesh):
    frames = make_frames(mesh, 2)
    b = run(tmp_path, mesh, frames, frame_count=12345, prefix="f")
    assert b.frame_file(7) == "f00007.obj"
    assert obj_files(tmp_path) == ["f00000.obj", "f00001.obj"]


def test_obj_content(tmp_path, mesh):
    frames = make_frames(mesh, 2)
    run(tmp_path, mesh, frames)
    nv, nt = len(mesh.rest), len(mesh.triangles)
    obj = parse_obj(tmp_path / "frame_0001.obj")
    assert obj["mtllib"] == ["tiny.mtl"]
    assert len(obj["v"]) == nv and len(obj["vn"]) == nv and len(obj["f"]) == nt

    # f lines: v/vt/vn on the skin (vt index = vertex index), v//vn elsewhere; 1-based; the mesh's triangles in order.
    ns = mesh.n_skin
    toks = [[tok.split("/") for tok in f] for f in obj["f"]]
    idx = np.array([[[int(t[0]), int(t[-1])] for t in f] for f in toks], dtype=np.int64)
    assert idx.shape == (nt, 3, 2)
    assert (idx[..., 0] == idx[..., 1]).all()
    assert idx.min() >= 1 and idx.max() <= nv
    np.testing.assert_array_equal(idx[..., 0] - 1, mesh.triangles)
    skin_faces = (mesh.triangles < ns).all(axis=1)
    for f, is_skin in zip(toks, skin_faces):
        assert all(t[1] == (t[0] if is_skin else "") for t in f)

    # vt: the skin's lattice (col, row) from skin_uv, v flipped to OBJ's upward convention.
    from facs_engine.uv import skin_uv

    uv = skin_uv(mesh).astype(np.float64)
    assert len(obj["vt"]) == ns
    np.testing.assert_allclose(np.array(obj["vt"]), np.c_[uv[:, 0], 1 - uv[:, 1]], atol=1e-6)

    # Objects: one `o` per part group, so Blender splits skin / eyes / teeth by default.
    assert obj["objects"] == ["skin", "eyes"]
    assert obj["f_object"] == obj["f_group"]

    # Groups: one per Part.group, in mesh order; the tiny face has skin and eyes but no teeth.
    assert obj["groups"] == ["skin", "eyes"]
    groups = np.array(obj["f_group"])
    mtls = np.array(obj["f_mtl"])
    for part in mesh.parts:
        a, b = part.triangles
        assert (groups[a:b] == part.group).all()
        for mat, ma, mb in part.materials:
            assert (mtls[ma:mb] == mat).all()
    assert set(obj["usemtl"]) == {"skin", "pupil", "iris", "sclera"}

    # Normals match VertexNormals with the crease rows from meta, at the written precision.
    normals = VertexNormals(nv, mesh.triangles, mesh.skin, (2,))(frames[1].vertices)
    np.testing.assert_array_equal(np.array(obj["vn"]), np.round(normals.astype(np.float64), 5))


def test_positions_parse_back_exactly(tmp_path, mesh):
    frames = make_frames(mesh, 2)
    for precision in (1, 3, 5, 9):
        out = tmp_path / f"p{precision}"
        run(out, mesh, frames, precision=precision)
        for fr in frames:
            obj = parse_obj(out / f"frame_{fr.index:04d}.obj")
            expected = np.round(fr.vertices.astype(np.float64), precision)
            np.testing.assert_array_equal(np.array(obj["v"]), expected)


def test_v_and_vn_lines_line_up_in_columns(tmp_path, mesh):
    frames = make_frames(mesh, 2)
    frames[1].vertices[0] = (-12.5, 0.0, 3.0)  # a wider integer part widens every v line of that frame
    run(tmp_path, mesh, frames)
    for name in ("frame_0000.obj", "frame_0001.obj"):
        lines = (tmp_path / name).read_bytes().split(b"\n")
        for key in (b"v ", b"vn "):
            rows = [line for line in lines if line.startswith(key)]
            assert len({len(r) for r in rows}) == 1  # one length: a changed row overwrites its old line
            ends = {tuple(i for i in range(len(r)) if r[i : i + 1] != b" " and r[i + 1 : i + 2] in (b" ", b"")) for r in rows}
            assert len(ends) == 1  # every number ends in the same column
    v1 = [line for line in (tmp_path / "frame_0001.obj").read_bytes().split(b"\n") if line.startswith(b"v ")]
    assert v1[0] == b"v -12.50000   0.00000   3.00000"


def test_without_normals(tmp_path, mesh):
    run(tmp_path, mesh, make_frames(mesh, 1), normals=False)
    obj = parse_obj(tmp_path / "frame_0000.obj")
    assert obj["vn"] == []
    idx = np.array([[tok.split("/")[0] for tok in f] for f in obj["f"]], dtype=np.int64)
    np.testing.assert_array_equal(idx - 1, mesh.triangles)


def test_threads_give_identical_files(tmp_path, mesh, monkeypatch):
    import facs_engine.formats.obj as mod

    monkeypatch.setattr(mod, "MIN_ROWS_PER_THREAD", 10)  # the tiny face would stay single-threaded
    monkeypatch.setattr(mod, "BLOCK_ROWS", 100)
    frames = make_frames(mesh, 2)
    run(tmp_path / "one", mesh, frames, threads=1)
    run(tmp_path / "three", mesh, frames, threads=3)
    for name in ("frame_0000.obj", "frame_0001.obj", "tiny.mtl"):
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "three" / name).read_bytes()


def test_frames_that_change_a_little_give_the_files_of_formatting_everything(tmp_path, mesh):
    # Most rows keep their values from frame to frame (as on a face): their lines are reused.
    frames = make_frames(mesh, 1)
    rng = np.random.default_rng(5)
    for i in range(1, 5):
        v = frames[-1].vertices.copy()
        v[rng.integers(0, len(v), 7)] += np.float32(0.01 * i)
        frames.append(Frame(i, i / 24.0, v, {}, frames[0].coefficients))
    run(tmp_path / "reused", mesh, frames)
    for i, fr in enumerate(frames):
        obj = parse_obj(tmp_path / "reused" / f"frame_{i:04d}.obj")
        np.testing.assert_array_equal(np.array(obj["v"]), np.round(fr.vertices.astype(np.float64), 5))
    run(tmp_path / "sync", mesh, frames, threads=1)
    for i in range(len(frames)):
        name = f"frame_{i:04d}.obj"
        assert (tmp_path / "reused" / name).read_bytes() == (tmp_path / "sync" / name).read_bytes()


def test_mtl(tmp_path, mesh):
    run(tmp_path, mesh, make_frames(mesh, 1))
    text = (tmp_path / "tiny.mtl").read_text()
    materials = re.findall(r"^newmtl (\S+)$", text, flags=re.M)
    assert materials == ["skin", "lips", "sclera", "iris", "pupil", "teeth"]
    blocks = dict(zip(materials, re.split(r"^newmtl \S+$", text, flags=re.M)[1:]))
    for block in blocks.values():
        for key in ("Ka", "Kd", "Ks", "Ns", "d"):
            assert re.search(rf"^{key} ", block, flags=re.M), key
    iris = [float(x) for x in re.search(r"^Kd (.*)$", blocks["iris"], flags=re.M).group(1).split()]
    assert iris == pytest.approx(mesh.iris_colors["eye.L"], abs=1e-4)


def test_irises_of_different_colours_get_own_materials(tmp_path, mesh):
    import dataclasses

    mesh2 = dataclasses.replace(mesh, iris_colors={"eye.L": (0.1, 0.2, 0.3), "eye.R": (0.5, 0.4, 0.3)})
    b = backend(tmp_path)
    run_backend(b, make_info(mesh2, 1), make_frames(mesh2, 1))
    obj = parse_obj(tmp_path / "frame_0000.obj")
    assert {"iris_eye_L", "iris_eye_R"} <= set(obj["usemtl"])
    text = (tmp_path / "tiny.mtl").read_text()
    assert "newmtl iris_eye_L" in text and "newmtl iris_eye_R" in text
    assert "Kd 0.5000 0.4000 0.3000" in text


# -- manifest -----------------------------------------------------------------------------------------
def test_manifest(tmp_path, mesh):
    frames = make_frames(mesh, 3)
    run(tmp_path, mesh, frames)
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert m["format"] == "facs-engine obj sequence" and m["version"] == 2
    assert m["name"] == "smile test" and m["face"] == "tiny"
    assert m["fps"] == 24.0 and m["frame_count"] == 3
    assert m["complete"] is True and "error" not in m
    assert m["actuators"] == list(ACTUATORS)
    assert [f["file"] for f in m["frames"]] == obj_files(tmp_path)
    for entry, fr in zip(m["frames"], frames):
        assert entry["index"] == fr.index
        assert entry["time"] == pytest.approx(fr.time)
        assert entry["intensities"] == fr.intensities
        assert entry["clamped"] == list(fr.clamped)


# -- number formatting --------------------------------------------------------------------------------
def parse_rows(data: np.ndarray, prefix: str) -> np.ndarray:
    lines = data.tobytes().decode().splitlines()
    assert all(line.startswith(prefix + " ") for line in lines)
    return np.array([[float(x) for x in line.split(" ")[1:]] for line in lines])


@pytest.mark.parametrize("precision", [1, 2, 5, 6, 9])
def test_format_rows_round_trip(precision):
    rng = np.random.default_rng(precision)
    x = np.concatenate(
        [
            rng.normal(scale=10.0, size=(500, 3)),
            rng.uniform(-1e4, 1e4, size=(200, 3)),
            rng.normal(scale=1e-3, size=(200, 3)),
            np.array([[0.0, -0.0, 1e-12], [-1e-12, 9999.99, -9999.99], [0.5, -0.5, 1.0]]),
        ]
    )
    for values in (x, x.astype(np.float32)):
        text = format_rows(b"v", values, precision)
        got = parse_rows(text, "v")
        np.testing.assert_array_equal(got, np.round(values.astype(np.float64), precision))


def test_format_rows_text():
    x = np.array([[0.0, -0.0, -0.000001], [1.5, -2.25, 12345.678915], [-0.000005, 7.0, -9999.99999]])
    assert format_rows(b"v", x, 5).tobytes() == (
        b"v 0.00000 0.00000 0.00000\n"
        b"v 1.50000 -2.25000 12345.67892\n"
        b"v 0.00000 7.00000 -9999.99999\n"
    )
    assert format_rows(b"vn", np.array([[-1.0, 0.25, 1.0]]), 2).tobytes() == b"vn -1.00 0.25 1.00\n"
    assert format_rows(b"v", np.zeros((0, 3)), 5).size == 0


def test_format_blocks_equal_one_piece():
    x = np.random.default_rng(3).normal(scale=50, size=(1001, 3))
    assert np.concatenate(format_row_blocks(b"v", x, 4, block_rows=64)).tobytes() == format_rows(b"v", x, 4).tobytes()


def test_format_int_lines():
    text, offsets = format_int_lines(b"f", np.array([[1, 2, 3], [10, 200, 3000], [9, 99, 100]]), repeat=2)
    assert text.tobytes() == b"f 1//1 2//2 3//3\nf 10//10 200//200 3000//3000\nf 9//9 99//99 100//100\n"
    assert offsets.tolist() == [0, 17, 46, 69]


def test_too_large_values_are_a_user_error():
    with pytest.raises(FacsError, match="too large"):
        format_rows(b"v", np.array([[1e8, 0.0, 0.0]]), 9)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_vertices_raise_before_writing(tmp_path, mesh, bad):
    frames = make_frames(mesh, 3)
    v = frames[1].vertices.copy()
    v[5, 1] = bad
    frames[1] = Frame(1, frames[1].time, v, frames[1].intensities, frames[1].coefficients)
    with pytest.raises(FacsError, match="frame 1: vertices: 1 row.*NaN or infinite.*rows 5"):
        run(tmp_path, mesh, frames)
    assert obj_files(tmp_path) == ["frame_0000.obj"]
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert m["complete"] is False and m["frame_count"] == 1 and "NaN" in m["error"]


def test_wrong_vertex_count(tmp_path, mesh):
    fr = make_frames(mesh, 1)[0]
    bad = Frame(0, 0.0, fr.vertices[:-1], {}, fr.coefficients)
    with pytest.raises(FacsError, match="shape"):
        run(tmp_path, mesh, [bad])


# -- atomicity ----------------------------------------------------------------------------------------
def test_failed_write_leaves_no_truncated_file(tmp_path, mesh, monkeypatch):
    frames = make_frames(mesh, 3)
    run(tmp_path, mesh, frames)  # an earlier, complete run
    before = (tmp_path / "frame_0001.obj").read_bytes()
    before2 = (tmp_path / "frame_0002.obj").read_bytes()

    real = atomic._write_chunks
    calls = {"n": 0}

    def failing(f, chunks):
        calls["n"] += 1
        if calls["n"] == 4:  # manifest (complete: false), MTL, frame 0, then frame 1: some bytes, then the disk "fills up"
            f.write(b"v 1.0 2.0 3.0\n")
            f.flush()
            raise OSError(28, "No space left on device")
        return real(f, chunks)

    monkeypatch.setattr(atomic, "_write_chunks", failing)
    frames2 = make_frames(mesh, 3, seed=7)
    with pytest.raises(OSError, match="No space"):
        run(tmp_path, mesh, frames2)
    monkeypatch.undo()

    assert not [p for p in tmp_path.iterdir() if atomic.is_temp_name(p.name)]
    assert (tmp_path / "frame_0001.obj").read_bytes() == before  # the old file, untouched
    assert (tmp_path / "frame_0002.obj").read_bytes() == before2  # nothing written after the failure
    new0 = parse_obj(tmp_path / "frame_0000.obj")
    np.testing.assert_array_equal(np.array(new0["v"]), np.round(frames2[0].vertices.astype(np.float64), 5))
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert m["complete"] is False
    assert m["frame_count"] == 1 and [f["file"] for f in m["frames"]] == ["frame_0000.obj"]
    assert "No space left on device" in m["error"]


# -- re-runs --------------------------------------------------------------------------------------------
def test_rerun_with_fewer_frames_removes_stale_frames(tmp_path, mesh):
    run(tmp_path, mesh, make_frames(mesh, 5))
    (tmp_path / "other_0009.obj").write_text("not ours")
    (tmp_path / "frame_notes.txt").write_text("not ours")
    (tmp_path / "frame_00007.obj").write_text("stale, other padding")
    run(tmp_path, mesh, make_frames(mesh, 2))
    assert obj_files(tmp_path) == ["frame_0000.obj", "frame_0001.obj", "other_0009.obj"]
    assert (tmp_path / "frame_notes.txt").exists()
    assert json.loads((tmp_path / "manifest.json").read_text())["frame_count"] == 2


def test_failed_run_keeps_other_frames(tmp_path, mesh):
    run(tmp_path, mesh, make_frames(mesh, 4))

    def frames():
        yield from make_frames(mesh, 1)
        raise RuntimeError("scheduler broke")

    with pytest.raises(RuntimeError):
        run(tmp_path, mesh, frames(), frame_count=4)
    assert obj_files(tmp_path) == [f"frame_{i:04d}.obj" for i in range(4)]
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert m["complete"] is False and m["error"] == "scheduler broke" and m["frame_count"] == 1


# -- units and point caches ---------------------------------------------------------------------------
def test_units_m_scales_positions_not_normals(tmp_path, mesh):
    frames = make_frames(mesh, 1)
    run(tmp_path / "cm", mesh, frames, precision=7)
    run(tmp_path / "m", mesh, frames, units="m", precision=7)
    cm, m = parse_obj(tmp_path / "cm" / "frame_0000.obj"), parse_obj(tmp_path / "m" / "frame_0000.obj")
    np.testing.assert_array_equal(np.array(m["v"]), np.round(frames[0].vertices.astype(np.float64) * 0.01, 7))
    assert m["vn"] == cm["vn"] and m["f"] == cm["f"]
    manifest = json.loads((tmp_path / "m" / "manifest.json").read_text())
    assert manifest["units"] == "m"
    assert "units m" in (tmp_path / "m" / "frame_0000.obj").read_text().splitlines()[0]


@pytest.mark.parametrize("fmt", ["pc2", "mdd"])
def test_point_cache_per_object(tmp_path, mesh, fmt):
    from facs_engine.formats.mdd import read_mdd
    from facs_engine.formats.pc2 import read_pc2

    frames = make_frames(mesh, 4)
    run(tmp_path, mesh, frames, cache=fmt, units="m")
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert m["complete"] is True
    assert m["caches"] == {"skin": f"smile_test.skin.{fmt}", "eyes": f"smile_test.eyes.{fmt}"}
    assert m["objects"] == {"skin": mesh.n_skin, "eyes": len(mesh.rest) - mesh.n_skin}
    all_v = np.stack([f.vertices.astype(np.float64) * 0.01 for f in frames]).astype(np.float32)
    for obj, rows in (("skin", slice(0, mesh.n_skin)), ("eyes", slice(mesh.n_skin, None))):
        path = tmp_path / m["caches"][obj]
        if fmt == "pc2":
            got, start, rate = read_pc2(path)
            assert (start, rate) == (0.0, 1.0)
        else:
            got, times = read_mdd(path)
            np.testing.assert_allclose(times, [f.time for f in frames], rtol=1e-6)
        np.testing.assert_array_equal(got, all_v[:, rows])
        # Frame 0 of the cache is frame 0's OBJ object, vertex for vertex.
        np.testing.assert_allclose(got[0], np.array(parse_obj(tmp_path / "frame_0000.obj")["v"])[rows], atol=1e-5)
    assert not [p for p in tmp_path.iterdir() if atomic.is_temp_name(p.name)]

    # A re-run without a cache (or with the other format) removes the caches it did not write.
    run(tmp_path, mesh, frames)
    assert not list(tmp_path.glob("*.pc2")) + list(tmp_path.glob("*.mdd"))


def test_failed_run_writes_no_cache(tmp_path, mesh):
    def frames():
        yield from make_frames(mesh, 2)
        raise RuntimeError("scheduler broke")

    with pytest.raises(RuntimeError):
        run(tmp_path, mesh, frames(), frame_count=4, cache="pc2")
    assert not list(tmp_path.glob("*.pc2"))
    assert not [p for p in tmp_path.iterdir() if atomic.is_temp_name(p.name)]
    assert json.loads((tmp_path / "manifest.json").read_text())["caches"] == {}


# -- outputs that never lie ---------------------------------------------------------------------------
def test_start_invalidates_the_old_manifest_and_removes_killed_runs_temp_files(tmp_path, mesh):
    run(tmp_path, mesh, make_frames(mesh, 3))
    assert json.loads((tmp_path / "manifest.json").read_text())["complete"] is True
    leftovers = [atomic.temp_name(tmp_path / n) for n in ("frame_0001.obj", "manifest.json", "tiny.mtl", "smile_test.skin.pc2")]
    for p in leftovers:
        p.write_bytes(b"half a file")
    other = atomic.temp_name(tmp_path / "notes.txt")
    other.write_bytes(b"not ours")

    b = backend(tmp_path)
    b.start(make_info(mesh, 3))
    m = json.loads((tmp_path / "manifest.json").read_text())  # as a kill right after start would leave it
    assert m["complete"] is False and m["frames"] == [] and "not finished" in m["error"]
    assert not any(p.exists() for p in leftovers) and other.exists()
    b.finish(None)


# -- options and registration -------------------------------------------------------------------------
def test_unknown_option_is_a_user_error():
    with pytest.raises(FacsError, match="bogus: unknown option"):
        ObjSequence.parse_options({"bogus": 1})


@pytest.mark.parametrize(
    "settings", [{"precision": 0}, {"precision": 10}, {"prefix": "../x"}, {"prefix": "a/b"}, {"units": "mm"}, {"cache": "abc"}]
)
def test_bad_option_values(settings):
    with pytest.raises(FacsError, match="backend obj"):
        ObjSequence.parse_options(settings)


def test_options_defaults():
    opts = ObjSequence.parse_options({})
    assert (opts.normals, opts.precision, opts.prefix, opts.fsync, opts.threads) == (True, 5, "frame_", False, 0)
    assert (opts.uv, opts.units, opts.cache) == (True, "cm", "none")


def test_needs_output_folder(mesh):
    with pytest.raises(FacsError, match="output folder"):
        ObjSequence(ObjSequence.parse_options({}), None).start(make_info(mesh, 1))


def test_registered_through_entry_point():
    from facs_engine.plugins import Plugins

    found = Plugins().backends()
    assert "obj" in found
    assert found["obj"].cls.__name__ == "ObjSequence"
    assert "entry point obj = facs_engine_plugins.hooks.obj" in found["obj"].source
