"""OpenFace 2.x CSVs written from the format's documentation: both header styles, failed frames, jitter,
located errors, and the head/gaze signs of the camera -> head conversion."""

from __future__ import annotations

import numpy as np
import pytest

from facs_engine.capture import read_table, table_frames
from facs_engine.errors import DataError
from facs_engine.intensity import AURef

from .openface_writer import write_openface


def frames_of(path, library, fps=30.0, **options):
    return table_frames(read_table(path, options, library), fps, options, library)


@pytest.mark.parametrize("spaces", [True, False], ids=["openface-spaces", "plain-commas"])
def test_both_header_styles_read_the_same(tmp_path, library, spaces):
    n = 60
    au12 = np.linspace(0.0, 5.0, n).round(2)
    p = write_openface(tmp_path / "a.csv", n, spaces=spaces, columns={"AU12_r": au12, "AU04_r": np.full(n, 2.5)})
    t = read_table(p, {}, library)
    assert t.format == "openface"
    assert AURef(12) in t.refs and AURef(28) not in t.refs  # AU28 has only _c: no intensity
    j = t.refs.index(AURef(12))
    np.testing.assert_allclose(t.aus[:, j], au12 / 5.0)
    np.testing.assert_allclose(t.aus[:, t.refs.index(AURef(4))], 0.5)
    assert t.valid.all() and t.report.lines() == [] or all("baseline" in x for x in t.report.lines())


def test_jittered_timestamps_resample_to_the_output_rate(tmp_path, library):
    n = 301  # 10 s at 30 fps
    ramp = np.linspace(0.0, 5.0, n)
    p = write_openface(tmp_path / "j.csv", n, jitter=0.006, columns={"AU12_r": ramp}, seed=3)
    t = read_table(p, {}, library)
    f = table_frames(t, 24.0, {}, library)
    assert len(f.states) == int(np.floor(t.times[-1] * 24 + 1e-6)) + 1
    np.testing.assert_allclose(np.diff(f.times), 1 / 24)
    au12 = np.array([s.get(AURef(12), 0.0) for s in f.states])
    assert np.all(np.diff(au12) >= -1e-6)  # a ramp stays a ramp through jitter
    assert au12[-1] == pytest.approx(1.0, abs=0.02)
    assert t.native_fps == pytest.approx(30.0, rel=0.01)


@pytest.mark.parametrize("gaps", ["interpolate", "hold"])
def test_success_zero_frames_are_gated_and_counted(tmp_path, library, gaps):
    n = 30
    au = np.linspace(0, 5, n)
    au[10:13] = 5.0  # garbage in the failed frames must not show
    p = write_openface(tmp_path / "s.csv", n, columns={"AU12_r": au}, failed=(10, 11, 12))
    f = frames_of(p, library, gaps=gaps)
    t = read_table(p, {"gaps": gaps}, library)
    assert t.report.gated == 3
    assert any(f"{'interpolated' if gaps == 'interpolate' else 'held'} 3 of 30" in w for w in f.warnings)
    got = [f.states[k].get(AURef(12), 0.0) for k in range(9, 14)]
    want = au[[9, 10, 11, 12, 13]] / 5
    if gaps == "interpolate":
        want[1:4] = np.interp([10, 11, 12], [9, 13], [want[0], want[4]])
    else:
        want[1:4] = want[0]
    np.testing.assert_allclose(got, want, atol=1e-3)  # OpenFace rounds timestamps to 1 ms


def test_low_confidence_is_gated(tmp_path, library):
    p = write_openface(tmp_path / "c.csv", 10, columns={"confidence": np.r_[np.full(5, 0.9), np.full(5, 0.5)]})
    assert read_table(p, {}, library).report.gated == 5
    assert read_table(p, {"min_confidence": 0.4}, library).report.gated == 0


def test_a_bad_cell_is_located_and_its_frame_gated_not_the_file(tmp_path, library):
    n = 2000
    p = write_openface(tmp_path / "b.csv", n, spaces=False, cells={(1500, "AU01_r"): "abc"})
    t = read_table(p, {}, library)
    assert len(t.times) == n and t.report.gated == 1
    line = p.read_text().splitlines()[1501]
    col = line.index("abc") + 1
    assert str(t.report.problems[0]) == f"{p}:1502:{col}: column 'AU01_r': not a number ('abc')"
    with pytest.raises(DataError) as exc:
        read_table(p, {"strict": True}, library)
    assert "1502" in str(exc.value)


def test_short_rows_and_time_going_back_are_dropped_and_counted(tmp_path, library):
    p = write_openface(tmp_path / "r.csv", 20, spaces=False)
    lines = p.read_text().splitlines()
    lines[5] = ",".join(lines[5].split(",")[:100])  # a truncated row (a crashed writer)
    lines[8] = lines[8].replace(",0.233,", ",0.1,", 1)  # timestamp of row 7 (0.233 s) goes back
    p.write_text("\n".join(lines) + "\n")
    t = read_table(p, {}, library)
    assert t.report.dropped == 2 and len(t.times) == 18
    text = "\n".join(t.report.lines())
    assert f"{p}:6:1: 100 cell(s), the header has 714: row dropped" in text
    assert "dropped 2 of 20 row(s)" in text


def test_au_c_gating_is_optional(tmp_path, library):
    n = 10
    p = write_openface(tmp_path / "ac.csv", n, columns={"AU12_r": np.full(n, 2.0), "AU12_c": np.r_[np.zeros(5), np.ones(5)]})
    j = lambda t: t.refs.index(AURef(12))  # noqa: E731
    t = read_table(p, {}, library)
    assert t.aus[:, j(t)].tolist() == [0.4] * n
    t = read_table(p, {"au_c": True}, library)
    assert t.aus[:, j(t)].tolist() == [0.0] * 5 + [0.4] * 5


# -- signs ------------------------------------------------------------------------------------------
def posed(tmp_path, library, **cols):
    """One still frame with ``cols`` (radians) after 5 neutral frames, baseline = the first 5."""
    n = 10
    values = {k: np.r_[np.zeros(5), np.full(5, v)] for k, v in cols.items()}
    p = write_openface(tmp_path / "pose.csv", n, columns=values)
    f = frames_of(p, library, baseline="first:5")
    return f.states[-1]


@pytest.mark.parametrize(
    "cols, au, deg",
    [
        # The subject turns toward their left: the face's normal (0, 0, -1) in camera axes swings to
        # the image's right (+X), which is Ry < 0. AU51 = head turn left (35 deg at 1).
        ({"pose_Ry": -np.radians(14.0)}, 51, 14.0 / 35),
        ({"pose_Ry": np.radians(14.0)}, 52, 14.0 / 35),
        # Face turns up: the normal goes to -Y (image up), Rx < 0. AU53 (20 deg).
        ({"pose_Rx": -np.radians(10.0)}, 53, 10.0 / 20),
        ({"pose_Rx": np.radians(10.0)}, 54, 10.0 / 20),
        # Crown toward the subject's left = image right: the head's up (0, -1, 0) swings to +X, Rz > 0. AU55.
        ({"pose_Rz": np.radians(8.0)}, 55, 8.0 / 20),
        ({"pose_Rz": -np.radians(8.0)}, 56, 8.0 / 20),
        # Eyes toward the subject's left (image right, gaze x > 0): AU61 (25 deg); up (gaze y < 0): AU63.
        ({"gaze_angle_x": np.radians(10.0)}, 61, 10.0 / 25),
        ({"gaze_angle_x": -np.radians(10.0)}, 62, 10.0 / 25),
        ({"gaze_angle_y": -np.radians(6.0)}, 63, 6.0 / 20),
        ({"gaze_angle_y": np.radians(6.0)}, 64, 6.0 / 20),
    ],
)
def test_head_and_gaze_signs(tmp_path, library, cols, au, deg):
    state = posed(tmp_path, library, **cols)
    group = range(51, 57) if au <= 56 else range(61, 65)  # (a head turn also turns the eyes: see below)
    motion = {r.number: v for r, v in state.items() if r.number in group}
    assert motion == {au: pytest.approx(deg, abs=2e-3)}


def test_eyes_fixed_on_the_camera_turn_against_the_head(tmp_path, library):
    # The head turns 14 deg to the subject's left while the gaze stays on the camera (world angle 0):
    # in the head the eyes turn 14 deg to the subject's right (AU62).
    state = posed(tmp_path, library, pose_Ry=-np.radians(14.0))
    assert state[AURef(51)] == pytest.approx(14 / 35, abs=1e-3)
    assert state[AURef(62)] == pytest.approx(14 / 25, abs=1e-3)


@pytest.mark.parametrize("baseline", ["first:5", "frame:7", "median", "none"])
def test_baselines(tmp_path, library, baseline):
    # The subject sits turned 8 deg to their left (Ry < 0) for most of the take, 0 deg for the last 3 frames.
    n = 10
    ry = np.r_[np.full(7, -np.radians(8.0)), np.zeros(3)]
    p = write_openface(tmp_path / "b.csv", n, columns={"pose_Ry": ry})
    t = read_table(p, {"baseline": baseline}, library)
    # frames 0..6 relative to the baseline; frame:7 is the 0 deg frame, so the turned frames read +8 there.
    first = t.channels["head_yaw"][0]
    assert first == pytest.approx({"first:5": 0.0, "frame:7": 8.0, "median": 0.0, "none": 8.0}[baseline], abs=1e-3)
    assert t.channels["head_yaw"][-1] == pytest.approx(first - 8.0, abs=1e-3)


def test_no_pose_columns_use_head_off(tmp_path, library):
    p = write_openface(tmp_path / "h.csv", 10, columns={"pose_Ry": np.full(10, 0.3)})
    t = read_table(p, {"head": False, "gaze": False, "baseline": "none"}, library)
    assert t.channels == {}
