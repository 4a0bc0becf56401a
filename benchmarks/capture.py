"""Capture input speed: reading + resampling a long OpenFace CSV, and live datagram -> posed vertices.

    python benchmarks/capture.py [--minutes 10] [--messages 500]

Prints the CSV's size, the time to read it (format sniffed, ~40 of its ~700 columns converted), to
gate/resample/convert it into frames, and the total against the 2 s target; then the median and 95th
percentile of one UDP datagram's trip on loopback to posed vertices of the default face (receive,
parse, ease, solve, deform) against the 5 ms target, with the machine's load.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "capture"))
from openface_writer import write_openface  # noqa: E402

import facs_engine as fe  # noqa: E402
from facs_engine.capture import read_table, table_frames  # noqa: E402
from facs_engine.capture.live import LiveInput, posable_aus  # noqa: E402


def bench_table(minutes: float, library) -> None:
    rows = int(minutes * 60 * 30)
    path = Path(tempfile.gettempdir()) / f"facs_capture_bench_{rows}.csv"
    if not path.exists():
        t = np.arange(rows) / 30
        cols = {f"AU{n}_r": (2.5 + 2.5 * np.sin(t * (0.3 + 0.1 * k))).round(2) for k, n in enumerate(["01", "06", "12", "25", "26"])}
        cols["pose_Ry"] = (0.3 * np.sin(t * 0.2)).round(4)
        cols["pose_Rx"] = (0.1 * np.sin(t * 0.5)).round(4)
        cols["gaze_angle_x"] = (0.2 * np.sin(t)).round(3)
        write_openface(path, rows, jitter=0.004, columns=cols, failed=tuple(range(100, rows, 997)))
    size = path.stat().st_size
    c0, t0 = time.process_time(), time.perf_counter()
    table = read_table(path, {}, library)
    t1 = time.perf_counter()
    frames = table_frames(table, 30.0, {}, library)
    t2, c2 = time.perf_counter(), time.process_time()
    total = t2 - t0
    print(f"OpenFace CSV: {rows} rows x {len(table_header(path))} columns, {size / 1e6:.0f} MB")
    print(f"  read {t1 - t0:.2f} s, gate+resample+convert {t2 - t1:.2f} s -> {len(frames.states)} frames at 30 fps")
    print(f"  total {total:.2f} s wall, {c2 - c0:.2f} s CPU (target <= 2 s: {total / 2.0:.2f} x the budget)")


def table_header(path: Path) -> list[str]:
    with open(path) as f:
        return f.readline().split(",")


def bench_live(messages: int, library) -> None:
    rig = fe.load_rig(library=library)
    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    times = []
    with LiveInput("udp://127.0.0.1:0", posable_aus(rig)) as live:
        rng = np.random.default_rng(0)
        for k in range(messages):
            msg = {f"AU{n}": float(v) for n, v in zip((1, 2, 6, 12, 25, 26, 51, 61), rng.uniform(0, 5, 8))}
            data = json.dumps(msg).encode()
            t0 = time.perf_counter()
            sender.sendto(data, live.address)
            while not live.poll():
                pass
            state = live.update(1 / 60)
            c, _, _, rot = rig.solve(state)
            vertices = rig.deform(c, rot)
            times.append(time.perf_counter() - t0)
    ms = np.array(times) * 1e3
    print(f"live: datagram -> posed vertices ({rig.mesh.n_vertices if hasattr(rig.mesh, 'n_vertices') else len(vertices)} vertices), {messages} messages")
    print(f"  median {np.median(ms):.2f} ms, p95 {np.percentile(ms, 95):.2f} ms (target median <= 5 ms: {np.median(ms) / 5.0:.2f} x)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--messages", type=int, default=500)
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPU(s)")
    library = fe.load_library()
    bench_table(args.minutes, library)
    bench_live(args.messages, library)


if __name__ == "__main__":
    main()
