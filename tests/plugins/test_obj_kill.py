"""kill -9 an obj render at random moments: every file left is whole and the manifest tells the truth.

Each trial renders into the same folder (holding whatever earlier, killed or complete, trials left),
with a new sequence name and alternating frame counts, and is killed at a random moment of its
writing. After each kill: every frame OBJ and point cache in the folder is whole, the manifest is
valid JSON, and where it says ``complete: true`` it describes exactly the files there (this trial's
name in every listed frame, no other frame of the prefix, caches with every frame). A final
uninterrupted run leaves no temp file and a complete manifest.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from facs_engine.atomic import is_temp_name
from facs_engine.face_mesh import build_face_mesh
from facs_engine.formats.pc2 import read_pc2
from facs_engine.models.face import FaceRig

from conftest import tiny_face_dict
from kill_trials import kill_trials

pytestmark = pytest.mark.slow

CHILD = Path(__file__).with_name("obj_kill_child.py")
TRIALS = 20


def start(out: Path, name: str, count: int, seed: int) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, str(CHILD), str(out), name, str(count), str(seed)], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    return proc


def check_folder(out: Path, nv: int, nt: int) -> dict:
    """Assert every file is whole and the manifest is true; returns the manifest."""
    frames = sorted(p for p in out.glob("frame_*.obj"))
    for p in frames:
        data = p.read_bytes()
        assert data.endswith(b"\n"), p
        lines = data.split(b"\n")
        assert sum(1 for x in lines if x.startswith(b"v ")) == nv, p
        assert sum(1 for x in lines if x.startswith(b"vn ")) == nv, p
        assert sum(1 for x in lines if x.startswith(b"f ")) == nt, p
    caches = {p.name: read_pc2(p)[0].shape for p in out.glob("*.pc2")}  # raises on a partial cache
    m = json.loads((out / "manifest.json").read_text())
    if m["complete"]:
        listed = [f["file"] for f in m["frames"]]
        assert listed == [p.name for p in frames] and len(listed) == m["frame_count"]
        for f in listed:
            assert f'"{m["name"]}"'.encode() in (out / f).read_bytes()[:200], f"{f} is not from run {m['name']}"
        for obj, file in m["caches"].items():
            assert caches[file][0] == m["frame_count"] and caches[file][1] == m["objects"][obj]
    else:
        assert "error" in m
    return m


def test_kill_minus_9_at_random_moments(tmp_path):
    mesh = build_face_mesh(FaceRig.model_validate(tiny_face_dict(40, 30)))  # the child's mesh
    nv, nt = len(mesh.rest), len(mesh.triangles)
    out = tmp_path / "seq"
    proc = start(out, "first", 30, 0)
    t0 = time.perf_counter()
    assert proc.stdout.readline().strip() == "done"
    span = time.perf_counter() - t0  # writing time of one run: from "ready" to "done"
    assert proc.wait(timeout=120) == 0
    assert check_folder(out, nv, nt)["complete"]

    outcomes = kill_trials(out, start, lambda o: check_folder(o, nv, nt), span, TRIALS, (22, 30), 12)

    proc = start(out, "last", 22, 99)
    assert proc.wait(timeout=120) == 0
    m = check_folder(out, nv, nt)
    assert m["complete"] and m["name"] == "last" and m["frame_count"] == 22
    assert not [p.name for p in out.iterdir() if is_temp_name(p.name)]
    print(f"kill -9 trials: {TRIALS}, {outcomes}; files left broken: 0")
