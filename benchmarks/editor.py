"""Benchmark ``facs-engine edit``: dragging a lattice point re-poses and redraws the four views.

    xvfb-run -a python benchmarks/editor.py [--steps 30] [--width 1400] [--height 860]

On the shipped default face, for a few points (the nose tip, the mouth corner -- in the most muscle
blocks --, a cheek point), one drag of ``--steps`` mouse motions through the editor's own handlers:

* repose: the edit (document + live mirror) and the rig brought up to date by recompiling only the
  muscles whose block holds the point (``Rig.recompile_muscles``), against a full ``Rig`` build;
* redraw: the four views (shaded, lattice overlay) and the ImGui panels, ``glFinish``-bounded;
* step: a whole motion event as the user sees it (repose + redraw); the target is <= 33 ms.

Prints milliseconds per step (median and 90th percentile) and the machine's load (shared CPUs
make software OpenGL slower than an idle machine).
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

POINTS = {"nose tip": (27, 0), "mouth corner": (35, 7), "cheek": (24, 12)}


def _stats(xs: list[float]) -> str:
    xs = sorted(x * 1000 for x in xs)
    return f"median {statistics.median(xs):6.1f} ms   p90 {xs[int(0.9 * (len(xs) - 1))]:6.1f} ms"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--width", type=int, default=1400)
    ap.add_argument("--height", type=int, default=860)
    args = ap.parse_args()
    if not os.environ.get("DISPLAY"):
        raise SystemExit("benchmarks/editor.py needs a display: xvfb-run -a python benchmarks/editor.py")
    from facs_engine.rig import Rig
    from facs_engine_plugins.editor.app import Editor

    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory() as tmp, Editor.open(str(Path(tmp) / "bench.yaml"), width=args.width, height=args.height) as ed:
        s = ed.session
        for _ in range(3):
            ed.draw()
        ed.ctx.finish()
        t0 = time.perf_counter()
        for _ in range(5):
            Rig(s.doc.face(), s.library.action_units(), s.kinds)
        full = (time.perf_counter() - t0) / 5
        print(f"full rig build (what a drag would cost without partial recompiles): {full * 1000:.1f} ms; "
              f"{len(s.rig.face.muscles)} muscles")
        for maximised in (None, "front"):
            ed.layout.maximised = maximised
            label = "four views" if maximised is None else "front view maximised"
            rects = ed.view_rect("front")
            print(f"\n-- {label} ({args.width}x{args.height} window, front view {rects[2]}x{rects[3]} px)")
            for name, point in POINTS.items():
                view = "front"
                x, y = ed.project(view, point)
                rx, ry, _, _ = ed.view_rect(view)
                ed._press(0, rx + x, ry + y)
                repose, redraw, step = [], [], []
                for k in range(1, args.steps + 1):
                    t0 = time.perf_counter()
                    ed._motion(rx + x + 0.4 * k, ry + y - 0.2 * k)
                    t1 = time.perf_counter()
                    ed.draw()
                    ed.ctx.finish()
                    t2 = time.perf_counter()
                    ed.window.swap()
                    repose.append(t1 - t0)
                    redraw.append(t2 - t1)
                    step.append(t2 - t0)
                ed._release(0, rx + x + 0.4 * args.steps, ry + y - 0.2 * args.steps)
                recompiled = int(s.timings.get("recompiled", 0))
                ratio = full / statistics.median(repose)
                print(f"{name:13s} {str(point):9s} recompiled {recompiled:2d}/{len(s.rig.face.muscles)} muscles")
                print(f"    repose  {_stats(repose)}   ({ratio:.0f}x faster than a full build)")
                print(f"    redraw  {_stats(redraw)}")
                print(f"    step    {_stats(step)}   target <= 33 ms: {'met' if statistics.median(step) <= 0.033 else 'NOT met'}")
                s.undo()


if __name__ == "__main__":
    main()
