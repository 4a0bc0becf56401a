"""The appearance, wrinkle and lighting data: located errors for bad regions, presets that load."""

from __future__ import annotations

import pytest
from appearance_data import appearance_face_dict

from facs_engine.checks import face_findings
from facs_engine.errors import DataError, FacsError
from facs_engine.lighting import lighting_presets, load_lighting
from facs_engine.models.action_unit import ActionUnit
from facs_engine.models.appearance import Appearance
from facs_engine.models.face import FaceRig
from facs_engine.yamlio import parse_document, validate

BAD = """\
base_color: [0.8, 0.6, 0.5]
layers:
  lips:
    color: [0.7, 0.3, 1.4]
    shape: {kind: outline, points: [[0, 1], [1, 1]]}
  brow:
    color: [0.2, 0.1, 0.1]
    shape: {kind: band, points: [[0, 1], [1, 1], [2, 1]], width: [0.3, 0.2]}
    fade: [[1, 1.0], [0.5, 0.0]]
wrinkles:
  forehead:
    pattern: {kind: lines, origin: [0, 1], spacing: 0.4, width: 0.05}
    depth: 0.05
  crow:
    pattern: {kind: radial, center: [1, 1], angles_deg: [0, 30], count: 2, inner: 2, outer: 1, width: 0.1}
    depth: 0.05
    darkn: 0.2
"""


def test_bad_regions_are_reported_at_their_line():
    with pytest.raises(DataError) as exc:
        validate(parse_document(BAD, "bad.yaml"), Appearance)
    text = str(exc.value)
    assert "bad.yaml:4:" in text and "layers.lips.color.2" in text  # colour channel > 1
    assert "bad.yaml:5:" in text and "points" in text  # an outline needs three points
    assert "bad.yaml:8:" in text and "one per point (3)" in text
    assert "bad.yaml:9:" in text and "increasing u" in text
    assert "bad.yaml:12:" in text or "bad.yaml:11:" in text
    assert "needs an area" in text
    assert "inner < outer" in text and "wrinkles.crow.pattern: need" in text  # no union tag in the path
    assert "bad.yaml:17:" in text and "wrinkles.crow.darkn" in text and "did you mean 'darken'" in text


def test_coordinates_outside_the_lattice_are_face_findings():
    d = appearance_face_dict()
    d["appearance"]["wrinkles"]["dimple"]["pattern"]["center"] = [9.0, 5.0]  # m = 7: |u| <= 6
    found = dict(face_findings(FaceRig.model_validate(d)))
    assert ("appearance", "wrinkles", "dimple", "pattern", "center") in found
    assert "outside the designed half's (u, v) plane" in found[("appearance", "wrinkles", "dimple", "pattern", "center")]
    assert not [loc for loc, _ in face_findings(FaceRig.model_validate(appearance_face_dict())) if loc[0] == "appearance"]


def test_au_wrinkle_weights_are_0_to_1():
    with pytest.raises(ValueError):
        ActionUnit(au=1, name="x", wrinkles={"forehead": 1.5})
    with pytest.raises(ValueError):
        ActionUnit(au=1, name="x", wrinkles={"Forehead": 1.0})
    assert ActionUnit(au=1, name="x", wrinkles={"forehead": 0.5}).wrinkles == {"forehead": 0.5}


def test_lattice_params_must_match_and_increase():
    d = appearance_face_dict()
    d["lattice"]["row_params"] = [0.0] * len(d["lattice"]["rows"])
    with pytest.raises(ValueError, match="row_params must increase"):
        FaceRig.model_validate(d)
    d["lattice"]["row_params"] = [0.0, 1.0]
    with pytest.raises(ValueError, match="row_params has 2 values"):
        FaceRig.model_validate(d)


def test_lighting_presets():
    assert {"default", "lab", "studio"} <= set(lighting_presets())
    default, lab, studio = (load_lighting(n) for n in ("default", "lab", "studio"))
    assert default.shading == lab.shading == "gouraud"  # the paper's model
    # the default is left-right symmetric and darkens cavities less than the studio rig
    for light in (default.key, default.fill, default.rim):
        assert light.direction[0] == 0.0
    assert default.occlusion < 0.5 < studio.occlusion
    # lab: flat, from the camera, no cavities, no highlights, even ambient
    assert lab.key.unit_direction == (0.0, 0.0, 1.0) and lab.fill is None and lab.rim is None
    assert lab.occlusion == 0.0 and lab.specular == 0.0 and lab.sky == lab.ground


def test_bad_lighting_files_are_located(tmp_path):
    p = tmp_path / "dim.yaml"
    p.write_text("schema_version: 1\nlighting: dim\nkey: {direction: [0, 0, 0]}\nsky: [0.1, 0.1, 0.1]\nground: [0.1, 0.1]\n")
    with pytest.raises(DataError) as exc:
        load_lighting(p)
    text = str(exc.value)
    assert f"{p}:3:" in text and "non-zero" in text and f"{p}:5:" in text
    with pytest.raises(FacsError, match="unknown lighting 'labb'.*lab"):
        load_lighting("labb")
