"""Timelines -> plans: frame 0 is the start state, each segment adds round(t * fps) frames, no repeats."""

import numpy as np
import pytest

from facs_engine.intensity import AURef
from facs_engine.models.expression import Timeline
from facs_engine.plan import Plan, plan_timeline


def timeline(**kw) -> Timeline:
    return Timeline.model_validate({"schema_version": 1, "timeline": "t", **kw})


def test_frame_count_is_one_start_frame_plus_t_times_fps(tiny_library):
    assert len(plan_timeline(timeline(fps=24, segments=[{"to": "grin", "over": 1.0}]), tiny_library)) == 1 + 24
    p = plan_timeline(timeline(fps=30, segments=[{"to": "grin", "over": 0.5}, {"hold": 1.0}]), tiny_library)
    assert len(p) == 1 + 15 + 30
    # --fps overrides the timeline's rate
    assert len(plan_timeline(timeline(fps=24, segments=[{"to": "grin", "over": 1.0}]), tiny_library, fps=12)) == 1 + 12


def test_frame_zero_is_the_start_state(tiny_library):
    p = plan_timeline(timeline(start={"AU4": 1.0}, segments=[{"to": {"AU1": 1.0}, "over": 0.25}]), tiny_library)
    assert p[0] == {AURef(4): 1.0}
    assert p[-1] == {AURef(1): 1.0, AURef(4): 0.0}
    assert p[3][AURef(4)] == pytest.approx(0.5)  # 3 of 6 frames


def test_paper_c_delta_on_intensities(tiny_library):
    # C_delta = (C_end - C_now) / (t * 24) each frame from the start state; the last frame is exactly C_end.
    p = plan_timeline(timeline(segments=[{"to": {"AU1": 0.6}, "over": 0.5}]), tiny_library)
    values = [f.get(AURef(1), 0.0) for f in p]
    assert len(values) == 13 and values[0] == 0.0 and values[-1] == 0.6
    assert np.allclose(np.diff(values), 0.6 / 12)


def test_segments_join_without_a_repeated_frame(tiny_library):
    tl = timeline(fps=8, segments=[{"to": {"AU1": 1.0}, "over": 0.25}, {"to": {"AU1": 0.0}, "over": 0.25}])
    assert [f[AURef(1)] for f in plan_timeline(tl, tiny_library) if f] == [0.5, 1.0, 0.5, 0.0]
    assert len(plan_timeline(tl, tiny_library)) == 5  # the neutral start has no AUs at all


def test_event_returns_to_start(tiny_library):
    tl = timeline(segments=[{"event": {"AU1": 1.0}, "onset": 0.25, "apex": 0.5, "offset": 0.25}])
    p = plan_timeline(tl, tiny_library)
    assert len(p) == 1 + 6 + 12 + 6
    values = [f.get(AURef(1), 0.0) for f in p]
    assert values[0] == 0.0 and values[6:19] == [1.0] * 13 and values[-1] == 0.0
    assert 0 < values[1] < 1 / 6  # eased by default


def test_plan_is_a_sequence_of_states():
    a, b = {AURef(1): 0.2}, {AURef(2): 0.4}
    p = Plan.of_states([a, b, {}])
    assert len(p) == 3 and list(p) == [a, b, {}] and p[-2] == b and p[1:] == [b, {}]
    assert p.key_states() == [a, a, b, b, {}, {}]
    with pytest.raises(IndexError):
        p[3]
    assert len(Plan.still(a)) == 1 and len(Plan([])) == 0


def test_expression_inheritance(tiny_library):
    aus = tiny_library.expression_aus("grin_open")
    assert aus == {AURef(1): 0.6, AURef(4): 0.2, AURef(26): 1.0}
