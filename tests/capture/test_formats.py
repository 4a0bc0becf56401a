"""Py-Feat, ARKit (Live Link Face), generic CSV / JSON Lines, and format sniffing."""

from __future__ import annotations

import json

import numpy as np
import pytest

from facs_engine.capture import read_table, sniff, table_frames
from facs_engine.errors import DataError, FacsError
from facs_engine.intensity import AURef
from facs_engine.mappings import ARKIT52


def test_pyfeat_fex_csv(tmp_path, library):
    p = tmp_path / "fex.csv"
    rows = ["frame,FaceRectX,FaceRectY,FaceRectWidth,FaceRectHeight,FaceScore,Pitch,Roll,Yaw,AU01,AU12,AU99,anger"]
    rows += [f"{k},1,2,3,4,{0.99 if k != 2 else 0.3},0,0,0,0.1,{0.2 * k},0.5,0.1" for k in range(5)]
    rows += ["5,,,,,,,,,,,,"]  # no face found: empty cells
    p.write_text("\n".join(rows) + "\n")
    t = read_table(p, {}, library)
    assert t.format == "pyfeat" and t.refs == (AURef(1), AURef(12))
    np.testing.assert_allclose(t.times, np.arange(6) / 30.0)
    assert t.report.gated == 2  # low FaceScore, and the empty row
    assert t.report.ignored_columns == ["AU99"]
    f = table_frames(t, 30.0, {}, library)
    assert f.states[2][AURef(12)] == pytest.approx(0.4, abs=1e-6)  # interpolated between 0.2 and 0.6


def live_link_csv(path, rows=4):
    names = [n[0].upper() + n[1:] for n in ARKIT52]
    head = ["Timecode", "BlendShapeCount", *names, "HeadYaw", "HeadPitch", "HeadRoll"]
    lines = [",".join(head)]
    for k in range(rows):
        vals = dict.fromkeys(names, 0.0)
        vals["EyeBlinkLeft"] = 0.25 * k
        vals["MouthSmileRight"] = 0.5
        vals["MouthRollLower"] = vals["MouthRollUpper"] = 0.8
        vals["TongueOut"] = 1.0
        lines.append(",".join([f"10:00:00:{k:02d}.000", "61", *[str(vals[n]) for n in names], "0.1", "0", "0"]))
    path.write_text("\n".join(lines) + "\n")
    return path


def test_arkit_live_link_face(tmp_path, library):
    t = read_table(live_link_csv(tmp_path / "llf.csv"), {"timecode_fps": 60}, library)
    assert t.format == "arkit"
    np.testing.assert_allclose(t.times, np.arange(4) / 60 + 36000)
    col = lambda ref: t.aus[:, t.refs.index(ref)]  # noqa: E731
    np.testing.assert_allclose(col(AURef(45, "L")), [0, 0.25, 0.5, 0.75])  # subject's left eye: L
    np.testing.assert_allclose(col(AURef(12, "R")), 0.5)
    np.testing.assert_allclose(col(AURef(28)), 0.8)  # two half-weight shapes sum
    assert any("tongueOut" in n for n in t.report.notes)
    f = table_frames(t, 60.0, {}, library)
    assert f.times[0] == 0.0 and len(f.states) == 4


def test_generic_csv_letters_and_sides(tmp_path, library):
    p = tmp_path / "g.csv"
    p.write_text("time,AU12,L6,R6\n0,0,0,0\n0.5,C,B,0.1\n1.0,1,A,0.2\n")
    t = read_table(p, {}, library)
    assert t.format == "generic" and t.refs == (AURef(12), AURef(6, "L"), AURef(6, "R"))
    np.testing.assert_allclose(t.aus[1], [0.6, 0.4, 0.1])


def test_generic_out_of_range_is_located_and_gated(tmp_path, library):
    p = tmp_path / "g.csv"
    p.write_text("time,AU12\n0,0\n0.1,3.5\n0.2,0.2\n")
    t = read_table(p, {}, library)
    assert t.report.gated == 1
    assert str(t.report.problems[0]) == f"{p}:3:1: column 'AU12': intensity 3.5 is outside 0..1"


def test_generic_json_lines(tmp_path, library):
    p = tmp_path / "g.jsonl"
    p.write_text("\n".join(json.dumps(r) for r in [{"time": 0, "AU1": 0.2}, {"time": 0.1, "AU1": "E", "L12": 0.5}, {"time": 0.2, "AU1": [1]}]) + "\n")
    t = read_table(p, {}, library)
    assert t.format == "generic" and set(t.refs) == {AURef(1), AURef(12, "L")}
    j = t.refs.index(AURef(1))
    assert t.aus[1, j] == 1.0 and t.report.gated == 1
    assert str(t.report.problems[0]) == f"{p}:3:1: column 'AU1': not a number ([1])"


def test_json_array(tmp_path, library):
    p = tmp_path / "g.json"
    p.write_text(json.dumps({"frames": [{"time": 0, "AU26": 0.5}, {"time": 1, "AU26": 1}]}))
    t = read_table(p, {}, library)
    assert t.aus[:, 0].tolist() == [0.5, 1.0]


def test_unknown_table_and_explicit_format(tmp_path, library):
    p = tmp_path / "x.csv"
    p.write_text("a,b\n1,2\n")
    with pytest.raises(DataError, match="not a table this engine reads"):
        read_table(p, {}, library)
    with pytest.raises(DataError, match="no 'time' column"):
        read_table(p, {"format": "generic"}, library)


def test_ambiguous_header_asks_for_the_format():
    with pytest.raises(FacsError, match="--table-format"):
        sniff(["time", "timestamp", "AU01_r", "AU12"])
    assert sniff(["time", "AU12"]) == "generic"


def test_empty_and_missing_files(tmp_path, library):
    (tmp_path / "e.csv").write_text("\n")
    with pytest.raises(DataError, match="empty file"):
        read_table(tmp_path / "e.csv", {}, library)
    with pytest.raises(FacsError, match="no such file"):
        read_table(tmp_path / "nope.csv", {}, library)
    with pytest.raises(FacsError, match="--capture baseline"):
        read_table(tmp_path / "e.csv", {"baseline": "mean"}, library)
