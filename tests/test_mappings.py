"""Name tables (facs_engine.mappings): the ARKit-52 table is whole and refers to AUs the library has."""

from __future__ import annotations

from facs_engine.api import load_library
from facs_engine.mappings import arkit52

ARKIT_52 = """browDownLeft browDownRight browInnerUp browOuterUpLeft browOuterUpRight cheekPuff cheekSquintLeft
cheekSquintRight eyeBlinkLeft eyeBlinkRight eyeLookDownLeft eyeLookDownRight eyeLookInLeft eyeLookInRight
eyeLookOutLeft eyeLookOutRight eyeLookUpLeft eyeLookUpRight eyeSquintLeft eyeSquintRight eyeWideLeft
eyeWideRight jawForward jawLeft jawOpen jawRight mouthClose mouthDimpleLeft mouthDimpleRight mouthFrownLeft
mouthFrownRight mouthFunnel mouthLeft mouthLowerDownLeft mouthLowerDownRight mouthPressLeft mouthPressRight
mouthPucker mouthRight mouthRollLower mouthRollUpper mouthShrugLower mouthShrugUpper mouthSmileLeft
mouthSmileRight mouthStretchLeft mouthStretchRight mouthUpperUpLeft mouthUpperUpRight noseSneerLeft
noseSneerRight tongueOut""".split()


def test_arkit_table_names_all_52_shapes_once():
    table = arkit52()
    assert len(ARKIT_52) == 52
    assert sorted(table.names) == sorted(ARKIT_52)
    assert not set(table.shapes) & set(table.unmapped)
    assert all(reason.strip() for reason in table.unmapped.values())


def test_arkit_table_uses_aus_of_the_library_on_the_right_side():
    lib = load_library()
    table = arkit52()
    for name, aus in table.shapes.items():
        assert aus, name
        for ref, v in aus.items():
            assert ref.number in lib.aus and 0 < v <= 1, (name, ref)
            if name.endswith("Left") and not name.startswith("eyeLook"):
                assert ref.side == "L", name
            if name.endswith("Right") and not name.startswith("eyeLook"):
                assert ref.side == "R", name


def test_library_loader_skips_a_mappings_folder(tmp_path):
    (tmp_path / "mappings").mkdir()
    (tmp_path / "mappings" / "table.yaml").write_text("schema_version: 1\nmapping: {}\n")
    lib = load_library([tmp_path])  # a table read as a library item would be a DataError (no face:/au: key)
    assert not any(p.is_relative_to(tmp_path) for p in lib.files)
