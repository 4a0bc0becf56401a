"""The gallery: renders of the shipped default face into docs/gallery/*.png (headless OpenGL).

    neutral_{front,top,side,perspective}.png, neutral_four.png   the paper's four views (§1.1)
    smile_{a,b,c,d,e}.png, smile_stages.png                      the smile at 0, 25, 50, 75, 100 % (Fig. 5 a-e)
    au10_neutral.png, au10.png, au10_compare.png                 the upper lip raiser AU10 (Fig. 4)
    subdivision_before_after.png                                 a locally refined region, wire and shaded (§1.2)

Usage: scripts/gallery [OUT_DIR]   (default docs/gallery)
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from contact_sheet import gap
from facs_engine.api import default_plugins, load_library, load_rig, resolve_target
from facs_engine.intensity import parse_au_list
from facs_engine.rig import Rig
from facs_engine.scheduler import Scheduler
from facs_engine.subdivision import refine_face
from facs_engine_plugins.gl.camera import VIEWS
from facs_engine_plugins.gl.scene import SceneRenderer
from facs_engine_plugins.gl.skin_maps import SkinMaps
from facs_engine_plugins.png import write_png

#: the region refined in the subdivision figure: nose to chin, midline to the cheek
REFINED = [{"rows": (26, 44), "cols": (0, 10), "levels": 1}]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Render the main gallery (headless OpenGL).")
    ap.add_argument("out", nargs="?", default="docs/gallery", type=Path)
    out = ap.parse_args(argv).out
    out.mkdir(parents=True, exist_ok=True)
    lib = load_library()
    rig = load_rig(library=lib)
    creases = rig.face.lattice.creases
    maps = SkinMaps.from_rig(rig)  # the colour map and wrinkles
    written = []

    def save(name, img):
        write_png(out / name, img, level=9)
        written.append(out / name)

    # The four views of the neutral face, one by one and as the 2x2 layout.
    r = SceneRenderer(rig.mesh, width=480, height=480, supersample=2, creases=creases, maps=maps)
    for view in VIEWS:
        save(f"neutral_{view}.png", r.image(rig.rest, view))
    r.release()
    r = SceneRenderer(rig.mesh, width=800, height=800, supersample=2, creases=creases, maps=maps)
    save("neutral_four.png", r.image(rig.rest, "four"))
    r.release()

    # The smile in five stages: the start state (0 %), then the timeline's frames at 25, 50, 75, 100 %.
    r = SceneRenderer(rig.mesh, width=360, height=420, supersample=2, creases=creases, maps=maps)
    if "smile" in lib.timelines:
        t = resolve_target("smile", lib)
        frames = [(f.vertices, f.intensities) for f in Scheduler(rig, lib).frames(t.states, t.fps)]
        n = len(frames)
        stages = [(rig.rest, {})] + [frames[max(0, round(p * n) - 1)] for p in (0.25, 0.5, 0.75, 1.0)]
        imgs = []
        for letter, (verts, intensities) in zip("abcde", stages):
            img = r.image(verts, "front", intensities=intensities)
            save(f"smile_{letter}.png", img)
            imgs.append(img)
        strip = [imgs[0]]
        for img in imgs[1:]:
            strip += [gap(img.shape[0]), img]
        save("smile_stages.png", np.hstack(strip))
    else:
        print("no smile timeline in the library: skipped the smile stages", file=sys.stderr)

    # AU10 (upper lip raiser): neutral vs AU10 at full intensity, lower face close up.
    au10 = rig.pose(parse_au_list("AU10")).vertices
    cam = r.camera("front")
    nose = rig.landmark(rig.rest, "subnasale") if "subnasale" in rig.face.landmarks else np.array(cam.target)
    cam = replace(cam, target=(0.0, float(nose[1]) - 1.0, cam.target[2]), half_height=cam.half_height * 0.42)
    a, b = r.image(rig.rest, cam, intensities={}), r.image(au10, cam, intensities=parse_au_list("AU10"))
    save("au10_neutral.png", a)
    save("au10.png", b)
    save("au10_compare.png", np.hstack([a, gap(a.shape[0]), b]))
    r.release()

    # Local subdivision (paper §1.2), wire and shaded, before and after: the surface is the same,
    # the lattice denser where the detail is.
    fine = Rig(refine_face(rig.face, REFINED), lib.action_units(), default_plugins().actuator_kinds())
    pair = []
    for rg in (rig, fine):
        rr = SceneRenderer(rg.mesh, width=420, height=420, supersample=2, creases=rg.face.lattice.creases,
                           maps=SkinMaps.from_rig(rg))
        cam = rr.camera("front")
        cam = replace(cam, target=(0.0, float(nose[1]) - 1.5, cam.target[2]), half_height=cam.half_height * 0.45)
        pair += [rr.image(rg.rest, cam, wireframe=True), rr.image(rg.rest, cam)]
        rr.release()
    save("subdivision_before_after.png",
         np.hstack([pair[0], gap(420), pair[1], gap(420, 24), pair[2], gap(420), pair[3]]))
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
