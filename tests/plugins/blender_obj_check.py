"""Run by Blender's Python (``bpy``) in a subprocess of test_obj_blender.py: import an OBJ sequence's
first frame with the default importer settings, put a Mesh Cache modifier on each object, and save what
Blender evaluates at some frames.

    python blender_obj_check.py OUT_DIR FRAME [FRAME ...]

Writes OUT_DIR/blender.json (object names, world matrices, vertex counts),
OUT_DIR/blender_<object>_file.npy (V, 3) the positions Blender read from the file, and
OUT_DIR/blender_<object>_<frame>.npy (V, 3) evaluated local positions.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import bpy
import numpy as np


def main(out: Path, frames: list[int]) -> None:
    manifest = json.loads((out / "manifest.json").read_text())
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.obj_import(filepath=str(out / manifest["frames"][0]["file"]))  # the defaults a user gets
    fmt = {"pc2": "PC2", "mdd": "MDD"}
    report = {"objects": {}}
    for obj in bpy.data.objects:
        report["objects"][obj.name] = {
            "matrix_world": [list(row) for row in obj.matrix_world],
            "vertices": len(obj.data.vertices),
            "uv_layers": list(obj.data.uv_layers.keys()),
            "materials": [m.name for m in obj.data.materials],
        }
        co = np.empty(len(obj.data.vertices) * 3, dtype=np.float32)  # as read from the file, before any modifier
        obj.data.vertices.foreach_get("co", co)
        np.save(out / f"blender_{obj.name}_file.npy", co.reshape(-1, 3))
        cache = manifest["caches"].get(obj.name)
        if cache:
            mod = obj.modifiers.new("facs-engine", "MESH_CACHE")
            mod.cache_format = fmt[cache.rsplit(".", 1)[1]]
            mod.filepath = str(out / cache)
    scene = bpy.context.scene
    for k in frames:
        scene.frame_set(k)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        for obj in bpy.data.objects:
            mesh = obj.evaluated_get(depsgraph).to_mesh()
            co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
            mesh.vertices.foreach_get("co", co)
            np.save(out / f"blender_{obj.name}_{k}.npy", co.reshape(-1, 3))
            obj.evaluated_get(depsgraph).to_mesh_clear()
    (out / "blender.json").write_text(json.dumps(report))


if __name__ == "__main__":
    main(Path(sys.argv[1]), [int(a) for a in sys.argv[2:]])
