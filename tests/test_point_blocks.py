"""The numeric fast path for lattice rows: the same values and the same located problems as YAML."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from facs_engine.checks import face_findings
from facs_engine.errors import DataError
from facs_engine.library import ARRAY_FIELDS
from facs_engine.limits import override
from facs_engine.models.face import FaceRig, Lattice
from facs_engine.point_blocks import cut_point_blocks
from facs_engine.subdivision import refine_face
from facs_engine.subdivision_cli import face_yaml
from facs_engine.yamlio import parse_document, validate

from conftest import tiny_face_dict

DEFAULT = Path(__file__).resolve().parents[1] / "au_library" / "faces" / "default.yaml"


def both(text: str):
    """(fast document, plain document) of the same text."""
    return parse_document(text, "f.yaml", arrays=ARRAY_FIELDS), parse_document(text, "f.yaml")


def same_data(fast, plain) -> None:
    """The fast document's data is the plain one's, rows compared bit for bit (signs of zero too)."""
    a, b = dict(fast), dict(plain)
    lat_a, lat_b = dict(a.pop("lattice")), dict(b.pop("lattice"))
    rows_a, rows_b = np.asarray(lat_a.pop("rows"), dtype=np.float64), np.asarray(lat_b.pop("rows"), dtype=np.float64)
    assert a == b and lat_a == lat_b
    assert rows_a.shape == rows_b.shape
    assert np.array_equal(rows_a.view(np.uint64), rows_b.view(np.uint64))


def face_text(rows_text: str, extra: str = "") -> str:
    return (
        "schema_version: 1\nface: t\nlattice:\n  crown: [0.0, 11.0, 0.0]\n  rows:\n"
        + rows_text
        + "  creases: []\n"
        + extra
    )


def problems(text: str, arrays) -> list[str]:
    doc = parse_document(text, "f.yaml", arrays=arrays)
    try:
        face = validate(doc, FaceRig)
    except DataError as exc:
        return [str(p) for p in exc.problems]
    return sorted(str(doc.problem(loc, msg)) for loc, msg in face_findings(face))


def test_the_shipped_face_reads_the_same_through_numpy():
    text = DEFAULT.read_text()
    fast, plain = both(text)
    assert isinstance(fast.data["lattice"]["rows"], np.ndarray)
    same_data(fast.data, plain.data)
    assert validate(fast, FaceRig) == validate(plain, FaceRig)


def test_a_written_refined_face_reads_the_same_and_validates_equal():
    face = validate(parse_document(DEFAULT.read_text()), FaceRig)
    refined = refine_face(face, [{"rows": (10, 30), "cols": (0, 12), "levels": 2}])
    fast, plain = both(face_yaml(refined))
    assert fast.data["lattice"]["rows"].shape == (len(refined.lattice.rows), len(refined.lattice.rows[0]), 3)
    same_data(fast.data, plain.data)
    assert validate(fast, FaceRig) == validate(plain, FaceRig) == refined


NUMBERS = ["0", "1", "-3", "+2", "01", "0.0", "-0.0", "-00.0", "1.", "2.5", "1e-05", "-1.5E+03", "12e3",
           "1.e5", "+.5", "-.25", ".5e+3", "0e0", "-0e0", "123456789012345678901", "1.7976931348623157e308",
           "5e-324", "0.1", "1e5"]  # fmt: skip


def test_every_number_of_the_grammar_reads_as_yaml_reads_it():
    rng = np.random.default_rng(3)
    words = NUMBERS + [repr(float(x)) for x in rng.normal(size=60) * 10.0 ** rng.integers(-12, 12, 60)]
    words += [f"{x:.3f}" for x in rng.normal(size=30)]
    while len(words) % 6:
        words.append("0.5")
    rows = [words[k : k + 6] for k in range(0, len(words), 6)]  # two points per row
    text = face_text("".join(f"    - [[{r[0]}, {r[1]}, {r[2]}], [{r[3]},{r[4]} ,  {r[5]}]]\n" for r in rows))
    fast, plain = both(text)
    assert isinstance(fast.data["lattice"]["rows"], np.ndarray)
    same_data(fast.data, plain.data)


@pytest.mark.parametrize(
    "rows_text",
    [
        "    - [[0.0, 1.0, 2.0],\n       [0.0, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0], [0.0, 1.0, 2.0]]\n",  # a row over two lines
        "    - [[0.0, 1.0], [0.0, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0], [0.0, 1.0, 2.0]]\n",  # a point of two numbers
        "    - [[0.0, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0], [0.0, 1.0, 2.0]]\n",  # rows of different lengths
        "    - [[-0, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0]]\n",  # YAML's integer zero, never -0.0
        "    - &r [[0.0, 1.0, 2.0]]\n    - *r\n",  # an alias
        "    - [[.inf, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0]]\n",  # not finite
        "    - [[1_000, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0]]\n",  # YAML's digit groups
        "    - [[.5e5, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0]]\n",  # a string to YAML
        "    - [[true, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0]]\n",  # a boolean
        "    - [[0.0, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0]]\n    - {x: 1}\n",  # the sequence goes on
        "    - [[0.0, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0]]\n      - [[0.0, 1.0, 2.0]]\n",  # bad indentation
    ],
)
def test_anything_unusual_is_left_to_yaml(rows_text):
    text = face_text(rows_text)
    try:
        plain = parse_document(text, "f.yaml")
    except DataError as exc:
        with pytest.raises(DataError) as fast_error:
            parse_document(text, "f.yaml", arrays=ARRAY_FIELDS)
        assert str(fast_error.value) == str(exc)
        return
    fast = parse_document(text, "f.yaml", arrays=ARRAY_FIELDS)
    assert not isinstance(fast.data["lattice"]["rows"], np.ndarray)
    assert fast.data == plain.data


def test_a_block_elsewhere_or_inside_a_string_stays_yaml():
    rows = "    - [[0.0, 1.0, 2.0], [0.5, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0], [0.5, 1.0, 2.0]]\n"
    inside = face_text(rows, "description: |\n  rows:\n    - [[0.0, 1.0, 2.0]]\n")
    fast, plain = both(inside)
    assert fast.data["description"] == plain.data["description"] == "rows:\n  - [[0.0, 1.0, 2.0]]\n"
    assert not isinstance(fast.data["lattice"]["rows"], np.ndarray)  # the whole file went to YAML
    other = "schema_version: 1\nau: 1\nname: x\nrows:\n  - [[0.0, 1.0, 2.0]]\n"
    fast, plain = both(other)
    assert fast.data == plain.data and isinstance(fast.data["rows"], list)
    stub, found = cut_point_blocks(other, {"rows"})
    assert len(found) == 1 and stub != other  # cut, then refused where it landed


def test_comments_and_indentless_rows_are_read():
    text = face_text("  # the crown row\n  - [[0.0, 1.0, 2.0], [0.5, 1.0, 2.0]]  # a [comment]\n\n  - [[0.0, 2.0, 2.0], [0.5, 2.0, 2.0]]\n")
    fast, plain = both(text)
    assert isinstance(fast.data["lattice"]["rows"], np.ndarray)
    same_data(fast.data, plain.data)


def test_a_directive_or_a_shallow_depth_limit_turns_the_fast_path_off():
    text = face_text("    - [[0.0, 1.0, 2.0]]\n    - [[0.0, 1.0, 2.0]]\n")
    assert not isinstance(parse_document("%YAML 1.2\n---\n" + text, "f.yaml", arrays=ARRAY_FIELDS).data["lattice"]["rows"], np.ndarray)
    with override(depth=4):
        with pytest.raises(DataError, match="nested deeper than 4 levels"):
            parse_document(text, "f.yaml", arrays=ARRAY_FIELDS)


def _default_with(edit) -> str:
    """The shipped face's text with its rows changed by ``edit`` (comments and layout kept)."""
    lines = DEFAULT.read_text().split("\n")
    at = [k for k, line in enumerate(lines) if line.startswith("    - [[")]
    rows = [[list(p) for p in row] for row in parse_document("\n".join(lines)).data["lattice"]["rows"]]
    assert len(at) == len(rows)
    edit(rows)

    def word(x) -> str:
        return "true" if x is True else repr(x)

    for k, row in zip(at, rows):
        lines[k] = "    - [" + ", ".join("[" + ", ".join(map(word, p)) + "]" for p in row) + "]"
    for k in at[len(rows):]:
        lines[k] = ""
    return "\n".join(lines)


@pytest.mark.parametrize(
    "edit, numpy_reads_it",
    [
        (lambda rows: rows[5][3].__setitem__(0, -0.25), True),  # off the designed side
        (lambda rows: (rows[7][0].__setitem__(0, 0.5), rows[30][33].__setitem__(0, -1e-3)), True),  # off the midline
        (lambda rows: rows[9][2].__setitem__(1, 2.5e6), True),  # beyond the largest magnitude
        (lambda rows: del_all_but_one(rows), True),  # one row only
        (lambda rows: rows[2].pop(), False),  # a short row
        (lambda rows: (rows[3].__setitem__(4, [1.0, 2.0]), rows[11][1].__setitem__(2, -3.0)), False),  # two numbers
        (lambda rows: rows[6][5].__setitem__(2, True), False),  # a boolean
    ],
)
def test_problems_inside_the_rows_are_located_as_before(edit, numpy_reads_it):
    text = _default_with(edit)
    assert bool(parse_document(text, "f.yaml", arrays=ARRAY_FIELDS).blocks) == numpy_reads_it
    plain = problems(text, ())
    assert plain, "the edit should make the face invalid"
    assert problems(text, ARRAY_FIELDS) == plain


def del_all_but_one(rows: list) -> None:
    del rows[1:]


def test_locations_inside_a_block_match_the_round_trip_tree():
    text = face_text("    - [[0.0, 11.55, 3.365], [0.142,  11.55, 3.364]]\n    # a comment\n    -   [ [1e-05, 2, 3] , [4, 5, 6.5]]  # c\n")
    fast, plain = both(text)
    assert fast.blocks
    for loc in [("lattice", "rows"), ("lattice", "rows", 1), ("lattice", "rows", 0, 1), ("lattice", "rows", 1, 0, 2),
                ("lattice", "rows", 1, 1, 0), ("lattice", "rows", 7), ("lattice", "rows", 1, 5, 0), ("lattice", "creases")]:
        assert fast.locate(loc) == plain.locate(loc), loc


def test_the_lattice_takes_an_array_and_names_a_bad_point():
    rows = np.asarray(tiny_face_dict()["lattice"]["rows"], dtype=np.float64)
    lat = Lattice(crown=(0.0, 11.0, 0.0), rows=rows)
    assert lat.rows == Lattice(crown=(0.0, 11.0, 0.0), rows=rows.tolist()).rows
    assert isinstance(lat.rows[0][0], tuple)
    rows[2, 3, 1] = math.nan
    with pytest.raises(Exception) as info:
        Lattice(crown=(0.0, 11.0, 0.0), rows=rows)
    assert info.value.errors()[0]["loc"] == ("rows", 2, 3, 1)
    with pytest.raises(Exception, match="at least 2"):
        Lattice(crown=(0.0, 11.0, 0.0), rows=rows[:1])


def test_rows_inside_a_flow_mapping_are_yamls_to_refuse():
    text = "schema_version: 1\nface: t\nlattice: {crown: [0.0, 11.0, 0.0],\n  rows:\n  - [[0.0, 1.0, 2.0]]\n  - [[0.0, 1.0, 2.0]]\n}\n"
    with pytest.raises(DataError) as plain:
        parse_document(text, "f.yaml")
    with pytest.raises(DataError) as fast:
        parse_document(text, "f.yaml", arrays=ARRAY_FIELDS)
    assert str(fast.value) == str(plain.value)
