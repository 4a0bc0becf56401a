"""Tables rendered through the obj back end: the manifest's intensities are the table's."""

from __future__ import annotations

import json

import numpy as np
import pytest

import facs_engine as fe
from facs_engine.cli import main

from .openface_writer import write_openface


def manifest(out):
    return json.loads((out / "manifest.json").read_text())


def test_generic_table_round_trip(tmp_path, library):
    p = tmp_path / "take.csv"
    rows = ["time,AU12,L6,AU26"] + [f"{k / 24:.6f},{k / 10:.3f},{0.05 * k:.3f},{0.3 if k > 4 else 0}" for k in range(11)]
    p.write_text("\n".join(rows) + "\n")
    result = fe.render(str(p), backend="obj", out=tmp_path / "out", fps=24, library=library, progress=False)
    m = manifest(tmp_path / "out")
    assert result.target.kind == "table" and m["frame_count"] == 11 and m["name"] == "take"
    for k, frame in enumerate(m["frames"]):
        want = {"AU12": k / 10, "L6": 0.05 * k, "AU26": 0.3 if k > 4 else 0.0}
        want = {key: v for key, v in want.items() if v}
        assert frame["intensities"] == pytest.approx(want, abs=1e-5), k  # times written to 1 us


def test_openface_csv_from_the_command_line(tmp_path, capsys):
    n = 90
    ry = np.r_[np.zeros(30), -np.radians(np.linspace(0, 20, 60))]
    p = write_openface(
        tmp_path / "person.csv", n, jitter=0.003, failed=(40,), columns={"AU12_r": np.linspace(0, 4, n), "pose_Ry": ry}
    )
    out = tmp_path / "out"
    rc = main(["render", str(p), "--out", str(out), "--fps", "30", "--quiet", "--capture", "baseline=first:30"])
    assert rc == 0
    err = capsys.readouterr().err
    assert "interpolated 1 of 90 frame(s)" in err
    m = manifest(out)
    last = m["frames"][-1]["intensities"]
    assert last["AU12"] == pytest.approx(0.8, abs=0.02)
    assert last["AU51"] == pytest.approx(20 / 35, abs=0.02)  # turned toward the subject's left
    assert "AU51" not in m["frames"][10]["intensities"]


def test_bad_capture_option_writes_nothing(tmp_path, capsys):
    p = tmp_path / "t.csv"
    p.write_text("time,AU12\n0,0.5\n")
    rc = main(["render", str(p), "--out", str(tmp_path / "o"), "--capture", "smooth=kalman"])
    assert rc == 2 and not (tmp_path / "o").exists()
    assert "--capture smooth" in capsys.readouterr().err


def test_table_format_option(tmp_path):
    p = tmp_path / "both.csv"
    p.write_text("time,timestamp,AU01_r,AU12\n0,0,5,0.5\n0.1,0.1,5,0.5\n")
    assert main(["render", str(p), "--out", str(tmp_path / "x"), "--quiet"]) == 2
    assert main(["render", str(p), "--out", str(tmp_path / "g"), "--quiet", "--table-format", "generic"]) == 0
    assert manifest(tmp_path / "g")["frames"][0]["intensities"] == {"AU12": 0.5}
