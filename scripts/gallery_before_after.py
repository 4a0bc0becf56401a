"""Before/after sheet of the fidelity work (issue 9): the same shots rendered by an older checkout of the
project ("before") and by this one ("after"), side by side.

The "before" images are rendered by a subprocess that imports the older checkout's ``facs_engine``,
``facs_engine_plugins`` and ``au_library`` (through a folder of links put first on PYTHONPATH), so the
two columns differ only by the code and data of the two trees. Make the older checkout with e.g.
``git worktree add --detach /tmp/before <commit>``.

Usage: scripts/gallery_before_after --before /tmp/before [OUT_PNG]   (default docs/gallery/fidelity_before_after.png)
       scripts/gallery_before_after --before /tmp/before --shots mouth docs/gallery/teeth_before_after.png
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
W = H = 260
#: (label, AUs or an expression name or None for rest, camera)
SHOTS = [
    ("neutral", None, "face"), ("AU1", "AU1", "face"), ("AU2", "AU2", "face"), ("AU1+2", "AU1+AU2", "face"),
    ("AU4", "AU4", "face"), ("AU5", "AU5", "eyes"), ("AU6", "AU6", "face"), ("AU9", "AU9", "face"),
    ("AU14", "AU14", "mouth"), ("AU15", "AU15", "face"), ("AU17", "AU17", "side"), ("AU18", "AU18", "mouth"),
    ("AU18 side", "AU18", "side"), ("AU22", "AU22", "mouth"), ("AU22 side", "AU22", "side"), ("AU25", "AU25", "mouth"),
    ("AU28", "AU28", "mouth"), ("AU43", "AU43", "eyes"), ("AU45", "AU45", "eyes"), ("AU63", "AU63", "eyes"),
    ("AU64", "AU64", "eyes"),
    ("happiness", "happiness", "face"), ("sadness", "sadness", "face"), ("surprise", "surprise", "face"),
    ("fear", "fear", "face"), ("anger", "anger", "face"), ("disgust", "disgust", "face"), ("contempt", "contempt", "face"),
]

#: the open mouth and its teeth: closed lips, parted lips, jaw drop, mouth stretch, the emotions that open it
MOUTH_SHOTS = [
    ("neutral", None, "front"), ("AU23", "AU23", "front"), ("AU24", "AU24", "front"), ("AU25C", "AU25C", "front"),
    ("AU26C", "AU26C", "front"), ("AU26", "AU26", "front"), ("AU25+26", "AU25+AU26", "front"), ("AU27", "AU27", "front"),
    ("AU26 face", "AU26", "face"), ("AU27 face", "AU27", "face"), ("AU26 side", "AU26", "side"), ("AU25 mouth", "AU25", "mouth"),
    ("surprise", "surprise", "face"), ("fear", "fear", "face"), ("happiness", "happiness", "face"), ("yawn", "yawn", "face"),
]
SHOT_SETS = {"fidelity": SHOTS, "mouth": MOUTH_SHOTS}


def render_shots(npz: Path, shots: str = "fidelity") -> None:
    """Render a SHOT_SETS entry with whatever facs_engine is importable; save them as arrays in ``npz``."""
    from facs_engine.api import load_library, load_rig
    try:  # today's renderer, or the one module it was before the split (an older checkout's "before")
        from facs_engine_plugins.gl.camera import Camera
        from facs_engine_plugins.gl.scene import SceneRenderer
    except ImportError:
        from facs_engine_plugins.gl_scene import Camera, SceneRenderer

    cams = {
        "face": Camera((0.0, -3.0, 8.0), 12.0, 4.0, 60.0, True, 8.6, 30.0, 20.0),
        "eyes": Camera((0.0, 0.9, 8.0), 0.0, 0.0, 60.0, True, 5.4, 30.0, 20.0),
        "mouth": Camera((0.9, -7.3, 9.0), 35.0, 4.0, 60.0, True, 3.2, 30.0, 20.0),
        "side": Camera((0.0, -6.5, 9.0), 90.0, 0.0, 60.0, True, 4.5, 30.0, 20.0),
        "front": Camera((0.0, -7.3, 9.0), 0.0, 0.0, 60.0, True, 3.0, 30.0, 20.0),
    }
    try:
        lib = load_library()
        rig = load_rig(library=lib)
    except Exception:  # an older checkout whose actuator kinds were plugin modules this install doesn't list
        plugins = _with_old_actuator_plugins()
        lib = load_library(plugins=plugins)
        rig = load_rig(library=lib, plugins=plugins)
    try:  # the colour map and wrinkles, where the checkout has them
        from facs_engine_plugins.gl.skin_maps import SkinMaps

        extra = {"maps": SkinMaps.from_rig(rig)}
    except ImportError:
        extra = {}
    r = SceneRenderer(rig.mesh, width=W, height=H, samples=4, supersample=2, creases=rig.face.lattice.creases, **extra)
    imgs = {}
    try:
        for name, aus, cam in SHOT_SETS[shots]:
            if aus is None:
                v = rig.rest
            elif aus in lib.expressions:
                v = rig.pose(lib.expression_aus(aus)).vertices
            else:
                v = rig.pose(aus).vertices
            if extra:  # this frame's wrinkles
                from facs_engine.intensity import parse_au_list

                r.set_intensities({} if aus is None else lib.expression_aus(aus) if aus in lib.expressions else parse_au_list(aus))
            imgs[name] = r.image(v, cams[cam])
    finally:
        r.release()
    np.savez_compressed(npz, **imgs)


def _with_old_actuator_plugins():
    """default_plugins() plus an older checkout's ``eyelid`` and ``sphincter`` plugin modules."""
    import importlib

    from facs_engine.api import default_plugins

    plugins = default_plugins()
    for name in ("eyelid", "sphincter"):
        try:
            module = importlib.import_module(f"facs_engine_plugins.{name}")
        except ImportError:
            continue
        if not plugins.pm.is_registered(module):
            plugins.pm.register(module)
    return plugins


def _render_in(tree: Path, npz: Path, shots: str) -> None:
    """Run render_shots in a subprocess that imports the checkout ``tree``."""
    with tempfile.TemporaryDirectory() as links:
        for name, sub in (("facs_engine", "src/facs_engine"), ("facs_engine_plugins", "plugins"),
                          ("facs_engine_au_library", "au_library")):
            os.symlink(tree / sub, Path(links) / name)
        env = dict(os.environ, PYTHONPATH=os.pathsep.join([links, str(HERE)]))
        subprocess.run([sys.executable, str(Path(__file__).resolve()), "--render-only", str(npz), "--shots", shots],
                       env=env, check=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Before/after sheet of two checkouts' renders.")
    ap.add_argument("out", nargs="?", default="docs/gallery/fidelity_before_after.png", type=Path)
    ap.add_argument("--before", type=Path, help="the older checkout (a git worktree)")
    ap.add_argument("--shots", choices=sorted(SHOT_SETS), default="fidelity", help="which shots (default fidelity)")
    ap.add_argument("--render-only", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.render_only:
        render_shots(args.render_only, args.shots)
        return 0
    if not args.before or not (args.before / "src" / "facs_engine").is_dir():
        ap.error("--before must name a checkout of the project (with src/facs_engine)")
    from contact_sheet import grid, label, sheet
    from facs_engine_plugins.png import write_png

    with tempfile.TemporaryDirectory() as tmp:
        before_npz, after_npz = Path(tmp) / "before.npz", Path(tmp) / "after.npz"
        _render_in(args.before.resolve(), before_npz, args.shots)
        render_shots(after_npz, args.shots)
        before, after = np.load(before_npz), np.load(after_npz)
        pairs = [sheet([[label(before[n].copy(), f"{n} before"), label(after[n].copy(), "after")]], spacing=2)
                 for n, _, _ in SHOT_SETS[args.shots]]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_png(args.out, grid(pairs, 4, spacing=10), level=9)
    print("wrote", args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
