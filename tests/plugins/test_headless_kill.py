"""kill -9 a headless render at random moments: every PNG and MP4 left is whole, the manifest is true.

As test_obj_kill.py for the obj back end: each trial renders into the same folder and is killed at a
random moment; after each, every ``frame_*.png`` decodes, an MP4 is there only whole (it is renamed
into place at the end), and a manifest that says ``complete: true`` lists exactly the frames there.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from facs_engine.atomic import is_temp_name

sys.path.insert(0, str(Path(__file__).parent))
from kill_trials import kill_trials  # noqa: E402

pytestmark = [pytest.mark.slow, pytest.mark.gl]

CHILD = Path(__file__).with_name("headless_kill_child.py")
TRIALS = 20


def start(out: Path, name: str, count: int, seed: int) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, str(CHILD), str(out), name, str(count), str(seed)], stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline().strip()
    if line != "ready":
        proc.kill()
        pytest.skip(f"no headless GL here (child said {line!r})")
    return proc


def check_folder(out: Path) -> dict:
    from PIL import Image

    frames = sorted(p.name for p in out.glob("frame_*.png"))
    for name in frames:
        with Image.open(out / name) as im:
            im.load()  # raises on a partial file
            assert im.size == (160, 120)
    for mp4 in out.glob("*.mp4"):
        assert mp4.read_bytes()[4:8] == b"ftyp" and mp4.stat().st_size > 1000, mp4
    m = json.loads((out / "manifest.json").read_text())
    if m["complete"]:
        assert m["frames"] == frames and m["frame_count"] == len(frames)
        assert (out / m["mp4"]).is_file()
    else:
        assert "error" in m
    return m


def test_kill_minus_9_at_random_moments(tmp_path):
    out = tmp_path / "seq"
    proc = start(out, "first", 40, 0)
    t0 = time.perf_counter()
    assert proc.stdout.readline().strip() == "done"
    span = time.perf_counter() - t0
    assert proc.wait(timeout=120) == 0
    assert check_folder(out)["complete"]
    outcomes = kill_trials(out, start, check_folder, span, TRIALS, (28, 40), 7)
    proc = start(out, "last", 28, 99)
    assert proc.stdout.readline().strip() == "done"
    assert proc.wait(timeout=120) == 0
    m = check_folder(out)
    assert m["complete"] and m["name"] == "last" and m["frame_count"] == 28
    assert not [p.name for p in out.iterdir() if is_temp_name(p.name)]
    print(f"kill -9 trials: {TRIALS}, {outcomes}; files left broken: 0")
