"""Benchmark the headless renderer against a bare moderngl draw + readback of the same mesh (the floor).

    python benchmarks/render.py [--frames 48] [--sizes 640x480,1920x1080] [--aa fxaa,msaa] [--mp4]
                                [--threads 1,2] [--gl auto] [--levels 2] [--skip-big]

Meshes: the shipped default face, and (unless ``--skip-big``) the default face refined by corner
cutting over the whole lattice (``--levels`` levels: 2 gives > 100k triangles). Frames are the
shipped ``smile`` timeline, repeated or cut to ``--frames``.

Per mesh, size and anti-aliasing mode, in milliseconds per frame and frames/s:

Every figure is the best of several runs (``gl`` and ``floor`` alternate, so load hits both alike);
``e2e`` is the better of two whole runs.

* floor: one draw of the mesh with a trivial shader into a plain 8-bit target + ``glReadPixels``
  (no lighting, no anti-aliasing, no materials): what the rasteriser costs for this mesh and size;
* gl: ``SceneRenderer`` upload + draw + anti-aliasing + readback, synchronous, with the face's colour
  map and each frame's wrinkles (the default render; ratio: gl / floor);
* e2e png (and ``--mp4``): the ``headless`` back end end to end on the scheduler's frames (deform,
  normals, GL, encoding, files), start-up excluded (printed apart); ratio: its ms/frame / floor;
* deform and normals: the CPU stages, for reference.

``--appearance``: instead, what the colour map and the wrinkles cost (plugins/gl/skin_maps.py), in one
process, the variants alternated: gl ms/frame of renderers without maps, with the colour map alone,
with the smile's wrinkles (AU6's, AU12's), and with every region at weight 1 (the worst case); and the
``headless`` back end end to end with ``appearance=false`` and ``true``; ratios to the plain one.

Unless ``--skip-appearance``, a run ends with that ``--appearance`` section for its first size and
anti-aliasing mode (the issue 9 budget: maps within 15 % end to end at 640x480).

``--threads 1,2`` reruns everything in a child process per count N with ``LP_NUM_THREADS=N``
(llvmpipe's rasteriser threads) and N PNG encoder threads, and prints one table per count (the
appearance section after the last).

The figures of record: ``python benchmarks/render.py --threads 1,2 --mp4`` (all of the above in one run).
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np


def refined_rig(lib, levels: int):
    from facs_engine.api import default_plugins
    from facs_engine.rig import Rig
    from facs_engine.subdivision import refine_face

    face = lib.face(None)
    n, m = face.lattice.shape
    step = {"rows": [0, n - 1], "cols": [0, m - 1], "levels": levels}
    big = refine_face(face, [step], validate=False)
    return Rig(big, lib.action_units(), default_plugins().actuator_kinds())


def best_ms(fn, repeat: int) -> float:
    """The best of ``repeat`` timed calls, ms (on a shared machine the best is the least disturbed)."""
    fn()
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best * 1e3


class BareDraw:
    """The floor: the mesh drawn once with a pass-through shader, depth-tested, read back as RGB."""

    def __init__(self, glc, vertices: np.ndarray, triangles: np.ndarray, size: tuple[int, int]):
        ctx = self.ctx = glc.ctx
        glc.make_current()
        w, h = size
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        self.prog = ctx.program(
            vertex_shader="""#version 330
uniform vec3 c; uniform vec2 s; in vec3 in_pos; out vec3 v;
void main() { v = in_pos; gl_Position = vec4((in_pos.xy - c.xy) * s, (c.z - in_pos.z) * s.y, 1.0); }""",
            fragment_shader="""#version 330
in vec3 v; out vec4 f; void main() { f = vec4(fract(v), 1.0); }""",
        )
        scale = 1.8 / float(np.max(hi - lo))
        self.prog["c"].value = tuple(float(x) for x in (lo + hi) / 2)
        self.prog["s"].value = (scale * h / w, scale)
        self.vbo = ctx.buffer(np.ascontiguousarray(vertices, dtype=np.float32))
        self.ibo = ctx.buffer(np.ascontiguousarray(triangles, dtype=np.int32))
        self.vao = ctx.vertex_array(self.prog, [(self.vbo, "3f", "in_pos")], index_buffer=self.ibo, index_element_size=4)
        self.fbo = ctx.framebuffer([ctx.texture((w, h), 4)], ctx.depth_renderbuffer((w, h)))
        self.out = np.empty((h, w, 3), dtype=np.uint8)

    def __call__(self) -> None:
        ctx = self.ctx
        self.fbo.use()
        self.fbo.clear(0.5, 0.5, 0.5, 1.0, depth=1.0)
        ctx.enable(ctx.DEPTH_TEST)
        self.vao.render()
        self.fbo.read_into(self.out, components=3, alignment=1)

    def release(self) -> None:
        for obj in (self.vao, self.vbo, self.ibo, self.prog, self.fbo):
            obj.release()


def end_to_end(rig, lib, states, size, aa: str, args, mp4: bool, appearance: bool = True) -> tuple[float, float]:
    """(ms per frame after start-up, start-up s) of the headless back end writing PNGs (or an MP4)."""
    from facs_engine.scheduler import Scheduler
    from facs_engine_plugins.headless import Headless

    w, h = size
    opts = {"width": w, "height": h, "aa": aa, "gl": args.gl, "png": not mp4, "mp4": mp4, "threads": args.encode_threads,
            "appearance": appearance}
    with tempfile.TemporaryDirectory(prefix="facs-bench-") as tmp:
        scheduler = Scheduler(rig, lib)
        info = scheduler.info("bench", 24.0, len(states))
        be = Headless(Headless.parse_options(opts), tmp)
        t0 = time.perf_counter()
        be.start(info)
        t1 = time.perf_counter()
        try:
            for frame in scheduler.frames(states, 24.0):
                be.frame(frame)
        except BaseException as exc:
            be.finish(exc)
            raise
        be.finish(None)
        t2 = time.perf_counter()
    return (t2 - t1) / len(states) * 1e3, t1 - t0


def bench(label, rig, lib, states, size, aa, args) -> dict:
    from facs_engine_plugins.gl.scene import SceneRenderer
    from facs_engine_plugins.gl.skin_maps import SkinMaps

    w, h = size
    poses = []
    t0 = time.perf_counter()
    for s in states:
        c, _, _, rot = rig.solve(s)
        poses.append(rig.deform(c, rot))
    deform = (time.perf_counter() - t0) / len(states) * 1e3
    r = SceneRenderer(rig.mesh, width=w, height=h, aa=aa, creases=rig.face.lattice.creases, gl=args.gl, maps=SkinMaps.from_rig(rig))
    floor = BareDraw(r.glc, poses[-1], rig.mesh.triangles, size)
    out = np.empty((h, w, 3), dtype=np.uint8)
    normals = [r.normals(p) for p in poses]
    k = iter(range(10**9))

    def gl_frame():
        i = next(k) % len(poses)
        r.set_vertices(poses[i], normals[i])
        r.set_intensities(states[i])
        r.render()
        r.read(out)

    # Alternate the two, so that a change of load hits both alike.
    gl_ms, floor_ms = [], []
    for _ in range(3):
        gl_ms.append(best_ms(gl_frame, max(len(poses) // 3, 4)))
        floor_ms.append(best_ms(floor, max(len(poses) // 3, 4)))
    normals_ms = best_ms(lambda: r.normals(poses[-1]), 10)
    floor.release()
    r.release()
    row = dict(mesh=label, triangles=len(rig.mesh.triangles), size=f"{w}x{h}", aa=aa, deform=deform, normals=normals_ms,
               gl=min(gl_ms), floor=min(floor_ms))
    runs = [end_to_end(rig, lib, states, size, aa, args, mp4=False) for _ in range(2)]
    row["png"], row["startup"] = min(runs)
    row["mp4"] = min(end_to_end(rig, lib, states, size, aa, args, mp4=True)[0] for _ in range(2)) if args.mp4 else None
    return row


def appearance_cost(rig, lib, states, size, aa: str, args, rounds: int = 4) -> None:
    """Print gl and end-to-end ms/frame without and with the appearance maps (alternated, best kept)."""
    from facs_engine_plugins.gl.scene import SceneRenderer
    from facs_engine_plugins.gl.skin_maps import SkinMaps

    w, h = size
    maps = SkinMaps.from_rig(rig)
    poses = [rig.pose(s).vertices for s in states]
    every = np.ones((len(maps.baked.atlas.regions), 2), np.float32)
    kinds = {"plain": None, "colour map": {}, "smile wrinkles": None, "all wrinkles": every}
    rs = {k: SceneRenderer(rig.mesh, width=w, height=h, aa=aa, creases=rig.face.lattice.creases, gl=args.gl,
                           maps=maps, appearance=k != "plain") for k in kinds}
    out = np.empty((h, w, 3), dtype=np.uint8)

    def frames(k):
        r = rs[k]

        def go():
            for v, st in zip(poses, states):
                r.set_vertices(v)
                if k == "all wrinkles":
                    r.set_wrinkle_weights(every)
                else:
                    r.set_intensities(st if k == "smile wrinkles" else {})
                r.render()
                r.read(out)
        return go

    best = {k: float("inf") for k in kinds}
    e2e = {False: float("inf"), True: float("inf")}
    try:
        for _ in range(rounds):
            for k in kinds:
                best[k] = min(best[k], best_ms(frames(k), 1) / len(poses))
            for app in (False, True):
                e2e[app] = min(e2e[app], end_to_end(rig, lib, states, size, aa, args, mp4=False, appearance=app)[0])
    finally:
        for r in rs.values():
            r.release()
    for k, ms in best.items():
        print(f"{w}x{h} {aa:5s} gl  {k:15s} {ms:7.2f} ms/frame  x{ms / best['plain']:.3f}", flush=True)
    for app, ms in e2e.items():
        print(f"{w}x{h} {aa:5s} e2e appearance={str(app).lower():5s} {ms:7.2f} ms/frame  x{ms / e2e[False]:.3f}", flush=True)


def run(args) -> None:
    from facs_engine.api import load_library, load_rig, resolve_target
    from facs_engine_plugins.gl.context import create_context

    lib = load_library()
    rig = load_rig(library=lib)
    target = resolve_target("smile" if "smile" in lib.timelines else None, lib)
    smile = list(target.states)  # each frame's AU intensities
    states = (smile * (args.frames // max(len(smile), 1) + 1))[: args.frames]
    sizes = [tuple(int(x) for x in s.split("x")) for s in args.sizes.split(",")]
    if args.appearance:
        print(f"# {platform.machine()} {os.cpu_count()} cpus, load {os.getloadavg()[0]:.2f} (1 min) at the start, {args.frames} frames "
              "of the smile, best of 4 alternated rounds")
        for size in sizes:
            for aa in args.aa.split(","):
                appearance_cost(rig, lib, states, size, aa, args)
        print(f"# load {os.getloadavg()[0]:.2f} (1 min) at the end")
        return
    meshes = [("default", rig)]
    if not args.skip_big:
        meshes.append((f"refined x{args.levels}", refined_rig(lib, args.levels)))
    glc = create_context(args.gl)
    renderer = glc.renderer
    glc.release()
    print(f"# {platform.machine()} {os.cpu_count()} cpus, python {platform.python_version()}, {renderer}, "
          f"LP_NUM_THREADS={os.environ.get('LP_NUM_THREADS', 'default')}, encoder threads={args.encode_threads or 'one per core'}, "
          f"{args.frames} frames, load {os.getloadavg()[0]:.2f} (1 min) at the start")

    def cell(ms):
        return f"{ms:6.1f}ms {1e3 / ms:5.0f}/s" if ms else f"{'-':>13s}"

    hdr = (f"{'mesh':12s} {'tris':>6s} {'size':>9s} {'aa':>4s} | {'floor':>13s} | {'gl':>13s} {'/floor':>6s} | "
           f"{'e2e png':>13s} {'/floor':>6s} {'start s':>7s}" + (f" | {'e2e mp4':>13s} {'/floor':>6s}" if args.mp4 else "")
           + f" | {'deform':>7s} {'normals':>7s}")
    print(hdr + "\n" + "-" * len(hdr), flush=True)
    for label, rg in meshes:
        for size in sizes:
            for aa in args.aa.split(","):
                row = bench(label, rg, lib, states, size, aa, args)
                f = row["floor"]
                line = (f"{row['mesh']:12s} {row['triangles']:6d} {row['size']:>9s} {aa:>4s} | {cell(f)} | {cell(row['gl'])} "
                        f"{row['gl'] / f:6.2f} | {cell(row['png'])} {row['png'] / f:6.2f} {row['startup']:7.2f}")
                if args.mp4:
                    line += f" | {cell(row['mp4'])} {row['mp4'] / f:6.2f}"
                line += f" | {row['deform']:5.2f}ms {row['normals']:5.2f}ms"
                print(line, flush=True)
    print(f"# load {os.getloadavg()[0]:.2f} (1 min) at the end")
    if not args.skip_appearance:
        print(f"# the appearance maps' cost (--appearance), {args.frames} frames of the smile, best of 4 alternated rounds, "
              f"load {os.getloadavg()[0]:.2f}", flush=True)
        appearance_cost(rig, lib, states, sizes[0], args.aa.split(",")[0], args)
        print(f"# load {os.getloadavg()[0]:.2f} (1 min) at the end")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=48)
    ap.add_argument("--sizes", default="640x480,1920x1080")
    ap.add_argument("--aa", default="fxaa,msaa", help="comma-separated: fxaa, msaa, none")
    ap.add_argument("--gl", default="auto")
    ap.add_argument("--levels", type=int, default=2)
    ap.add_argument("--mp4", action="store_true", help="also time the MP4 (H.264) output end to end")
    ap.add_argument("--skip-big", action="store_true", help="only the default face")
    ap.add_argument("--appearance", action="store_true", help="the colour map's and wrinkles' cost instead")
    ap.add_argument("--skip-appearance", action="store_true", help="no appearance section at the end")
    ap.add_argument("--threads", default="", help="comma-separated thread counts, one child run each (e.g. 1,2)")
    ap.add_argument("--encode-threads", type=int, default=0, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if not args.threads:
        run(args)
        return
    base, skip = [], False
    for a in sys.argv[1:]:  # the same arguments without --threads
        if skip or a.startswith("--threads="):
            skip = False
            continue
        if a == "--threads":
            skip = True
            continue
        base.append(a)
    counts = args.threads.split(",")
    for i, n in enumerate(counts):
        env = dict(os.environ, LP_NUM_THREADS=n)
        last = i == len(counts) - 1 or args.skip_appearance
        subprocess.run([sys.executable, __file__, *base, "--encode-threads", n, *([] if last else ["--skip-appearance"])],
                       env=env, check=True)


if __name__ == "__main__":
    main()
