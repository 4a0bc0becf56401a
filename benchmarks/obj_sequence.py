"""The OBJ sequence end to end against the disk's floor, and a refined face's load time (issue 11, goals 2-3).

    .venv/bin/python benchmarks/obj_sequence.py [--frames 240] [--repeats 3] [--keep DIR]

1. Writes a refined face as a user would: ``facs-engine subdivide default --rows 0:54 --levels 2``,
   then ``--cols 0:26 --levels 3`` of that (223 x 223 designed half, 99k skin points, a 2.6 MB file),
   and a FRAMES-frame timeline (happiness, then surprise, 24 fps).
2. **End to end**: ``facs-engine render TIMELINE --face REFINED.yaml --backend obj --out DIR --quiet`` in a
   fresh process (start-up, library and face load, rig compile, posing, normals, formatting, writing)
   into a fresh folder; wall time and CPU time (user + system of the process).
3. **Floor**: the same bytes written in the same run: one file per frame of the size the run wrote,
   ``open`` + one ``write`` from a buffer made beforehand + ``close``, into a fresh folder.

Runs alternate (floor, render, floor, render, ...) after ``sync`` so that neither inherits the other's
dirty pages; the best of REPEATS counts, and the ratio is render / floor of the best runs (also the
median of the per-pair ratios). Goals: render <= 6 s and <= 2.5x the floor. The machine's load
(``os.getloadavg``) is printed before and after: on a shared machine the wall figures move with it,
the CPU figures much less. Then where the time goes: a three-frame render of the same face (the
start-up: imports, library, rig, the face block's text), and the render with ``--set threads=1`` (no
write-behind, no normals stage), for goal 5's scaling.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

GOAL_SECONDS = 6.0
GOAL_RATIO = 2.5
TIMELINE = """schema_version: 1
timeline: bench_{frames}
description: {frames} frames at 24 fps (benchmarks/obj_sequence.py)
fps: 24
segments:
  - {{to: happiness, over: {first}}}
  - {{to: surprise, over: {second}}}
"""


def cli() -> list[str]:
    return [sys.executable, "-m", "facs_engine"]


def load() -> str:
    return "/".join(f"{x:.2f}" for x in os.getloadavg())


def timed_child(cmd: list[str]) -> tuple[float, float]:
    """(wall s, CPU s of the child) of running ``cmd`` to completion."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def write_floor(folder: Path, sizes: list[int]) -> tuple[float, float]:
    """(wall s, CPU s) of writing one file of each size from one buffer: what the disk path costs."""
    buf = os.urandom(max(sizes))
    view = memoryview(buf)
    folder.mkdir()
    t = time.perf_counter()
    c = time.process_time()
    for k, size in enumerate(sizes):
        fd = os.open(folder / f"frame_{k:04d}.obj", os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        try:
            done = 0
            while done < size:
                done += os.write(fd, view[done:size])
        finally:
            os.close(fd)
    return time.perf_counter() - t, time.process_time() - c


def make_inputs(tmp: Path, frames: int) -> tuple[Path, Path]:
    """(refined face file, timeline file) in ``tmp``."""
    coarse, refined = tmp / "rows.yaml", tmp / "refined99k.yaml"
    subprocess.run([*cli(), "subdivide", "default", "--rows", "0:54", "--levels", "2", "-o", str(coarse)], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run([*cli(), "subdivide", str(coarse), "--cols", "0:26", "--levels", "3", "-o", str(refined)], check=True,
                   stdout=subprocess.DEVNULL)
    first = round((frames - 1) / 2) / 24.0
    second = (frames - 1) / 24.0 - first
    timeline = tmp / f"bench_{frames}.yaml"
    timeline.write_text(TIMELINE.format(frames=frames, first=repr(first), second=repr(second)))
    return refined, timeline


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=240)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--keep", type=Path, help="make the inputs in this folder and keep them")
    args = ap.parse_args(argv)

    print(f"load before: {load()} (1/5/15-min), {os.cpu_count()} CPUs; Python {sys.version.split()[0]}")
    tmp = args.keep or Path(tempfile.mkdtemp(prefix="facs-obj-bench-"))
    tmp.mkdir(parents=True, exist_ok=True)
    try:
        face, timeline = make_inputs(tmp, args.frames)
        print(f"refined face: {face.name}, {face.stat().st_size / 1e6:.2f} MB; timeline {args.frames} frames")
        render_cmd = [*cli(), "render", str(timeline), "--face", str(face), "--backend", "obj", "--quiet", "--out"]
        runs, floors = [], []
        sizes: list[int] = []
        for k in range(args.repeats):
            out = tmp / f"out_{k}"
            floor_dir = tmp / f"floor_{k}"
            if sizes:
                os.sync()
                floors.append(write_floor(floor_dir, sizes))
                shutil.rmtree(floor_dir)
            os.sync()
            runs.append(timed_child([*render_cmd, str(out)]))
            files = sorted(out.glob("*.obj"))
            if len(files) != args.frames:
                raise SystemExit(f"the render wrote {len(files)} OBJ files, expected {args.frames}")
            sizes = [p.stat().st_size for p in files]
            shutil.rmtree(out)
            if k == 0:  # the first floor needs the sizes: write it right after the first render
                os.sync()
                floors.append(write_floor(floor_dir, sizes))
                shutil.rmtree(floor_dir)
        total = sum(sizes)
        best_run = min(runs)
        best_floor = min(floors)
        pair = [r[0] / f[0] for r, f in zip(runs, floors)]
        print(f"bytes: {total / 1e9:.2f} GB in {len(sizes)} files ({total / len(sizes) / 1e6:.2f} MB each)")
        print(f"end to end (CLI):    best {best_run[0]:6.2f} s wall, {best_run[1]:6.2f} s CPU; "
              f"all: {', '.join(f'{w:.2f}' for w, _ in runs)} s")
        print(f"floor (same bytes):  best {best_floor[0]:6.2f} s wall, {best_floor[1]:6.2f} s CPU; "
              f"all: {', '.join(f'{w:.2f}' for w, _ in floors)} s")
        print(f"ratio end to end / floor: {best_run[0] / best_floor[0]:.2f} (best / best; median of pairs "
              f"{statistics.median(pair):.2f}); goal <= {GOAL_RATIO}")
        print(f"end to end vs goal {GOAL_SECONDS:g} s: {best_run[0] / GOAL_SECONDS:.2f} of it; "
              f"{best_run[0] / args.frames * 1e3:.1f} ms per frame; {total / best_run[0] / 1e6:.0f} MB/s")
        # Where the time goes: the start-up (a three-frame render of the same face), and one thread only.
        one = tmp / "bench_3.yaml"
        one.write_text(TIMELINE.format(frames=3, first=repr(1 / 24), second=repr(1 / 24)))
        starts = [timed_child([*cli(), "render", str(one), *render_cmd[5:], str(tmp / f"one_{k}")])
                  for k in range(max(2, args.repeats))]
        start = min(starts)
        print(f"three frames (start-up): best {start[0]:6.2f} s wall, {start[1]:6.2f} s CPU; so "
              f"{(best_run[0] - start[0]) / max(1, args.frames - 3) * 1e3:.1f} ms per further frame")
        os.sync()
        single = timed_child([*render_cmd, str(tmp / "single"), "--set", "threads=1"])
        shutil.rmtree(tmp / "single")
        print(f"threads=1 (no write-behind, no normals stage): {single[0]:6.2f} s wall, {single[1]:6.2f} s CPU; "
              f"2+ threads are {single[0] / best_run[0]:.2f}x faster")
    finally:
        if args.keep is None:
            shutil.rmtree(tmp, ignore_errors=True)
    print(f"load after: {load()}")


if __name__ == "__main__":
    main()
