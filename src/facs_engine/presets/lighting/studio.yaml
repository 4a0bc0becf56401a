# The renderer's original rig (plugins/gl_scene.py, "studio"): a warm key from the upper left, a cool
# fill from the right, a rim from behind, full cavity darkening. Dramatic; the eye sockets go dark.
schema_version: 1
lighting: studio
description: key from the upper left, fill from the right, rim from behind; full cavity darkening
key: {direction: [-0.45, 0.55, 0.70], color: [1.00, 0.97, 0.92], intensity: 1.15}
fill: {direction: [0.70, 0.05, 0.55], color: [0.85, 0.90, 1.00], intensity: 0.35}
rim: {direction: [0.10, 0.40, -0.90], color: [1.0, 1.0, 1.0], intensity: 0.25}
sky: [0.30, 0.32, 0.36]
ground: [0.14, 0.12, 0.11]
occlusion: 1.0
occlusion_floor: {teeth: 0.7, eyes: 0.55}
