"""The README's screenshots of the editor: ``python -m facs_engine_plugins.editor.gallery [FOLDER]``
(needs a display: ``xvfb-run -a``). Writes four_views.png (the shipped head, the mouth row current)
and muscle.png (zygomaticus major selected: its block, fibre and radius, AU12 previewed)."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path


def main(folder: str = "docs/gallery/editor") -> None:
    from .app import Editor

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp, Editor.open(str(Path(tmp) / "my_face.yaml"), width=1400, height=860) as ed:
        ed.select(row=35)
        ed.select(points=[(27, 0)])
        ed.session.row = 35
        ed.screenshot("window", out / "four_views.png")
        ed.select(points=[], muscle="zygomaticus_major")
        ed.preview({"AU12": 0.8})
        for _ in range(2):  # an auto-sized ImGui window shows from its second frame
            ed.draw()
            ed.window.swap()
        ed.screenshot("window", out / "muscle.png")
    print(out / "four_views.png", out / "muscle.png")


if __name__ == "__main__":
    main(*sys.argv[1:])
