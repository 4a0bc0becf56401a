"""Replay a table as live messages (``facs-engine send table.csv udp://127.0.0.1:5000 --realtime``)."""

from __future__ import annotations

import json
import socket
import time

from ..errors import FacsError
from ..scheduler import canonical
from . import TableFrames
from .live import parse_url


def messages(frames: TableFrames, fmt: str = "generic", speed: float | None = None) -> list[bytes]:
    """One JSON message per frame. generic: ``{"time": t, "AU12": 0.6, "L6": 0.2}`` (sides kept);
    openfacs: ``{"AU12": 3.0, ..., "Speed": s}`` on 0-5 (one-sided AUs become the mean of the sides)."""
    out = []
    for t, state in zip(frames.times, frames.states):
        if fmt == "openfacs":
            both: dict[int, float] = {}
            for ref, v in state.items():
                both[ref.number] = both.get(ref.number, 0.0) + (v if not ref.side else v / 2)
            msg: dict = {f"AU{n}": round(min(v, 1.0) * 5.0, 4) for n, v in sorted(both.items())}
            if speed:
                msg["Speed"] = speed
        else:
            msg = {"time": round(float(t), 6), **canonical(state)}
        out.append(json.dumps(msg, separators=(",", ":")).encode())
    return out


def send(payloads: list[bytes], url: str, fps: float, realtime: bool = True) -> int:
    """Send ``payloads`` to a udp:// or tcp:// URL, paced at ``fps`` when ``realtime``; returns the count."""
    ep = parse_url(url)
    if ep.scheme == "zmq":
        raise FacsError("send: zmq:// is receive-only here; use udp:// or tcp://")
    family = socket.AF_INET6 if ":" in ep.host else socket.AF_INET
    kind = socket.SOCK_DGRAM if ep.scheme == "udp" else socket.SOCK_STREAM
    with socket.socket(family, kind) as sock:
        try:
            sock.connect((ep.host, ep.port))
        except OSError as exc:
            raise FacsError(f"send {url}: {exc.strerror or exc}") from None
        t0 = time.perf_counter()
        for k, data in enumerate(payloads):
            if realtime:
                wait = t0 + k / fps - time.perf_counter()
                if wait > 0:
                    time.sleep(wait)
            try:
                sock.send(data if kind == socket.SOCK_DGRAM else data + b"\n")
            except ConnectionRefusedError:  # UDP: nobody listening yet; keep the pace
                continue
    return len(payloads)
