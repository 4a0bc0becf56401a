# The default: a neutral face must read as neutral. The key sits just above the camera on the
# midline (symmetric: no side of the face darker), a fill from just below the camera lifts the eye
# sockets and the underside of the brow, the ground ambient is brighter, and the cavity darkening
# is kept at under half strength: together they remove the dark rings round the eyes that read as
# a squint, while the brow, nose and lips still model. Gouraud shading, as in the paper.
schema_version: 1
lighting: default
description: near-frontal symmetric key, low fill from below the camera, light cavity darkening
shading: gouraud
key: {direction: [0.0, 0.40, 1.0], color: [1.00, 0.97, 0.93], intensity: 1.0}
fill: {direction: [0.0, -0.45, 1.0], color: [0.92, 0.95, 1.00], intensity: 0.32}
rim: {direction: [0.0, 0.40, -0.90], color: [1.0, 1.0, 1.0], intensity: 0.15}
sky: [0.34, 0.35, 0.38]
ground: [0.22, 0.20, 0.19]
occlusion: 0.4
occlusion_floor: {teeth: 0.75, eyes: 0.8}
specular: 0.8
