"""FrameFiles: padded names, stale frames after a shorter re-run, temp files of killed runs."""

from __future__ import annotations

from facs_engine.atomic import temp_name
from facs_engine.frame_files import FrameFiles, frame_width


def test_names_are_padded_to_the_sequence():
    assert frame_width(1) == frame_width(10000) == 4
    assert frame_width(10001) == 5
    files = FrameFiles("out", "frame_", "png", 24)
    assert files.name(7) == "frame_0007.png" and str(files.path(0)) == "out/frame_0000.png"
    assert files.is_frame("frame_00123.png") and not files.is_frame("frame_12.png") and not files.is_frame("frame_0001.obj")


def test_remove_stale_and_temp(tmp_path):
    files = FrameFiles(tmp_path, "f", "obj", 3)
    for name in ("f0000.obj", "f0001.obj", "f00009.obj", "g0001.obj", "f_notes.txt", "manifest.json"):
        (tmp_path / name).write_text("x")
    stray = [temp_name(tmp_path / n) for n in ("f0001.obj", "manifest.json", "old.skin.pc2", "g0001.obj", "x.pc2.txt")]
    for p in stray:
        p.write_text("half")
    removed = files.remove_temp(["manifest.json", "*.pc2"])
    assert sorted(p.name for p in removed) == sorted(p.name for p in stray[:3])
    assert stray[3].exists() and stray[4].exists()  # not files this sequence writes
    files.remove_stale(["f0000.obj"])
    assert sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith(".")) == [
        "f0000.obj", "f_notes.txt", "g0001.obj", "manifest.json"]
