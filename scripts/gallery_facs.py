"""The FACS gallery: contact sheets of the shipped AU inventory and the basic emotions, rendered with
the headless OpenGL back end's renderer.

    docs/gallery/facs/aus_upper.png      upper-face AUs (1-7, 41-46):   neutral | C | E, face close-up
    docs/gallery/facs/aus_lower.png      lower-face AUs (9-28):         neutral | C | E, mouth close-up
    docs/gallery/facs/aus_head_eyes.png  head and eye AUs (51-64):      neutral | C | E, whole head
    docs/gallery/facs/emotions.png       neutral and the seven basic emotions (EMFACS prototypes)
    docs/gallery/facs/more.png           Duchenne vs social smile, pain, blink, yawn, visemes, contempt_trace
    docs/gallery/facs/AUnn.png           one row per AU: neutral | C | E (AU46 as the wink L46)
    docs/gallery/facs/wrinkles.png       every AU that names wrinkles: its region close up, neutral | E

Usage: scripts/gallery_facs [OUT_DIR] [--only AU1,AU43,...]   (default docs/gallery/facs)
"""

from __future__ import annotations

import argparse
from pathlib import Path

from contact_sheet import grid, label, sheet
from facs_engine.api import load_library, load_rig
from facs_engine.intensity import parse_au_list
from facs_engine_plugins.gl.camera import Camera
from facs_engine_plugins.gl.scene import SceneRenderer
from facs_engine_plugins.gl.skin_maps import SkinMaps
from facs_engine_plugins.png import write_png

W, H = 300, 300
#: close-up cameras (orthographic, from the front, slightly from the side for depth cues)
CAMS = {
    "face": Camera((0.0, -3.0, 8.0), 12.0, 4.0, 60.0, True, 8.6, 30.0, 20.0),
    "eyes": Camera((0.0, 0.9, 8.0), 10.0, 4.0, 60.0, True, 4.6, 30.0, 20.0),
    "mouth": Camera((0.9, -7.3, 9.0), 35.0, 4.0, 60.0, True, 3.2, 30.0, 20.0),
    "head": Camera((0.0, -1.5, 0.0), 20.0, 8.0, 80.0, True, 15.0, 30.0, 25.0),
}
UPPER = [1, 2, 4, 5, 6, 7, 41, 42, 43, 44, 45, 46]
LOWER = [9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 20, 22, 23, 24, 25, 26, 27, 28]
HEAD = [51, 52, 53, 54, 55, 56, 57, 58, 61, 62, 63, 64]
EMOTIONS = ["happiness", "sadness", "surprise", "fear", "anger", "disgust", "contempt"]
MORE = ["duchenne_smile", "social_smile", "pain", "blink", "yawn",
        "viseme_a", "viseme_o", "viseme_u", "viseme_m", "viseme_f", "contempt_trace"]


#: the wrinkle close-ups: landmark at the centre, yaw (degrees), half height (cm)
WRINKLE_CAMS = {
    1: ("glabella", 0.0, 3.6, 3.2), 2: ("mid_brow.L", 20.0, 3.6, 3.2), 4: ("glabella", 0.0, 2.6, 0.0),
    6: ("outer_eye_corner.L", 40.0, 2.6, 0.0), 9: ("nasion", 0.0, 2.8, -1.6), 11: ("nasolabial.L", 25.0, 2.8, 0.0),
    12: ("nasolabial.L", 25.0, 2.8, 0.0), 13: ("nasolabial.L", 25.0, 2.8, 0.0), 14: ("mouth_corner.L", 30.0, 2.4, 0.0),
    17: ("chin", 0.0, 2.6, 0.5),
}  # fmt: skip


def wrinkle_cam(rig, n: int) -> Camera:
    """A close-up on the skin AU n wrinkles (ortho; the landmark raised by the table's last column, cm)."""
    mark, yaw, half, up = WRINKLE_CAMS.get(n, ("nose_tip", 0.0, 6.0, 0.0))
    p = rig.landmark(rig.rest, mark)
    return Camera((float(p[0]), float(p[1]) + up, float(p[2])), yaw, 0.0, 60.0, True, half, 30.0, 20.0)


def cam_for(n: int) -> str:
    """The close-up that shows AU n."""
    if n in (61, 62, 63, 64):
        return "eyes"
    if n >= 51:
        return "head"
    if n in UPPER:
        return "eyes" if n in (5, 7, 41, 42, 43, 44, 45, 46) else "face"
    return "mouth" if n in (18, 22, 23, 24, 25, 28) else "face"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Render the FACS contact sheets (headless OpenGL).")
    ap.add_argument("out", nargs="?", default="docs/gallery/facs", type=Path)
    ap.add_argument("--only", help="comma-separated AUs (AU1,AU43,...): write only their AUnn.png")
    args = ap.parse_args(argv)
    only = set(args.only.split(",")) if args.only else None
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    lib = load_library()
    rig = load_rig(library=lib)
    r = SceneRenderer(rig.mesh, width=W, height=H, samples=4, supersample=2, creases=rig.face.lattice.creases,
                      maps=SkinMaps.from_rig(rig))

    def shot(aus, cam):
        if not aus:
            return r.image(rig.rest, cam if isinstance(cam, Camera) else CAMS[cam], intensities={})
        intensities = lib.expression_aus(aus) if aus in lib.expressions else parse_au_list(aus)
        return r.image(rig.pose(intensities).vertices, cam if isinstance(cam, Camera) else CAMS[cam], intensities=intensities)

    def save(name, img):
        write_png(out / name, img, level=9)
        print("wrote", out / name)

    try:
        neutral = {c: label(shot(None, c), "neutral") for c in CAMS}
        for group, numbers in (("aus_upper", UPPER), ("aus_lower", LOWER), ("aus_head_eyes", HEAD)):
            if only is not None and not any(f"AU{n}" in only for n in numbers):
                continue
            rows = []
            for n in numbers:
                if n not in rig.action_units or (only is not None and f"AU{n}" not in only):
                    continue
                cam = cam_for(n)
                name = rig.action_units[n].name
                ref = f"L{n}" if n == 46 else f"AU{n}"  # a wink is one-sided
                row = [neutral[cam].copy(), label(shot(f"{ref}C", cam), f"{ref}C"),
                       label(shot(f"{ref}E", cam), f"{ref}E {name}")]
                save(f"AU{n:02d}.png", sheet([row]))
                rows.append(row)
            if rows and only is None:  # two AUs (neutral|C|E each) per sheet row
                pairs = [rows[i] + (rows[i + 1] if i + 1 < len(rows) else []) for i in range(0, len(rows), 2)]
                save(f"{group}.png", sheet(pairs))
        if only is None:
            cells = [neutral["face"].copy()]
            cells += [label(shot(e, "face"), e) for e in EMOTIONS]
            save("emotions.png", grid(cells, 4))
            cells = [label(shot(e, "face"), e) for e in MORE if e in lib.expressions]
            if cells:
                save("more.png", grid(cells, 5))
            rows = []  # every wrinkle at E, close up: neutral | E, two AUs a row
            for n in sorted(n for n, au in rig.action_units.items() if au.wrinkles):
                cam = wrinkle_cam(rig, n)
                rows.append([label(shot(None, cam), f"AU{n} neutral"), label(shot(f"AU{n}E", cam), f"AU{n}E")])
            if rows:
                save("wrinkles.png", sheet([rows[i] + (rows[i + 1] if i + 1 < len(rows) else []) for i in range(0, len(rows), 2)]))
    finally:
        r.release()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
