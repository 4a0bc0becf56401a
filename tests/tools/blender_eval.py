"""Run by the Blender test in a subprocess (bpy as a module): import a .glb, report its shape keys and
the evaluated mesh at given frames.

python blender_eval.py FILE.glb OUT.npz FPS FRAME...  ->  OUT.npz: names (shape keys), rest (V, 3) and
frame_<k> (V, 3) evaluated world positions in glTF axes (Y up), metres.
"""

import sys

import bpy
import numpy as np


def main() -> None:
    path, out, fps, frames = sys.argv[1], sys.argv[2], float(sys.argv[3]), [int(f) for f in sys.argv[4:]]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = int(round(fps))
    bpy.ops.import_scene.gltf(filepath=path)
    # The importer may add small helper meshes (bone display shapes); the head is the skinned one.
    meshes = [o for o in scene.objects if o.type == "MESH" and any(m.type == "ARMATURE" for m in o.modifiers)]
    meshes = meshes or [o for o in scene.objects if o.type == "MESH"]
    obj = max(meshes, key=lambda o: len(o.data.vertices))
    keys = obj.data.shape_keys
    names = [k.name for k in keys.key_blocks][1:] if keys else []
    result = {"names": np.array(names), "start": scene.frame_start, "end": scene.frame_end}

    def evaluated() -> np.ndarray:
        deps = bpy.context.evaluated_depsgraph_get()
        ev = obj.evaluated_get(deps)
        m = ev.to_mesh()
        co = np.empty(len(m.vertices) * 3)
        m.vertices.foreach_get("co", co)
        ev.to_mesh_clear()
        co = co.reshape(-1, 3) @ np.asarray(obj.matrix_world)[:3, :3].T + np.asarray(obj.matrix_world)[:3, 3]
        return np.c_[co[:, 0], co[:, 2], -co[:, 1]]  # Blender Z up -> glTF Y up

    rest = np.empty(len(obj.data.vertices) * 3)
    obj.data.vertices.foreach_get("co", rest)
    rest = rest.reshape(-1, 3)
    result["rest"] = np.c_[rest[:, 0], rest[:, 2], -rest[:, 1]]
    for f in frames:
        scene.frame_set(f)
        result[f"frame_{f}"] = evaluated()
    np.savez(out, **result)


main()
