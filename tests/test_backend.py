"""The back-end lifecycle: start, every frame, then finish exactly once, also after a failure."""

from pathlib import Path

import pytest

from facs_engine.backend import Backend, run_backend


class Events(Backend):
    name = "events"

    def __init__(self, fail_in: str = ""):
        super().__init__(Backend.Options(), Path("never-written"))
        self.fail_in, self.events = fail_in, []

    def start(self, info):
        self.events.append("start")
        if self.fail_in == "start":
            raise OSError("no encoder")

    def frame(self, frame):
        self.events.append(("frame", frame))
        if self.fail_in == "frame" and frame == 1:
            raise RuntimeError("disk full")

    def finish(self, error):
        self.events.append(("finish", error))


def test_every_frame_then_finish_once():
    b = Events()
    assert run_backend(b, None, iter([0, 1, 2])) == 3
    assert b.events == ["start", ("frame", 0), ("frame", 1), ("frame", 2), ("finish", None)]


def test_a_failed_start_still_finishes_with_its_error():
    b = Events("start")
    frames = iter([0, 1])
    with pytest.raises(OSError, match="no encoder"):
        run_backend(b, None, frames)
    assert b.events[0] == "start" and len(b.events) == 2
    assert b.events[1][0] == "finish" and isinstance(b.events[1][1], OSError)
    assert next(frames) == 0  # no frame was asked for


@pytest.mark.parametrize("where", ["frame", "producer"])
def test_a_failed_frame_or_producer_finishes_with_its_error(where):
    def produce():
        yield 0
        yield 1
        if where == "producer":
            raise ValueError("unknown AU")
        yield 2

    b = Events("frame" if where == "frame" else "")
    with pytest.raises((RuntimeError, ValueError)):
        run_backend(b, None, produce())
    finish = [e for e in b.events if e[0] == "finish"]
    assert len(finish) == 1 and isinstance(finish[0][1], RuntimeError if where == "frame" else ValueError)
    assert ("frame", 2) not in b.events
