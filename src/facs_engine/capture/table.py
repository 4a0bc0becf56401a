"""A capture table: per-frame AU intensities and motion channels as read from a file, before resampling."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

from ..errors import Problem
from ..intensity import AURef

#: Motion channels a table may carry, in degrees with the engine's signs (CONVENTIONS.md, AU51-64):
#: head_yaw + toward the subject's left, head_pitch + up, head_roll + crown to the subject's left,
#: eyes_yaw + toward the subject's left, eyes_pitch + up.
MOTION_CHANNELS: tuple[str, ...] = ("head_yaw", "head_pitch", "head_roll", "eyes_yaw", "eyes_pitch")

TableFormat = Literal["auto", "openface", "pyfeat", "arkit", "generic"]


class CaptureOptions(BaseModel):
    """How a table becomes frames (``--capture KEY=VALUE`` on the command line)."""

    model_config = ConfigDict(extra="forbid")

    format: TableFormat = Field("auto", description="table format (auto: sniffed from the header)")
    resample: Literal["linear", "nearest"] = Field("linear", description="how samples become output frames")
    gaps: Literal["interpolate", "hold"] = Field(
        "interpolate", description="frames that failed (success = 0, low confidence, a bad cell): interpolate or hold"
    )
    min_confidence: float = Field(0.8, ge=0.0, le=1.0, description="OpenFace confidence / Py-Feat FaceScore gate")
    au_c: bool = Field(False, description="OpenFace: zero an AU_r whose AU_c presence is 0")
    smooth: Literal["none", "one_euro"] = Field("none", description="One-Euro filter on every channel")
    min_cutoff: float = Field(1.5, gt=0.0, description="One-Euro minimum cut-off frequency, Hz")
    beta: float = Field(0.5, ge=0.0, description="One-Euro speed coefficient")
    head: bool = Field(True, description="drive AU51-56 from the table's head pose")
    gaze: bool = Field(True, description="drive AU61-64 from the table's gaze")
    baseline: str = Field("median", description="neutral pose: 'median', 'first:N' (mean of N frames), 'frame:K' or 'none'")
    source_fps: float = Field(30.0, gt=0.0, le=1000.0, description="rate of a table without times (Py-Feat frames)")
    timecode_fps: float = Field(60.0, gt=0.0, le=1000.0, description="frame rate of Live Link Face timecodes")
    strict: bool = Field(False, description="stop at the first bad cell instead of gating its frame")

    @field_validator("baseline")
    @classmethod
    def _baseline(cls, v: str) -> str:
        kind, _, n = v.partition(":")
        if kind in ("median", "none") and not n:
            return v
        if kind in ("first", "frame") and n.isdigit() and (kind == "frame" or int(n) > 0):
            return v
        raise ValueError("write 'median', 'first:N', 'frame:K' or 'none'")


@dataclass
class TableReport:
    """What reading and gating did: counted, with the first few located problems."""

    rows: int = 0
    dropped: int = 0  # rows without a usable time (bad timestamp, wrong column count, out of order)
    gated: int = 0  # frames failed (success = 0, low confidence, bad cell), interpolated or held
    gap_mode: str = "interpolate"
    problems: list[Problem] = field(default_factory=list)
    problem_count: int = 0
    ignored_columns: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    #: problems kept in full; the rest are counted.
    KEEP = 5

    def add(self, problem: Problem) -> None:
        self.problem_count += 1
        if len(self.problems) < self.KEEP:
            self.problems.append(problem)

    def lines(self) -> list[str]:
        """One warning line per fact worth telling the user."""
        out = [str(p) for p in self.problems]
        if self.problem_count > len(self.problems):
            out.append(f"... and {self.problem_count - len(self.problems)} more problem(s)")
        if self.dropped:
            out.append(f"dropped {self.dropped} of {self.rows} row(s) without a usable time")
        if self.gated:
            verb = "interpolated" if self.gap_mode == "interpolate" else "held"
            out.append(f"{verb} {self.gated} of {self.rows - self.dropped} frame(s) that failed tracking or had bad cells")
        if self.ignored_columns:
            shown = ", ".join(self.ignored_columns[:8]) + (" ..." if len(self.ignored_columns) > 8 else "")
            out.append(f"ignored {len(self.ignored_columns)} column(s) with no AU in this library: {shown}")
        return out + self.notes


@dataclass
class CaptureTable:
    """Samples of one recording.

    times : (T,) float64 seconds, strictly increasing; refs : the AU of each column of ``aus``;
    aus : (T, A) float64 intensities 0..1; channels : name -> (T,) float64 degrees (``MOTION_CHANNELS``,
    already relative to the baseline); valid : (T,) bool, False where tracking failed or a cell was bad.
    """

    path: str
    format: str
    times: np.ndarray
    refs: tuple[AURef, ...]
    aus: np.ndarray
    channels: dict[str, np.ndarray]
    valid: np.ndarray
    report: TableReport

    @property
    def native_fps(self) -> float:
        """The recording's mean rate, samples per second over its span (30 for a one-sample table).

        The mean, not 1 / the median interval: OpenFace's timestamps are rounded to 1 ms (33 ms at 30 fps)."""
        span = float(self.times[-1] - self.times[0]) if len(self.times) else 0.0
        if span <= 0.0:
            return 30.0
        return float(round((len(self.times) - 1) / span, 3))
