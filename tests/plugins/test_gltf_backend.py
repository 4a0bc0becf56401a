"""The ``gltf`` back end: file content read back by an independent client, options, atomic failure,
and the real clients: the Khronos glTF-Validator and Blender (slow)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from gltf_reader import evaluate

from facs_engine.api import load_library, load_rig, render, resolve_target
from facs_engine.errors import FacsError
from facs_engine.formats.gltf import read_glb
from facs_engine.mappings import arkit52
from facs_engine.scheduler import Scheduler

ROOT = Path(__file__).resolve().parents[2]
VALIDATOR = ROOT / ".tools" / "node_modules" / "gltf-validator"
TOOLS = ROOT / "tests" / "tools"


@pytest.fixture(scope="module")
def lib():
    return load_library()


def engine_frames(lib, target: str):
    rig = load_rig(library=lib)
    t = resolve_target(target, lib)
    return list(Scheduler(rig, lib).frames(t.states, t.fps))


def export(lib, target, out: Path, **options) -> tuple[dict, bytes]:
    render(target, "gltf", out, options=options, library=lib, progress=False)
    return read_glb(out) if out.suffix == ".glb" else (None, None)


def test_timeline_plays_as_the_engine_in_an_independent_client(lib, tmp_path):
    doc, data = export(lib, "smile", tmp_path / "smile.glb")
    frames = engine_frames(lib, "smile")
    mesh = doc["meshes"][0]
    assert "AU12.L" in mesh["extras"]["targetNames"] and len(mesh["primitives"]) >= 6
    times = read_accessor_times(doc, data)
    assert len(times) == len(frames) and times[1] == pytest.approx(1 / 24, rel=1e-6)
    worst = max(np.abs(evaluate(doc, data, k) * 100 - f.vertices).max() for k, f in enumerate(frames))
    assert worst <= 0.01  # cm; smile is AU6 + AU12 (AU6's lower-lid share is the only non-linear part)


def read_accessor_times(doc, data):
    from gltf_reader import accessor

    return accessor(doc, data, doc["animations"][0]["samplers"][0]["input"])[:, 0]


def test_jaw_and_head_play_by_joints(lib, tmp_path):
    doc, data = export(lib, "yawn", tmp_path / "yawn.glb")
    frames = engine_frames(lib, "yawn")
    names = {doc["nodes"][c["target"]["node"]]["name"] for c in doc["animations"][0]["channels"]}
    assert "jaw_1.000" in names
    jaw_frames = [k for k, f in enumerate(frames) if f.rotations.get("jaw")]
    assert jaw_frames
    # The yawn closes the eyes (AU43, the non-linear lid): compare away from the lids' rows.
    skin = load_rig(library=lib).mesh.skin
    lids = np.zeros(len(frames[0].vertices), dtype=bool)
    lids[: skin.n_vertices] = (skin.row >= 10) & (skin.row <= 20)
    worst = max(np.abs(evaluate(doc, data, k) * 100 - frames[k].vertices)[~lids].max() for k in jaw_frames)
    assert worst <= 0.01


def test_expression_is_a_single_pose_in_cm(lib, tmp_path):
    doc, data = export(lib, "social_smile", tmp_path / "s.glb", units="cm")
    assert "animations" not in doc
    (frame,) = engine_frames(lib, "social_smile")
    assert np.abs(evaluate(doc, data) - frame.vertices).max() <= 1e-3


def test_rest_mode_and_metres(lib, tmp_path):
    doc, data = export(lib, "smile", tmp_path / "r.glb", mode="rest")
    assert "skins" not in doc and "targets" not in doc["meshes"][0]["primitives"][0]
    rest = load_rig(library=lib).mesh.rest
    assert np.abs(evaluate(doc, data) - rest * 0.01).max() < 1e-6


def test_gltf_with_bin_beside_it(lib, tmp_path):
    render("smile", "gltf", tmp_path, options={"format": "gltf"}, library=lib, progress=False)
    doc = json.loads((tmp_path / "smile.gltf").read_text())
    assert doc["buffers"][0]["uri"] == "smile.bin"
    assert (tmp_path / "smile.bin").stat().st_size == doc["buffers"][0]["byteLength"]


def test_arkit_names(lib, tmp_path):
    doc, data = export(lib, "happiness", tmp_path / "a.glb", names="arkit")
    names = doc["meshes"][0]["extras"]["targetNames"]
    assert len(names) == 52 and "mouthSmileLeft" in names and "cheekPuff" in names
    weights = dict(zip(names, doc["meshes"][0]["weights"]))
    assert weights["mouthSmileLeft"] > 0.5 and weights["cheekPuff"] == 0.0
    # A shape with no AU is an all-zero target that costs no bytes (an accessor with no buffer view).
    puff = doc["meshes"][0]["primitives"][0]["targets"][names.index("cheekPuff")]
    assert "bufferView" not in doc["accessors"][puff["POSITION"]] and "sparse" not in doc["accessors"][puff["POSITION"]]
    assert set(arkit52().unmapped) >= {"cheekPuff", "tongueOut", "jawForward", "jawLeft", "jawRight"}


def test_bad_out_suffix_writes_nothing(lib, tmp_path):
    with pytest.raises(FacsError, match="does not end in .glb"):
        render("smile", "gltf", tmp_path / "x.gltf", library=lib, progress=False)
    assert list(tmp_path.iterdir()) == []


def test_unknown_option_is_one_clear_line(lib, tmp_path):
    with pytest.raises(FacsError, match="--set unit: unknown option"):
        render("smile", "gltf", tmp_path, options={"unit": "m"}, library=lib, progress=False)


# -- the real clients --------------------------------------------------------------------------------
def _validate(files: list[Path]) -> list[dict]:
    env = dict(os.environ, NODE_PATH=str(VALIDATOR.parent))
    run = subprocess.run(["node", str(TOOLS / "validate_gltf.js"), *map(str, files)], capture_output=True, text=True, env=env, timeout=600)
    assert run.returncode == 0, run.stderr
    return [json.loads(line) for line in run.stdout.splitlines()]


@pytest.mark.slow
def test_khronos_validator_finds_nothing_in_any_shipped_target(lib, tmp_path):
    if shutil.which("node") is None or not VALIDATOR.is_dir():
        pytest.skip("the Khronos glTF-Validator is not installed (scripts/bootstrap.sh installs node and .tools/)")
    files = []
    for name in [*lib.expressions, *lib.timelines]:
        kind = "t" if name in lib.timelines else "e"
        out = tmp_path / f"{kind}_{name}.glb"
        render(name, "gltf", out, library=lib, progress=False)
        files.append(out)
    render("smile", "gltf", tmp_path / "g", options={"format": "gltf", "units": "cm"}, library=lib, progress=False)
    files.append(tmp_path / "g" / "smile.gltf")
    for opts, stem in (({"names": "arkit"}, "arkit"), ({"mode": "rest"}, "rest"), ({"mode": "pose"}, "pose")):
        render("yawn", "gltf", tmp_path / f"{stem}.glb", options=opts, library=lib, progress=False)
        files.append(tmp_path / f"{stem}.glb")
    reports = _validate(files)
    assert len(reports) == len(files)
    bad = [r for r in reports if r["numErrors"] or r["numWarnings"]]
    assert not bad, json.dumps(bad, indent=1)[:4000]


@pytest.mark.slow
def test_blender_imports_shape_keys_and_plays_the_engines_frames(lib, tmp_path):
    try:
        import importlib.util

        found = importlib.util.find_spec("bpy") is not None
    except (ImportError, ValueError):
        found = False
    if not found:
        pytest.skip("bpy is not installed (the [blender] extra; CPython 3.11 only)")
    from scipy.spatial import cKDTree

    out = tmp_path / "smile.glb"
    render("smile", "gltf", out, library=lib, progress=False)
    frames = engine_frames(lib, "smile")
    keys = [0, 6, 12, len(frames) - 1]
    npz = tmp_path / "blender.npz"
    shot = tmp_path / "blender_smile.png"  # docs/gallery/blender_smile.png is this picture
    run = subprocess.run([sys.executable, str(TOOLS / "blender_eval.py"), str(out), str(npz), "24", *map(str, keys), "--shot", str(shot)],
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr[-3000:]
    got = np.load(npz)
    doc, _ = read_glb(out)
    assert list(got["names"]) == doc["meshes"][0]["extras"]["targetNames"]
    rest = load_rig(library=lib).mesh.rest * 0.01
    dist, index = cKDTree(rest).query(got["rest"])  # Blender splits vertices along normals/uv seams
    assert dist.max() < 1e-6
    # Blender frame k is glTF time k / fps, the engine's frame k.
    worst = max(np.linalg.norm(got[f"frame_{k}"] * 100 - frames[k].vertices[index], axis=1).max() for k in keys)
    assert worst <= 0.01, worst
    # The render shows the head: skin-coloured pixels (red > green > blue) in the middle of the picture.
    img = got["shot"]  # (H, W, 3) 0..1 as Blender read the PNG back
    middle = img[img.shape[0] // 3 : 2 * img.shape[0] // 3, img.shape[1] // 3 : 2 * img.shape[1] // 3]
    skin = (middle[..., 0] > middle[..., 1] + 0.04) & (middle[..., 1] > middle[..., 2])
    assert skin.mean() > 0.5


def test_a_face_without_neck_exports_and_plays(tiny_library, tmp_path):
    """The tiny face (jaw, one eye, no neck; only its own library): joints and targets still match."""
    from facs_engine.rig import Rig

    out = tmp_path / "wave.glb"
    render("wave", "gltf", out, face="tiny", library=tiny_library, progress=False, options={"units": "cm"})
    doc, data = read_glb(out)
    assert not any(n["name"].startswith("neck") for n in doc["nodes"])
    rig = Rig(tiny_library.face("tiny"), tiny_library.action_units())
    t = resolve_target("wave", tiny_library)
    frames = list(Scheduler(rig, tiny_library).frames(t.states, t.fps))
    worst = max(np.abs(evaluate(doc, data, k) - f.vertices).max() for k, f in enumerate(frames))
    assert worst <= 1e-3
    # Most AU targets touch a part of the head: their deltas are sparse accessors.
    prim = doc["meshes"][0]["primitives"][0]
    assert any("sparse" in doc["accessors"][t["POSITION"]] for t in prim["targets"])
