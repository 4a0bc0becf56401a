"""Background atomic writes: in order, listed only when whole, stopped at the first failure."""

from __future__ import annotations

import pytest

import facs_engine.atomic as atomic
from facs_engine.write_behind import WriteBehind


def test_writes_land_in_order_and_done_runs_after_each(tmp_path):
    done: list[str] = []
    w = WriteBehind(depth=2)
    for k in range(6):
        path = tmp_path / f"f{k}.txt"
        w.submit(path, [b"frame ", str(k).encode()], lambda k=k: done.append((k, (tmp_path / f"f{k}.txt").read_bytes())))
    w.drain()
    w.close()
    assert done == [(k, f"frame {k}".encode()) for k in range(6)]


def test_the_first_failure_stops_later_writes_and_is_raised(tmp_path, monkeypatch):
    (tmp_path / "f3.txt").write_bytes(b"old")
    real = atomic._write_chunks
    calls = {"n": 0}

    def failing(f, chunks):
        calls["n"] += 1
        if calls["n"] == 3:
            raise OSError(28, "No space left on device")
        return real(f, chunks)

    monkeypatch.setattr(atomic, "_write_chunks", failing)
    done: list[int] = []
    w = WriteBehind(depth=8)
    for k in range(5):
        w.submit(tmp_path / f"f{k}.txt", [b"new"], lambda k=k: done.append(k))
    with pytest.raises(OSError, match="No space"):
        w.drain()
    w.close()
    assert done == [0, 1]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f0.txt", "f1.txt", "f3.txt"]  # no temp files
    assert (tmp_path / "f3.txt").read_bytes() == b"old"  # after the failure: not written


def test_a_failure_surfaces_in_the_next_submit_once_the_queue_is_full(tmp_path, monkeypatch):
    def failing(f, chunks):
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(atomic, "_write_chunks", failing)
    w = WriteBehind(depth=1)
    w.submit(tmp_path / "a", [b"x"])
    with pytest.raises(OSError, match="Input/output"):
        w.submit(tmp_path / "b", [b"y"])
    w.close()  # the skipped write is not raised again
    assert list(tmp_path.iterdir()) == []


def test_a_future_chunk_is_waited_for_and_its_failure_fails_the_write(tmp_path):
    from concurrent.futures import Future

    text, broken = Future(), Future()
    w = WriteBehind(depth=4)
    w.submit(tmp_path / "a.txt", [b"v 1\n", text, b"f 1\n"])
    w.submit(tmp_path / "b.txt", [broken])
    w.submit(tmp_path / "c.txt", [b"later"])
    text.set_result(b"vn 0\n")
    broken.set_exception(ValueError("frame 1: normals hold NaN"))
    with pytest.raises(ValueError, match="normals hold NaN"):
        w.drain()
    w.close()
    assert (tmp_path / "a.txt").read_bytes() == b"v 1\nvn 0\nf 1\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]  # nothing of b, nor of the skipped c
