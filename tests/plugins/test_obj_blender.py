"""Blender reads the OBJ sequence as the README says: objects per part, UVs, and the point cache plays.

Needs ``bpy`` (the ``[blender]`` extra); Blender runs in a subprocess (it owns its process: signal
handlers, its own Python modules). Facts checked here, for Blender 4.x/5.x's built-in OBJ importer with
its default settings: it splits by ``o`` (objects ``skin``, ``eyes``, ``teeth``); it keeps the file's
coordinates as the mesh's local coordinates and converts +Y up to Blender's +Z up with the object's
rotation (+90 degrees about X), so a Mesh Cache modifier with its default axes (no conversion) plays
the cache in the same local frame; it keeps each object's vertices in file order.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import facs_engine as fe

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(importlib.util.find_spec("bpy") is None, reason="bpy not installed (pip install -e '.[blender]')"),
]

CHECK = Path(__file__).with_name("blender_obj_check.py")
FRAMES = [0, 7, 15, 23]


def obj_positions(path: Path) -> np.ndarray:
    return np.array([[float(x) for x in line.split()[1:]] for line in path.read_text().splitlines() if line.startswith("v ")])


@pytest.mark.parametrize("cache", ["pc2", "mdd"])
def test_blender_imports_objects_and_plays_the_cache(tmp_path, cache):
    out = tmp_path / "yawn"
    fe.render("yawn", backend="obj", out=out, options={"cache": cache, "units": "m"}, progress=False)
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["complete"] and set(manifest["caches"]) == {"skin", "eyes", "teeth"}
    frames = [k for k in FRAMES if k < manifest["frame_count"]]
    subprocess.run([sys.executable, str(CHECK), str(out), *map(str, frames)], check=True, capture_output=True, timeout=300)
    report = json.loads((out / "blender.json").read_text())

    objects = report["objects"]
    assert sorted(objects) == ["eyes", "skin", "teeth"]
    for name, n in manifest["objects"].items():
        assert objects[name]["vertices"] == n
    assert objects["skin"]["uv_layers"] and {"skin", "lips"} <= set(objects["skin"]["materials"])
    # Y-up -> Z-up by the object's rotation: world = (x, -z, y); the mesh data stays as in the file.
    np.testing.assert_allclose(np.array(objects["skin"]["matrix_world"]), [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]], atol=1e-6)

    offsets = {}
    start = 0
    for name in manifest["objects"]:  # objects in file order; their vertices follow one another
        offsets[name] = slice(start, start + manifest["objects"][name])
        start += manifest["objects"][name]
    # The file's aligned v columns read as the engine reads them (Blender's float32 of the same text).
    first_file = obj_positions(out / manifest["frames"][0]["file"])
    for name, rows in offsets.items():
        read = np.load(out / f"blender_{name}_file.npy")
        np.testing.assert_allclose(read, first_file[rows], rtol=0, atol=1e-6)
    worst = 0.0
    for k in frames:
        engine = obj_positions(out / manifest["frames"][k]["file"])  # the engine's frame k, metres
        for name, rows in offsets.items():
            got = np.load(out / f"blender_{name}_{k}.npy")
            err = float(np.abs(got - engine[rows]).max())
            worst = max(worst, err)
            assert err < 2e-5, f"{name} frame {k}: Blender's cache differs from the engine by {err} m"
    # The cache really animates: the jaw opens between the first and the middle frame.
    first, mid = (np.load(out / f"blender_teeth_{k}.npy") for k in (frames[0], frames[2]))
    assert np.abs(mid - first).max() > 1e-3
    print(f"{cache}: max |Blender - engine| = {worst:.2e} m over frames {frames}")
