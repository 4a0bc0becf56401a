"""Benchmark the headless renderer: frames/s split into deform / normals / draw+readback / encode.

    python benchmarks/render.py [--frames 24] [--samples 4] [--gl auto] [--sizes 640x480,1920x1080]
                                [--levels 2] [--mp4]

Meshes: the shipped default face, and the default face refined by corner cutting over the whole
lattice (``facs_engine.subdivision.refine_face``, ``--levels`` levels: 2 gives > 100k triangles).
Frames are the shipped ``smile`` timeline (repeated or cut to ``--frames``).

Stages, each in milliseconds per frame and as frames/s of that stage alone:

* deform: ``Rig.solve`` + ``Rig.deform`` per frame (an upper bound of the frame poser's work, which
  solves only the key states and interpolates their coefficients);
* normals: ``VertexNormals`` (the crease rule included), inside ``SceneRenderer.set_vertices``;
* gl: upload of the changed blocks + draw + resolve + sRGB pass + readback (``glFinish``-bounded);
* encode: PNG (zlib level 2, the back end's default) of the image on one core; with ``--mp4`` also the H.264 pipe.

``--appearance``: instead, the cost of the colour map and the wrinkles (plugins/gl/skin_maps.py):
renderers without and with the maps on the same frames (the colour map alone; with the smile's
wrinkles, AU6's and AU12's; and every region at weight 1, the worst case), rounds alternated in one process, gl ms/frame and ratios.

The back end runs encode in worker threads, so its wall rate is bounded by the slowest of
(deform + normals + gl) and encode / threads, not by their sum.
"""

from __future__ import annotations

import argparse
import os
import platform
import time


from facs_engine.api import load_library, resolve_target
from facs_engine.formats.png import encode_png
from facs_engine.rig import Rig, load_rig
from facs_engine_plugins.gl.scene import SceneRenderer


def refined_rig(lib, levels: int) -> Rig:
    from facs_engine.subdivision import refine_face

    face = lib.face(None)
    n, m = face.lattice.shape
    step = {"rows": [0, n - 1], "cols": [0, m - 1], "levels": levels}
    big = refine_face(face, [step], validate=False)
    return load_rig(big, lib)


def bench(label: str, rig: Rig, states: list, size: tuple[int, int], args) -> dict:
    w, h = size
    t0 = time.perf_counter()
    r = SceneRenderer(rig.mesh, width=w, height=h, samples=args.samples, creases=rig.face.lattice.creases, gl=args.gl)
    setup = time.perf_counter() - t0
    # deform
    t0 = time.perf_counter()
    poses = []
    for s in states:
        c, _, _, rot = rig.solve(s)
        poses.append(rig.deform(c, rot))
    deform = (time.perf_counter() - t0) / len(states)
    # warm up
    r.image(poses[0])
    r.timings.__init__()
    normals = gl = enc = 0.0
    images = []
    for v in poses:
        t0 = time.perf_counter()
        r.set_vertices(v)
        t1 = time.perf_counter()
        r.render("front")
        img = r.read()
        t2 = time.perf_counter()
        gl += (t2 - t1)
        images.append(img)
    normals = r.timings.normals / len(poses)
    upload = r.timings.upload / len(poses)
    gl = gl / len(poses) + upload
    t0 = time.perf_counter()
    for img in images[: min(len(images), 8)]:
        encode_png(img, 2)
    enc = (time.perf_counter() - t0) / min(len(images), 8)
    mp4 = None
    if args.mp4:
        import subprocess

        import imageio_ffmpeg

        cmd = [imageio_ffmpeg.get_ffmpeg_exe(), "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
               "-s", f"{w}x{h}", "-r", "24", "-i", "-", "-c:v", "libx264", "-preset", "veryfast", "-crf", "18",
               "-pix_fmt", "yuv420p", "-f", "null", "-"]  # fmt: skip
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdin=subprocess.PIPE)
        for img in images:
            p.stdin.write(img.tobytes())
        p.stdin.close()
        p.wait()
        mp4 = (time.perf_counter() - t0) / len(images)
    tris = len(rig.mesh.triangles)
    r.release()
    row = dict(mesh=label, triangles=tris, size=f"{w}x{h}", setup_s=setup, deform=deform, normals=normals, upload=upload,
               gl=gl, png=enc, mp4=mp4)
    return row


def appearance_overhead(rig: Rig, states: list, size: tuple[int, int], args, rounds: int = 5) -> None:
    """gl ms/frame (upload + draw + readback) without maps, with maps (the frames' wrinkles), and with
    every wrinkle region at weight 1; the three renderers take turns, ``rounds`` times, best round kept."""
    import numpy as np

    from facs_engine_plugins.gl.skin_maps import SkinMaps

    w, h = size
    maps = SkinMaps.from_rig(rig)
    poses = [rig.pose(s).vertices for s in states]
    kinds = {"plain": None, "colour map": maps, "maps": maps, "all wrinkles": maps}
    rs = {k: SceneRenderer(rig.mesh, width=w, height=h, samples=args.samples, creases=rig.face.lattice.creases, gl=args.gl,
                           maps=m, appearance=m is not None) for k, m in kinds.items()}
    every = np.ones((len(maps.baked.atlas.regions), 2), np.float32)
    best = {k: float("inf") for k in rs}
    try:
        for k, r in rs.items():  # warm up
            r.image(poses[0], "front")
        for _ in range(rounds):
            for k, r in rs.items():
                t0 = time.perf_counter()
                for v, s in zip(poses, states):
                    r.set_vertices(v)
                    if k == "all wrinkles":
                        r.set_wrinkle_weights(every)
                    else:
                        r.set_intensities(s if k == "maps" else {})
                    r.render("front")
                    r.read()
                best[k] = min(best[k], (time.perf_counter() - t0) / len(poses))
    finally:
        for r in rs.values():
            r.release()
    base = best["plain"]
    for k, sec in best.items():
        print(f"{w}x{h} {k:13s} {sec * 1000:7.2f} ms/frame  x{sec / base:.3f}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=24)
    ap.add_argument("--samples", type=int, default=4)
    ap.add_argument("--gl", default="auto")
    ap.add_argument("--sizes", default="640x480,1920x1080")
    ap.add_argument("--levels", type=int, default=2)
    ap.add_argument("--mp4", action="store_true")
    ap.add_argument("--skip-big", action="store_true")
    ap.add_argument("--appearance", action="store_true", help="measure the colour map's and wrinkles' cost instead")
    args = ap.parse_args()
    lib = load_library()
    rig = load_rig(None, lib)
    target = resolve_target("smile" if "smile" in lib.timelines else None, lib)
    smile = list(target.plan)  # each frame's AU intensities
    states = (smile * (args.frames // max(len(smile), 1) + 1))[: args.frames]
    sizes = [tuple(int(x) for x in s.split("x")) for s in args.sizes.split(",")]
    if args.appearance:
        print(f"# load {os.getloadavg()[0]:.2f}, MSAA {args.samples}, {args.frames} frames of the smile, best of 5 alternated rounds")
        for size in sizes:
            appearance_overhead(rig, states, size, args)
        return
    meshes = [("default", rig)]
    if not args.skip_big:
        meshes.append((f"refined x{args.levels}", refined_rig(lib, args.levels)))
    print(f"# {platform.machine()} {os.cpu_count()} cpus, python {platform.python_version()}, load {os.getloadavg()[0]:.2f}, "
          f"MSAA {args.samples}, {args.frames} frames, gl={args.gl}")
    hdr = f"{'mesh':14s} {'tris':>7s} {'size':>9s} | {'deform':>13s} {'normals':>13s} {'gl (draw+rb)':>13s} {'png':>13s}" + (
        f" {'mp4':>13s}" if args.mp4 else "")
    print(hdr + "\n" + "-" * len(hdr))

    def cell(sec):
        return f"{sec * 1000:6.1f}ms {1 / sec:5.0f}/s" if sec else f"{'-':>13s}"

    for label, rg in meshes:
        for size in sizes:
            row = bench(label, rg, states, size, args)
            line = (f"{row['mesh']:14s} {row['triangles']:7d} {row['size']:>9s} | {cell(row['deform'])} {cell(row['normals'])} "
                    f"{cell(row['gl'])} {cell(row['png'])}")
            if args.mp4:
                line += f" {cell(row['mp4'])}"
            print(line, flush=True)


if __name__ == "__main__":
    main()
