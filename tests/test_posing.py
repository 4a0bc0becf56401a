"""Plans -> frames: the paper's interpolation of the clamped coefficients, frame 0 at t = 0, clamp reports."""

import numpy as np
import pytest

import facs_engine as fe
from facs_engine.intensity import AURef
from facs_engine.interpolation import steps
from facs_engine.models.expression import Timeline
from facs_engine.plan import plan_timeline
from facs_engine.plugins import Plugins
from facs_engine.posing import FramePoser, canonical
from facs_engine.rig import Rig

KINDS = Plugins(entry_points=False).actuator_kinds()


def timeline(**kw) -> Timeline:
    return Timeline.model_validate({"schema_version": 1, "timeline": "t", **kw})


@pytest.fixture(scope="module")
def shipped():
    lib = fe.load_library()
    return lib, fe.load_rig(library=lib)


@pytest.fixture
def tiny_rig(tiny_library):
    return Rig(tiny_library.face("tiny"), tiny_library.action_units(), KINDS)


def pose_timeline(rig, lib, **kw):
    return list(FramePoser(rig, lib).frames(plan_timeline(timeline(**kw), lib), 24))


def coefficients(frames) -> np.ndarray:
    return np.array([f.coefficients for f in frames], dtype=np.float64)


def assert_linear(values: np.ndarray, fractions: np.ndarray) -> None:
    """values (n + 1, ...) from the start over n frames at the given fractions: exactly start + s (end - start)."""
    start, end = values[0], values[-1]
    want = start + np.asarray(fractions).reshape((-1,) + (1,) * (values.ndim - 1)) * (end - start)
    np.testing.assert_allclose(values[1:], want, atol=2e-7)


def test_summed_eyelid_is_linear_although_clamped(shipped):
    lib, rig = shipped
    frames = pose_timeline(rig, lib, segments=[{"to": {"AU43": 1.0, "AU45": 1.0}, "over": 1.0}])
    k = rig.actuators.index("orbicularis_oculi_palpebral.L")
    c = coefficients(frames)[:, k]
    assert len(c) == 25 and c[-1] == -1.0  # AU43 + AU45 ask for -2: the end state is clamped to -1
    assert_linear(c, np.arange(1, 25) / 24)
    assert c[12] == pytest.approx(-0.5)  # clamping every frame would have reached -1 here
    assert frames[12].intensities == {"AU43": 0.5, "AU45": 0.5}  # manifests keep the interpolated AUs
    assert frames[0].clamped == () and "orbicularis_oculi_palpebral.L" in frames[1].clamped


def test_jaw_opens_linearly_to_its_limit(shipped):
    lib, rig = shipped
    frames = pose_timeline(rig, lib, segments=[{"to": {"AU26": 1.0, "AU27": 1.0}, "over": 1.0}])
    jaw = np.array([f.rotations["jaw"] for f in frames])
    assert jaw[-1] == rig.jaw.max_open_deg  # 14 + 28 degrees asked, 30 allowed
    assert_linear(jaw, np.arange(1, 25) / 24)
    assert jaw[18] < rig.jaw.max_open_deg


def test_pain_coefficients_are_linear(shipped):
    lib, rig = shipped
    frames = pose_timeline(rig, lib, segments=[{"to": "pain", "over": 1.0}])
    c = coefficients(frames)
    np.testing.assert_array_equal(c[-1], rig.solve(lib.expression_aus("pain"))[0])
    assert np.any(c[-1] != 0)
    assert_linear(c, np.arange(1, 25) / 24)


def test_frame_zero_is_the_start_state_at_time_zero(tiny_library, tiny_rig):
    frames = pose_timeline(tiny_rig, tiny_library, start="grin", segments=[{"to": {}, "over": 0.25}])
    assert len(frames) == 7 and [f.index for f in frames] == list(range(7))
    assert [f.time for f in frames] == pytest.approx([k / 24 for k in range(7)])
    grin = tiny_library.expression_aus("grin")
    np.testing.assert_array_equal(frames[0].vertices, tiny_rig.pose(grin).vertices)
    assert frames[0].intensities == canonical(grin)
    np.testing.assert_array_equal(frames[-1].vertices, tiny_rig.rest)


def test_eased_segment_follows_its_profile(tiny_library, tiny_rig):
    frames = pose_timeline(tiny_rig, tiny_library, segments=[{"to": "grin_open", "over": 0.5, "ease": "ease_in_out"}])
    assert_linear(coefficients(frames), steps(12, "ease_in_out"))
    assert_linear(np.array([f.rotations["jaw"] for f in frames]), steps(12, "ease_in_out"))


def test_clamps_count_the_frames_that_draw_on_a_clamped_key(tiny_library, tiny_rig):
    # cheek_puller: AU2 + L2 ask for 0.5 + 0.5 on the left, d = 0.5 -> the key is clamped on .L only.
    segments = [{"to": {"AU2": 1.0, "L2": 1.0}, "over": 0.25}, {"hold": 0.25}, {"to": {}, "over": 0.25}]
    poser = FramePoser(tiny_rig, tiny_library)
    frames = list(poser.frames(plan_timeline(timeline(segments=segments), tiny_library), 24))
    assert len(frames) == 19
    left = [k for k, f in enumerate(frames) if f.clamped == ("cheek_puller.L",)]
    assert left == list(range(1, 18))  # onset 1..6, hold 7..12, return 13..17; not the start or the end
    assert poser.clamps.frames == {"cheek_puller.L": 17} and poser.clamps.worst == {"cheek_puller.L": 1.0}
    k = tiny_rig.actuators.index("cheek_puller.L")
    assert_linear(coefficients(frames[:7])[:, k], np.arange(1, 7) / 6)
    assert "clamped cheek_puller.L in 17 of 19 frames" in poser.clamps.lines(tiny_rig, 19)[0]


def test_a_list_of_states_poses_each_state_by_itself(tiny_library, tiny_rig):
    poser = FramePoser(tiny_rig, tiny_library)
    states = [{AURef(2): 1.0, AURef(2, "L"): s} for s in (0.0, 0.5, 1.0)]
    frames = list(poser.frames(states, 24))
    assert [f.clamped for f in frames] == [(), ("cheek_puller.L",), ("cheek_puller.L",)]
    assert poser.clamps.frames == {"cheek_puller.L": 2}
    assert frames[1].time == pytest.approx(1 / 24)
    for state, f in zip(states, frames):
        np.testing.assert_array_equal(f.vertices, tiny_rig.pose(state).vertices)


def test_deterministic_bytes(tiny_library):
    runs = []
    for _ in range(2):
        rig = Rig(tiny_library.face("tiny"), tiny_library.action_units(), KINDS)
        plan = plan_timeline(tiny_library.timelines["wave"].model, tiny_library)
        runs.append(b"".join(f.vertices.tobytes() for f in FramePoser(rig, tiny_library).frames(plan, 24)))
    assert runs[0] == runs[1]


def test_canonical_names():
    assert canonical({AURef(12): 0.5, AURef(12, "L"): 0.25, AURef(6): 0.0}) == {"L12": 0.75, "R12": 0.5}
    assert canonical({AURef(12, "L"): 0.5, AURef(12, "R"): 0.5}) == {"AU12": 0.5}


def test_old_names_still_import():
    from facs_engine.models.expression import Apex, Event
    from facs_engine.scheduler import Scheduler, plan

    assert Scheduler is FramePoser and plan is plan_timeline and Apex is Event
