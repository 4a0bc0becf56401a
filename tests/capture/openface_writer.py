"""Writes OpenFace 2.x FeatureExtraction CSVs from the wiki's "Output Format" column list (714 columns).

Used by the tests and by benchmarks/capture.py; the values are synthetic, the layout is OpenFace's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

AU_R = ["01", "02", "04", "05", "06", "07", "09", "10", "12", "14", "15", "17", "20", "23", "25", "26", "45"]
AU_C = AU_R[:-1] + ["28", "45"]


def header() -> list[str]:
    cols = ["frame", "face_id", "timestamp", "confidence", "success"]
    cols += [f"gaze_{e}_{a}" for e in (0, 1) for a in "xyz"] + ["gaze_angle_x", "gaze_angle_y"]
    cols += [f"eye_lmk_{a}_{i}" for a in ("x", "y", "X", "Y", "Z") for i in range(56)]
    cols += ["pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz"]
    cols += [f"{a}_{i}" for a in ("x", "y") for i in range(68)] + [f"{a}_{i}" for a in "XYZ" for i in range(68)]
    cols += ["p_scale", "p_rx", "p_ry", "p_rz", "p_tx", "p_ty"] + [f"p_{i}" for i in range(34)]
    cols += [f"AU{n}_r" for n in AU_R] + [f"AU{n}_c" for n in AU_C]
    return cols


def write_openface(
    path: Path,
    rows: int,
    *,
    fps: float = 30.0,
    jitter: float = 0.0,
    spaces: bool = True,
    seed: int = 0,
    columns: dict[str, np.ndarray] | None = None,
    failed: tuple[int, ...] = (),
    cells: dict[tuple[int, str], str] | None = None,
) -> Path:
    """An OpenFace CSV of ``rows`` frames; ``columns`` overrides whole columns (name -> (rows,) values),
    ``failed`` rows get success = 0 and confidence 0, ``cells`` puts raw text in single cells.
    ``spaces``: OpenFace's ", " separators (header and rows), else plain commas."""
    rng = np.random.default_rng(seed)
    names = header()
    data = rng.normal(size=(rows, len(names))).round(3)
    idx = {n: i for i, n in enumerate(names)}
    t = np.arange(rows) / fps + (rng.uniform(-jitter, jitter, rows) if jitter else 0.0)
    data[:, idx["frame"]] = np.arange(1, rows + 1)
    data[:, idx["face_id"]] = 0
    data[:, idx["timestamp"]] = np.round(t - t[0], 3)
    data[:, idx["confidence"]] = 0.98
    data[:, idx["success"]] = 1
    for n in AU_R:
        data[:, idx[f"AU{n}_r"]] = 0.0
    for n in AU_C:
        data[:, idx[f"AU{n}_c"]] = 0.0
    for k in ("pose_Rx", "pose_Ry", "pose_Rz", "gaze_angle_x", "gaze_angle_y"):
        data[:, idx[k]] = 0.0
    for k, v in (columns or {}).items():
        data[:, idx[k]] = v
    for r in failed:
        data[r, idx["success"]] = 0
        data[r, idx["confidence"]] = 0.0
    sep = ", " if spaces else ","
    text = [sep.join(names)]
    ints = {idx["frame"], idx["face_id"], idx["success"]}
    for r in range(rows):
        cells_r = [str(int(v)) if j in ints else f"{v:g}" for j, v in enumerate(data[r])]
        for (rr, name), raw in (cells or {}).items():
            if rr == r:
                cells_r[idx[name]] = raw
        text.append(sep.join(cells_r))
    path.write_text("\n".join(text) + "\n")
    return path
