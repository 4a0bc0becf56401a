"""Timelines -> per-frame intensities -> frames: counts, linear steps, eases, holds, apexes, clamps."""

import numpy as np
import pytest

from facs_engine.intensity import AURef
from facs_engine.interpolation import steps
from facs_engine.models.expression import Timeline
from facs_engine.rig import load_rig
from facs_engine.scheduler import Scheduler, canonical, plan


from facs_engine.plugins import Plugins

BUILTIN = Plugins(entry_points=False)


def timeline(**kw) -> Timeline:
    return Timeline.model_validate({"schema_version": 1, "timeline": "t", **kw})


def test_linear_steps_end_exactly():
    s = steps(24)
    assert len(s) == 24 and s[-1] == 1.0
    assert np.allclose(np.diff(s), 1 / 24)
    e = steps(10, "ease_in_out")
    assert e[-1] == 1.0 and np.all(np.diff(e) > 0)
    assert e[0] < 1 / 10  # slow start


def test_frame_count_is_t_times_fps(tiny_library):
    frames = plan(timeline(fps=24, segments=[{"to": "grin", "over": 1.0}]), tiny_library)
    assert len(frames) == 24
    frames = plan(timeline(fps=30, segments=[{"to": "grin", "over": 0.5}, {"hold": 1.0}]), tiny_library)
    assert len(frames) == 15 + 30


def test_paper_c_delta(tiny_library):
    # C_delta = (C_end - C_now) / (t * 24) each frame; the last frame is exactly C_end.
    frames = plan(timeline(segments=[{"to": {"AU1": 0.6}, "over": 0.5}]), tiny_library)
    values = [f[AURef(1)] for f in frames]
    assert len(values) == 12
    assert np.allclose(np.diff([0.0] + values), 0.6 / 12)
    assert values[-1] == 0.6


def test_goes_from_current_state(tiny_library):
    tl = timeline(start={"AU4": 1.0}, segments=[{"to": {"AU1": 1.0}, "over": 0.25}])
    frames = plan(tl, tiny_library)
    assert frames[-1][AURef(4)] == 0.0 and frames[-1][AURef(1)] == 1.0
    assert frames[2][AURef(4)] == pytest.approx(0.5)


def test_apex_returns_to_start(tiny_library):
    tl = timeline(segments=[{"event": {"AU1": 1.0}, "onset": 0.25, "apex": 0.5, "offset": 0.25}])
    frames = plan(tl, tiny_library)
    assert len(frames) == 6 + 12 + 6
    values = [f[AURef(1)] for f in frames]
    assert values[5:18] == [1.0] * 13 and values[-1] == 0.0


def test_expression_inheritance(tiny_library):
    aus = tiny_library.expression_aus("grin_open")
    assert aus == {AURef(1): 0.6, AURef(4): 0.2, AURef(26): 1.0}


def test_canonical_names():
    assert canonical({AURef(12): 0.5, AURef(12, "L"): 0.25, AURef(6): 0.0}) == {"L12": 0.75, "R12": 0.5}
    assert canonical({AURef(12, "L"): 0.5, AURef(12, "R"): 0.5}) == {"AU12": 0.5}


def test_frames_report_clamps(tiny_library):
    rig = load_rig("tiny", tiny_library, plugins=BUILTIN)
    sched = Scheduler(rig, tiny_library)
    states = [{AURef(2): 1.0, AURef(2, "L"): s} for s in (0.0, 0.5, 1.0)]
    frames = list(sched.frames(states, 24))
    assert [f.clamped for f in frames] == [(), ("cheek_puller.L",), ("cheek_puller.L",)]
    assert sched.clamps.frames == {"cheek_puller.L": 2}
    assert "clamped cheek_puller.L in 2 of 3 frames" in sched.clamps.lines(rig, 3)[0]
    assert frames[1].time == pytest.approx(2 / 24)


def test_deterministic_bytes(tiny_library):
    runs = []
    for _ in range(2):
        rig = load_rig("tiny", tiny_library, plugins=BUILTIN)
        states = plan(tiny_library.timelines["wave"].model, tiny_library)
        runs.append(b"".join(f.vertices.tobytes() for f in Scheduler(rig, tiny_library).frames(states, 24)))
    assert runs[0] == runs[1]
