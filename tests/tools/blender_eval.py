"""Run by the Blender test in a subprocess (bpy as a module): import a .glb, report its shape keys and
the evaluated mesh at given frames.

python blender_eval.py FILE.glb OUT.npz FPS FRAME... [--shot PNG]  ->  OUT.npz: names (shape keys),
rest (V, 3) and frame_<k> (V, 3) evaluated world positions in glTF axes (Y up), metres; with --shot, a
Cycles (CPU) render of the last frame from the front (the README's picture).
"""

import math
import sys

import bpy
import numpy as np


def main() -> None:
    args = sys.argv[1:]
    shot = None
    if "--shot" in args:
        k = args.index("--shot")
        shot = args[k + 1]
        del args[k : k + 2]
    path, out, fps, frames = args[0], args[1], float(args[2]), [int(f) for f in args[3:]]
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
    if shot:
        render_front(scene, shot)
        img = bpy.data.images.load(shot)
        px = np.asarray(img.pixels[:], dtype=np.float32).reshape(img.size[1], img.size[0], img.channels)
        result["shot"] = px[..., :3]
    np.savez(out, **result)


def render_front(scene, png: str, size: int = 360) -> None:
    """A front view of the current frame: camera 75 cm in front (Blender's -Y), one sun, grey world."""
    cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(cam)
    cam.location = (0.0, -0.75, 0.0)
    cam.rotation_euler = (math.radians(90), 0.0, 0.0)
    scene.camera = cam
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    scene.collection.objects.link(sun)
    sun.rotation_euler = (math.radians(60), 0.0, math.radians(-20))
    sun.data.energy = 3.0
    world = bpy.data.worlds.new("world")
    world.color = (0.18, 0.18, 0.2)
    scene.world = world
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 8
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.filepath = png
    bpy.ops.render.render(write_still=True)


main()
