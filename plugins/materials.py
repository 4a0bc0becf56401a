"""The materials of the head, shared by every back end, so an exported OBJ looks like our renders.

Each entry: sRGB diffuse colour, specular strength (0..1, also the MTL's Ks), shininess (Phong
exponent, also the MTL's Ns).
"""

MATERIALS: dict[str, tuple[tuple[float, float, float], float, float]] = {
    "skin": ((0.86, 0.66, 0.56), 0.06, 14.0),
    "lips": ((0.74, 0.44, 0.42), 0.10, 24.0),
    "sclera": ((0.93, 0.92, 0.89), 0.45, 60.0),
    "iris": ((0.30, 0.45, 0.25), 0.45, 60.0),
    "pupil": ((0.015, 0.015, 0.015), 0.45, 60.0),
    "teeth": ((0.92, 0.89, 0.80), 0.25, 40.0),
}
#: For a material name no entry knows (a plugin's part, say).
OTHER_MATERIAL = ((0.6, 0.6, 0.6), 0.1, 20.0)
