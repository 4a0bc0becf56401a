# Flat, even lighting for experiment stimuli (psychologists show faces at fixed, even light): the
# light comes from the camera, the ambient is the same from every side, no cavity darkening and no
# highlights, so only the face's shape and colour (brows, lips, wrinkles) tell the expression.
schema_version: 1
lighting: lab
description: flat even light from the camera; uniform ambient; no cavity darkening, no specular
shading: gouraud
key: {direction: [0.0, 0.0, 1.0], color: [1.0, 1.0, 1.0], intensity: 0.45}
sky: [0.58, 0.58, 0.58]
ground: [0.58, 0.58, 0.58]
occlusion: 0.0
specular: 0.0
background: [0.5, 0.5, 0.5]
