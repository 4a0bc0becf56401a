"""A tiny face with an appearance section (fast to bake), shared by the appearance tests."""
# (tests/conftest.py is importable as `conftest`: pytest puts tests/ on sys.path.)

from __future__ import annotations

import copy

import pytest
from conftest import tiny_face_dict

from facs_engine.face_mesh import build_face_mesh
from facs_engine.models.face import FaceRig

APPEARANCE = {
    "base_color": [0.8, 0.6, 0.5],
    "layers": {
        "lips": {
            "color": [0.7, 0.3, 0.3],
            "shape": {"kind": "outline", "points": [[0, 4.6], [1.5, 4.8], [2.2, 5.3], [1.5, 5.8], [0, 5.9]]},
            "fade": [[0, 1.0], [1.5, 1.0], [2.3, 0.4]],
        },
        "brow": {
            "color": [0.2, 0.15, 0.1],
            "shape": {"kind": "band", "points": [[0.6, 2.2], [1.6, 1.9], [2.6, 2.3]], "width": [0.4, 0.5, 0.2],
                      "density": [0.5, 0.9, 0.3]},
        },
        "cheek": {"color": [0.9, 0.5, 0.5], "opacity": 0.4, "shape": {"kind": "blob", "center": [2.5, 4.0], "sigma": [0.6, 0.5]}},
    },
    "wrinkles": {
        "forehead": {
            "pattern": {"kind": "lines", "origin": [0, 1.0], "spacing": 0.4, "width": 0.06},
            "area": {"kind": "outline", "points": [[0, 0.5], [2.0, 0.6], [2.0, 1.6], [0, 1.6]], "softness": 0.2},
            "depth": 0.05, "darken": 0.3,
        },
        "crow": {
            "pattern": {"kind": "radial", "center": [3.2, 3.0], "angles_deg": [-30, 30], "count": 3,
                        "inner": 0.2, "outer": 1.0, "width": 0.06},
            "depth": 0.05,
        },
        "fold": {
            "pattern": {"kind": "fold", "points": [[1.6, 4.2], [2.4, 5.0], [2.6, 6.0]], "width": 0.1, "bulge": 0.5},
            "depth": 0.08, "darken": 0.2,
        },
        "pits": {
            "pattern": {"kind": "pits", "spacing": 0.25, "size": 0.05},
            "area": {"kind": "blob", "center": [0, 6.5], "sigma": [0.5, 0.3]},
            "depth": 0.03,
        },
        "strokes": {
            "pattern": {"kind": "strokes", "strokes": [
                {"points": [[4.0, 2.0], [4.6, 1.8], [5.2, 1.9]], "width": [0.05, 0.05, 0.04], "strength": [1.0, 0.6, 0.0]},
                {"points": [[4.1, 2.3], [4.7, 2.8]], "width": 0.05, "strength": [0.8, 0.0]},
            ]},
            "depth": 0.04, "darken": 0.3,
        },
        "dimple": {"pattern": {"kind": "dimple", "center": [2.8, 5.4], "sigma": [0.15, 0.3]}, "depth": 0.05},
        "bump": {"pattern": {"kind": "bulge", "center": [1.0, 3.0], "sigma": [0.2, 0.2]}, "depth": 0.05},
    },
}


def appearance_face_dict(n: int = 8, m: int = 7) -> dict:
    d = tiny_face_dict(n, m)
    d["appearance"] = copy.deepcopy(APPEARANCE)
    return d


@pytest.fixture
def app_face() -> FaceRig:
    return FaceRig.model_validate(appearance_face_dict())


@pytest.fixture
def app_mesh(app_face):
    return build_face_mesh(app_face)
