"""The ARKit table: every one of the 52 names accounted for, AUs that exist, sides that follow the names."""

from __future__ import annotations

import pytest

from facs_engine.errors import DataError
from facs_engine.mappings import ARKIT52, arkit52, load_mapping


def test_every_arkit_name_is_mapped_or_explained():
    m = arkit52()
    assert len(ARKIT52) == 52 == len(set(ARKIT52))
    assert set(m.mapping) | set(m.unmapped) == set(ARKIT52)
    assert all(len(why) > 20 for why in m.unmapped.values())


def test_mapped_aus_exist_in_the_library(library):
    for shape, aus in arkit52().weights().items():
        for ref in aus:
            assert ref.number in library.aus, (shape, ref)


def test_sides_follow_the_names():
    for shape, aus in arkit52().weights().items():
        sides = {ref.side for ref in aus}
        if shape.endswith("Left"):
            assert sides == {"L"}, shape
        elif shape.endswith("Right"):
            assert sides == {"R"}, shape
        else:
            assert sides == {""}, shape


def test_unmapped_shapes_are_those_without_an_au(library):
    # FACS codes of the unmapped shapes: none of them is in the library.
    codes = {"tongueOut": 19, "cheekPuff": 34, "jawForward": 29, "jawLeft": 30, "jawRight": 30}
    for shape, au in codes.items():
        assert shape in arkit52().unmapped and au not in library.aus


def test_a_bad_mapping_file_is_located(tmp_path):
    p = tmp_path / "m.yaml"
    p.write_text("schema_version: 1\nmapping:\n  jawOpen: {AU26: 1.5}\n")
    with pytest.raises(DataError) as exc:
        load_mapping(p)
    assert str(exc.value).startswith(f"{p}:3:")
    assert "outside (0, 1]" in str(exc.value)
