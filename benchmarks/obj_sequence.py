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

Every measured run starts the same way: the previous run's 4.6 GB of files deleted, then ``sync``.
On this virtual machine that state matters: freed memory is handed back to the host after a few
seconds (virtio-balloon free page reporting), and page cache that lands on handed-back memory costs
several times more system time to fill (``benchmarks/page_cache.py`` measures it: the same 4.6 GB
take 2-3x longer written 8 s after the deletion than at once). The render writes its first
frame only after its start-up, so its floor is the floor **started as late**: written after waiting
the render's start-up (the three-frame run's wall time). The floor written at once is printed too.
A first, **cold** render and a cold floor start after 10 s of idle memory instead (nothing freed
just before: a user's first render of the day); they are printed apart and not counted in the best.
Then runs rotate (render, floor at once, floor started as late); the best of REPEATS counts, and the ratio
is render / floor of the best runs (also the median of the per-run ratios). Goals: render <= 6 s and
<= 2.5x the floor. The machine's load (``os.getloadavg``) is printed before and after: on a shared
machine the wall figures move with it, the CPU figures much less. Then where the time goes: the
start-up (imports, library, rig, the face block's text), and the render with ``--set threads=1`` (no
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
#: idle seconds before the cold runs: enough for freed memory to go back to the host
COLD_SECONDS = 10.0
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
        # The start-up first: a three-frame render of the same face (imports, library, rig, face block).
        one = tmp / "bench_3.yaml"
        one.write_text(TIMELINE.format(frames=3, first=repr(1 / 24), second=repr(1 / 24)))
        starts = [timed_child([*cli(), "render", str(one), *render_cmd[5:], str(tmp / f"one_{k}")])
                  for k in range(max(2, args.repeats))]
        start = min(starts)
        runs, at_once, late = [], [], []
        sizes: list[int] = []
        previous: Path | None = None

        def fresh_start() -> None:  # what every measured run starts from: the last run's files deleted
            if previous is not None:
                shutil.rmtree(previous)
            os.sync()

        # Cold: nothing freed just before (the machine's memory idle for a while, as for a user's first
        # render); not counted in the best figures, compared with a floor written after the same idling.
        os.sync()
        time.sleep(COLD_SECONDS)
        previous = tmp / "out_cold"
        cold = timed_child([*render_cmd, str(previous)])
        for k in range(args.repeats):
            fresh_start()
            previous = tmp / f"out_{k}"
            runs.append(timed_child([*render_cmd, str(previous)]))
            files = sorted(previous.glob("*.obj"))
            if len(files) != args.frames:
                raise SystemExit(f"the render wrote {len(files)} OBJ files, expected {args.frames}")
            sizes = [p.stat().st_size for p in files]
            for floors, wait in ((at_once, 0.0), (late, start[0])):
                fresh_start()
                time.sleep(wait)
                previous = tmp / f"floor_{k}_{len(floors)}_{wait:.0f}"
                floors.append(write_floor(previous, sizes))
        fresh_start()
        time.sleep(COLD_SECONDS)
        previous = tmp / "floor_cold"
        cold_floor = write_floor(previous, sizes)
        fresh_start()
        total = sum(sizes)
        best_run, best_late, best_now = min(runs), min(late), min(at_once)
        pair = [r[0] / f[0] for r, f in zip(runs, late)]
        print(f"bytes: {total / 1e9:.2f} GB in {len(sizes)} files ({total / len(sizes) / 1e6:.2f} MB each)")
        print(f"end to end (CLI):    best {best_run[0]:6.2f} s wall, {best_run[1]:6.2f} s CPU; "
              f"all: {', '.join(f'{w:.2f}' for w, _ in runs)} s")
        print(f"floor, started {start[0]:.2f} s late (as the render's first frame): best {best_late[0]:6.2f} s wall, "
              f"{best_late[1]:6.2f} s CPU; all: {', '.join(f'{w:.2f}' for w, _ in late)} s")
        print(f"floor, written at once:  best {best_now[0]:6.2f} s wall, {best_now[1]:6.2f} s CPU; "
              f"all: {', '.join(f'{w:.2f}' for w, _ in at_once)} s")
        print(f"ratio end to end / floor: {best_run[0] / best_late[0]:.2f} (best / best; median of runs "
              f"{statistics.median(pair):.2f}); goal <= {GOAL_RATIO}; against the floor written at once "
              f"{best_run[0] / best_now[0]:.2f}")
        print(f"cold (memory idle {COLD_SECONDS:g} s before, nothing freed): render {cold[0]:6.2f} s wall, "
              f"{cold[1]:6.2f} s CPU; floor {cold_floor[0]:6.2f} s wall; ratio {cold[0] / cold_floor[0]:.2f}")
        print(f"end to end vs goal {GOAL_SECONDS:g} s: {best_run[0] / GOAL_SECONDS:.2f} of it; "
              f"{best_run[0] / args.frames * 1e3:.1f} ms per frame; {total / best_run[0] / 1e6:.0f} MB/s")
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
