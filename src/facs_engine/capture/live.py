"""Live AU input: openFACS-style JSON datagrams, JSON Lines over UDP or TCP, FACSvatar over ZeroMQ.

No GL here: a viewer or a render loop calls :meth:`LiveInput.update` once per frame and poses the state
it returns. Messages (one JSON object per datagram or per line):

- openFACS: ``{"AU1": 0-5, "AU12": 0-5, ..., "Speed": s}`` (no ``time`` key): intensities 0-5, divided by 5;
- generic: ``{"time": t, "AU12": 0.6, "L6": "B"}`` (a ``time`` key): the project's 0..1 / A-E notation;
- FACSvatar (ZeroMQ multipart ``topic, timestamp, json``): ``{"au_r": {"AU01": 0-5, ...}}``.

A message sets the whole target (AUs it does not name go to 0). The pose eases toward it as
``Speed`` says, like an Unreal interp-to: each frame covers min(1, Speed * dt) of the remaining way
(no ``Speed``: at once). Oversize datagrams, malformed JSON, unknown AUs and out-of-range values are
counted and ignored, with at most one summary warning per ``warn_every`` seconds; never an exception.
"""

from __future__ import annotations

import json
import socket
import sys
import time
from dataclasses import dataclass, field
from typing import Callable, Iterable
from urllib.parse import parse_qs, urlsplit

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..errors import FacsError
from ..intensity import LETTERS, AURef, parse_au_ref

#: Datagrams (and lines) longer than this are dropped; an openFACS message of 40 AUs is ~600 bytes.
MAX_BYTES = 8192
_META = {"speed", "time", "t", "timestamp", "frame"}


@dataclass
class LiveCounts:
    """Messages taken and what was ignored, since the start."""

    accepted: int = 0
    oversize: int = 0
    malformed: int = 0
    unknown_au: int = 0
    out_of_range: int = 0

    def ignored(self) -> int:
        return self.oversize + self.malformed + self.unknown_au + self.out_of_range


@dataclass
class Endpoint:
    scheme: str
    host: str
    port: int
    format: str  # "auto", "openfacs" or "generic"


def parse_url(url: str) -> Endpoint:
    """``udp://HOST:PORT``, ``tcp://HOST:PORT`` or ``zmq://HOST:PORT``; no host means loopback (127.0.0.1).
    ``?format=openfacs|generic`` forces the message scale."""
    u = urlsplit(url)
    if u.scheme not in ("udp", "tcp", "zmq"):
        raise FacsError(f"--listen {url}: write udp://127.0.0.1:PORT, tcp://... or zmq://...")
    try:
        port = u.port
    except ValueError:
        port = None
    if port is None:
        raise FacsError(f"--listen {url}: no port")
    fmt = parse_qs(u.query).get("format", ["auto"])[-1]
    if fmt not in ("auto", "openfacs", "generic"):
        raise FacsError(f"--listen {url}: format={fmt}: write openfacs or generic")
    return Endpoint(u.scheme, u.hostname or "127.0.0.1", port, fmt)


def parse_message(obj: object, known: set[int], fmt: str, counts: LiveCounts) -> tuple[dict[AURef, float], float | None] | None:
    """(target state, Speed or None) from one decoded message; None when it is not an object or every
    AU in it was ignored (an object with no AU keys at all is the neutral pose)."""
    if isinstance(obj, dict) and isinstance(obj.get("au_r"), dict):  # FACSvatar / OpenFace names, 0-5
        obj, fmt = {k.replace("_r", ""): v for k, v in obj["au_r"].items()}, "openfacs"
    if not isinstance(obj, dict):
        counts.malformed += 1
        return None
    if fmt == "auto":
        fmt = "generic" if "time" in obj else "openfacs"
    scale = 5.0 if fmt == "openfacs" else 1.0
    target: dict[AURef, float] = {}
    speed = None
    before = counts.ignored()
    for key, value in obj.items():
        if not isinstance(key, str):
            continue
        if key.lower() in _META:
            if key.lower() == "speed" and isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0:
                speed = float(value)
            continue
        try:
            ref, letter = parse_au_ref(key)
        except ValueError:
            counts.unknown_au += 1
            continue
        if ref.number not in known or letter is not None:
            counts.unknown_au += 1
            continue
        if isinstance(value, str) and fmt == "generic" and value.strip().upper() in LETTERS:
            v = LETTERS[value.strip().upper()]
        elif isinstance(value, (int, float)) and not isinstance(value, bool) and 0.0 <= value <= scale:
            v = float(value) / scale
        else:
            counts.out_of_range += 1
            continue
        target[ref] = target.get(ref, 0.0) + v
    if not target and counts.ignored() > before:  # nothing usable: not a neutral pose, just garbage
        return None
    return {k: min(v, 1.0) for k, v in target.items()}, speed


class _Udp:
    def __init__(self, ep: Endpoint, max_bytes: int):
        self.sock = socket.socket(socket.AF_INET6 if ":" in ep.host else socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        self.sock.bind((ep.host, ep.port))
        self.sock.setblocking(False)
        self.max_bytes = max_bytes
        self.address = self.sock.getsockname()[:2]

    def receive(self) -> Iterable[bytes | None]:
        """Pending datagrams; None for one over the size limit."""
        while True:
            try:
                data = self.sock.recv(self.max_bytes + 1)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:  # e.g. a port-unreachable report on some systems
                continue
            yield None if len(data) > self.max_bytes else data

    def close(self) -> None:
        self.sock.close()


class _Tcp:
    """A listening socket; every connection sends JSON Lines."""

    def __init__(self, ep: Endpoint, max_bytes: int):
        self.server = socket.socket(socket.AF_INET6 if ":" in ep.host else socket.AF_INET, socket.SOCK_STREAM)
        self.server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.server.bind((ep.host, ep.port))
        self.server.listen(4)
        self.server.setblocking(False)
        self.address = self.server.getsockname()[:2]
        self.max_bytes = max_bytes
        self.conns: dict[socket.socket, bytearray] = {}

    def receive(self) -> Iterable[bytes | None]:
        while True:
            try:
                conn, _ = self.server.accept()
            except (BlockingIOError, InterruptedError):
                break
            conn.setblocking(False)
            self.conns[conn] = bytearray()
        for conn, buf in list(self.conns.items()):
            while True:
                try:
                    chunk = conn.recv(65536)
                except (BlockingIOError, InterruptedError):
                    break
                except OSError:
                    chunk = b""
                if not chunk:
                    conn.close()
                    del self.conns[conn]
                    break
                buf += chunk
            while b"\n" in buf:
                line, _, rest = bytes(buf).partition(b"\n")
                buf[:] = rest
                yield None if len(line) > self.max_bytes else line
            if len(buf) > self.max_bytes:  # a line that never ends
                buf.clear()
                yield None

    def close(self) -> None:
        for conn in self.conns:
            conn.close()
        self.server.close()


class _Zmq:
    """A SUB socket connected to a FACSvatar-style PUB (multipart topic, timestamp, JSON)."""

    def __init__(self, ep: Endpoint, max_bytes: int):
        try:
            import zmq
        except ImportError:
            raise FacsError("zmq:// input needs pyzmq: pip install 'facs-engine[zmq]'") from None
        self._zmq = zmq
        self.ctx = zmq.Context.instance()
        self.sock = self.ctx.socket(zmq.SUB)
        self.sock.setsockopt(zmq.SUBSCRIBE, b"")
        self.sock.connect(f"tcp://{ep.host}:{ep.port}")
        self.address = (ep.host, ep.port)
        self.max_bytes = max_bytes

    def receive(self) -> Iterable[bytes | None]:
        zmq = self._zmq
        while True:
            try:
                parts = self.sock.recv_multipart(flags=zmq.NOBLOCK)
            except zmq.Again:
                return
            data = parts[-1]
            yield None if len(data) > self.max_bytes else data

    def close(self) -> None:
        self.sock.close(0)


class LiveInput:
    """Receives AU messages and eases a pose toward the latest one.

    Parameters
    ----------
    url : ``udp://127.0.0.1:5000`` (port 0: any free port, see ``address``), ``tcp://...``, ``zmq://...``
    known : AU numbers the rig can pose (others are counted as unknown)
    warn : called with one summary line at most every ``warn_every`` seconds (default: stderr)
    """

    def __init__(
        self,
        url: str,
        known: Iterable[int],
        *,
        max_bytes: int = MAX_BYTES,
        warn: Callable[[str], None] | None = None,
        warn_every: float = 2.0,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.endpoint = parse_url(url)
        self.known = set(known)
        kind = {"udp": _Udp, "tcp": _Tcp, "zmq": _Zmq}[self.endpoint.scheme]
        try:
            self._source = kind(self.endpoint, max_bytes)
        except OSError as exc:
            raise FacsError(f"--listen {url}: {exc.strerror or exc}") from None
        self.counts = LiveCounts()
        self.target: dict[AURef, float] = {}
        self.state: dict[AURef, float] = {}
        self.speed: float | None = None
        self.last_message: float | None = None
        self._warn = warn or (lambda line: print(f"facs-engine: warning: {line}", file=sys.stderr))
        self._warn_every, self._clock = warn_every, clock
        self._warned_at = -float("inf")
        self._ignored_at_warning = 0

    @property
    def address(self) -> tuple[str, int]:
        """The bound (host, port)."""
        return self._source.address

    def poll(self) -> int:
        """Take every pending message; returns how many were accepted. The newest one wins."""
        taken = 0
        for data in self._source.receive():
            if data is None:
                self.counts.oversize += 1
                continue
            try:
                obj = json.loads(data)
            except (ValueError, UnicodeDecodeError):
                self.counts.malformed += 1
                continue
            parsed = parse_message(obj, self.known, self.endpoint.format, self.counts)
            if parsed is None:
                continue
            self.target, speed = parsed
            self.speed = speed
            self.counts.accepted += 1
            taken += 1
            self.last_message = self._clock()
        self._maybe_warn()
        return taken

    def update(self, dt: float) -> dict[AURef, float]:
        """Poll, then move the pose ``dt`` seconds toward the target; returns the pose (zeros dropped)."""
        self.poll()
        a = 1.0 if self.speed is None else min(1.0, self.speed * max(dt, 0.0))
        keys = set(self.state) | set(self.target)
        nxt = {}
        for k in keys:
            v = self.state.get(k, 0.0) + a * (self.target.get(k, 0.0) - self.state.get(k, 0.0))
            if v > 1e-6:
                nxt[k] = v
        self.state = nxt
        return dict(nxt)

    def _maybe_warn(self) -> None:
        ignored = self.counts.ignored()
        now = self._clock()
        if ignored == self._ignored_at_warning or now - self._warned_at < self._warn_every:
            return
        c = self.counts
        parts = [f"{n} {what}" for n, what in (
            (c.oversize, "oversize"), (c.malformed, "malformed"), (c.unknown_au, "unknown AU(s)"),
            (c.out_of_range, "out-of-range value(s)")) if n]  # fmt: skip
        self._warn(f"live input {self.endpoint.scheme}://{self.address[0]}:{self.address[1]}: ignored so far: " + ", ".join(parts))
        self._warned_at, self._ignored_at_warning = now, ignored

    def close(self) -> None:
        self._source.close()

    def __enter__(self) -> "LiveInput":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def posable_aus(rig) -> set[int]:
    """AU numbers a rig can pose (known to its library and not driving muscles its face lacks)."""
    return set(rig.au_numbers) - set(rig.unavailable)


class LiveOptions(BaseModel):
    """Options of a live render target (``--capture KEY=VALUE``)."""

    model_config = ConfigDict(extra="forbid")

    frames: int = Field(0, ge=0, description="frames to write (0: until the input goes idle)")
    idle_timeout: float = Field(5.0, gt=0.0, description="stop after this many seconds without a message (also the wait for the first)")
    max_bytes: int = Field(MAX_BYTES, ge=64, le=65507, description="datagram size limit")


def live_options(settings: dict | None) -> LiveOptions:
    """``--capture`` settings of a live target, validated; a FacsError names each bad key."""
    try:
        return LiveOptions.model_validate(settings or {})
    except ValidationError as exc:
        known = ", ".join(LiveOptions.model_fields)
        raise FacsError(
            "\n".join(f"--capture {'.'.join(map(str, e['loc']))}: {e['msg']} (live options: {known})" for e in exc.errors())
        ) from None


@dataclass
class LiveStream:
    """A live input as the scheduler's states: iterating yields one state per frame, paced at ``fps``,
    from the first message until ``frames`` are out or no message came for ``idle_timeout`` seconds.
    ``len()`` is ``frames`` (or an upper bound when 0, for file-name widths)."""

    live: LiveInput
    fps: float
    frames: int = 0
    idle_timeout: float = 5.0
    clock: Callable[[], float] = time.monotonic
    sleep: Callable[[float], None] = time.sleep
    delivered: int = field(default=0, init=False)

    def __len__(self) -> int:
        return self.frames or 99_999

    def __iter__(self):
        start = self.clock()
        while not self.live.poll():
            if self.clock() - start > self.idle_timeout:
                raise FacsError(f"live input: no message in {self.idle_timeout:g} s on {self.live.address[0]}:{self.live.address[1]}")
            self.sleep(0.005)
        t0, dt = self.clock(), 1.0 / self.fps
        try:
            while not self.frames or self.delivered < self.frames:
                wait = t0 + self.delivered * dt - self.clock()
                if wait > 0:
                    self.sleep(wait)
                state = self.live.update(dt)
                if self.clock() - (self.live.last_message or t0) > self.idle_timeout:
                    return
                self.delivered += 1
                yield state
        finally:
            self.live.close()


def follow(viewer, url: str, max_frames: int | None = None) -> LiveCounts:
    """Drive an open viewer's AU sliders from live input until its window closes (or ``max_frames``).

    The viewer's sliders are per AU number, so a one-sided AU shows as the mean of the sides.
    Uses ``viewer.rig``, ``sliders``, ``go_live``, ``tick`` and ``should_close``.
    """
    with LiveInput(url, posable_aus(viewer.rig)) as live:
        keys = {s.key for s in viewer.sliders if s.kind == "au"}
        last, n = time.perf_counter(), 0
        while not viewer.should_close() and (max_frames is None or n < max_frames):
            now = time.perf_counter()
            state = live.update(now - last)
            last = now
            both: dict[str, float] = dict.fromkeys(keys, 0.0)
            for ref, v in state.items():
                key = f"AU{ref.number}"
                if key in both:
                    both[key] += v if not ref.side else v / 2
            for s in viewer.sliders:  # not set_aus(): it scrolls the panel to each AU it sets
                if s.key in both:
                    s.value = min(both[s.key], 1.0)
            viewer.go_live()  # the viewer's switch to slider posing
            viewer.tick()
            n += 1
            spare = 1 / 60 - (time.perf_counter() - now)
            if spare > 0:
                time.sleep(spare)
        return live.counts
