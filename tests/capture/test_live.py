"""Live input over loopback: 1,000 datagrams with garbage among them, TCP JSON Lines, easing, and the
sender -> live render target round trip."""

from __future__ import annotations

import json
import socket
import threading
import time

import pytest

import facs_engine as fe
from facs_engine.capture import read_table, table_frames
from facs_engine.capture.live import LiveInput, LiveStream, parse_url
from facs_engine.capture.send import messages, send
from facs_engine.errors import FacsError
from facs_engine.intensity import AURef

KNOWN = set(range(1, 65)) - {3, 8, 19, 21}


def drain(live, want, timeout=5.0):
    end = time.monotonic() + timeout
    while live.counts.accepted + live.counts.ignored() < want and time.monotonic() < end:
        live.poll()
        time.sleep(0.001)


def test_thousand_datagrams_with_garbage():
    warnings = []
    garbage = [
        b"{not json",  # malformed
        b"x" * 9000,  # oversize
        json.dumps({"AU99": 3}).encode(),  # unknown AU only: ignored, not a neutral pose
        json.dumps({"AU12": 7}).encode(),  # out of range
        b"[1, 2, 3]",  # not an object
    ]
    with LiveInput("udp://127.0.0.1:0", KNOWN, warn=warnings.append, warn_every=3600) as live:
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sent_valid = 0
        for k in range(1000):
            if k % 5 == 4:
                data = garbage[(k // 5) % len(garbage)]
            else:
                data = json.dumps({"AU12": (k % 50) / 10, "AU6": 2.0, "Speed": 5}).encode()
                sent_valid += 1
                last = k
            out.sendto(data, live.address)
            if k % 50 == 49:
                drain(live, k + 1)
        drain(live, 1000)
        c = live.counts
        assert (c.accepted, c.oversize, c.malformed, c.unknown_au, c.out_of_range) == (800, 40, 80, 40, 40)
        assert live.target == {AURef(12): pytest.approx((last % 50) / 50), AURef(6): pytest.approx(0.4)}
        assert len(warnings) == 1 and "40 oversize" not in warnings[0]  # one warning, then rate-limited
        assert live.speed == 5.0


def test_easing_follows_speed():
    with LiveInput("udp://127.0.0.1:0", KNOWN) as live:
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        out.sendto(b'{"AU26": 5, "Speed": 10}', live.address)
        drain(live, 1)
        live.target, live.speed = {AURef(26): 1.0}, 10.0
        assert live.update(0.05)[AURef(26)] == pytest.approx(0.5)  # half the way at Speed * dt = 0.5
        assert live.update(0.05)[AURef(26)] == pytest.approx(0.75)
        live.speed = None
        assert live.update(0.01)[AURef(26)] == 1.0  # no Speed: at once


def test_generic_messages_keep_sides_and_letters():
    with LiveInput("udp://127.0.0.1:0", KNOWN) as live:
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        out.sendto(b'{"time": 0.5, "L12": 0.5, "AU6": "C"}', live.address)
        drain(live, 1)
        assert live.target == {AURef(12, "L"): 0.5, AURef(6): 0.6}


def test_tcp_json_lines():
    with LiveInput("tcp://127.0.0.1:0", KNOWN) as live:
        c = socket.create_connection(live.address)
        c.sendall(b'{"time": 0, "AU1": 0.25}\n{"time": 0.1, "AU1"')
        c.sendall(b': 0.5}\nnot json\n')
        drain(live, 3)
        c.close()
        assert live.counts.accepted == 2 and live.counts.malformed == 1
        assert live.target == {AURef(1): 0.5}


def test_urls_default_to_loopback_and_reject_nonsense():
    assert parse_url("udp://:5000").host == "127.0.0.1"
    assert parse_url("udp://0.0.0.0:5000").host == "0.0.0.0"  # another address only when named
    for bad in ("http://x:1", "udp://127.0.0.1", "udp://1.2.3.4:5?format=xml"):
        with pytest.raises(FacsError):
            parse_url(bad)


def test_zmq_without_pyzmq_is_one_clear_error(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "zmq", None)  # as if the [zmq] extra were not installed
    with pytest.raises(FacsError, match="pyzmq"):
        LiveInput("zmq://127.0.0.1:5999", KNOWN)


def test_stream_stops_when_the_input_goes_idle():
    with LiveInput("udp://127.0.0.1:0", KNOWN) as live:
        out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        out.sendto(b'{"AU12": 5}', live.address)
        states = list(LiveStream(live, fps=200.0, frames=0, idle_timeout=0.1))
        assert 5 <= len(states) <= 40 and states[0] == {AURef(12): 1.0}


@pytest.mark.slow
def test_sender_to_live_render_round_trip(tmp_path, library):
    p = tmp_path / "take.csv"
    p.write_text("time,AU12,AU6\n" + "".join(f"{k / 30:.5f},{k / 59:.4f},0.3\n" for k in range(60)))
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()
    url = f"udp://127.0.0.1:{port}"
    result = {}

    def render():
        result["r"] = fe.render(url, backend="obj", out=tmp_path / "live", fps=30, library=library, progress=False,
                                capture={"frames": 45, "idle_timeout": 5})  # fmt: skip

    th = threading.Thread(target=render)
    th.start()
    time.sleep(1.0)  # the receiver binds while the rig compiles
    frames = table_frames(read_table(p, {}, library), 30.0, {}, library)
    send(messages(frames), url, 30.0, realtime=True)
    th.join(20)
    m = json.loads((tmp_path / "live" / "manifest.json").read_text())
    assert m["frame_count"] == 45 and m["complete"]
    seen = [f["intensities"].get("AU12", 0.0) for f in m["frames"]]
    assert seen == sorted(seen) and seen[-1] > 0.6  # follows the ramp as it arrives
    assert all(f["intensities"].get("AU6") == pytest.approx(0.3) for f in m["frames"])
