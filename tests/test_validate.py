"""Every bad input gives a located one-line error (path:line:col: field: message), exit 2, nothing written."""

import re

import pytest

from facs_engine.cli import main

LINE = re.compile(r"^(?P<path>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<field>[^:]+): (?P<msg>.+)$")


def run_validate(capsys, *paths):
    code = main(["validate", *map(str, paths)])
    err = capsys.readouterr().err.strip().splitlines()
    return code, [{**(LINE.match(l).groupdict() if LINE.match(l) else {}), "raw": l} for l in err]


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


CASES = [
    # (file text, expected line, col, field, message fragment)
    ("schema_version: 1\nau: 12\nname: X\nmuscles:\n  zygomaticus_major: -1.5\n", 5, 22, "muscles.zygomaticus_major", "-1"),
    ("schema_version: 1\nau: 12\nname: X\ncolour: red\n", 4, 1, "colour", "unknown field"),
    ("schema_version: 1\nau: 12\nname: X\nrotations: {jaww: 3}\n", 4, 13, "rotations.jaww", "did you mean 'jaw'"),
    ("schema_version: 1\nau: 12\nname: X\nmuscles:\n  zygomaticus_majr: -0.5\n", 5, 3, "muscles.zygomaticus_majr", "did you mean 'zygomaticus_major'"),
    ("schema_version: 1\nexpression: e\naus:\n  AU12: F\n", 4, 9, "aus.AU12", "letter A-E"),
    ("schema_version: 1\nexpression: e\naus:\n  AU99: C\n", 4, 3, "aus.AU99", "unknown AU AU99"),
    ("schema_version: 1\nexpression: e\naus:\n  smile: C\n", 4, 3, "aus.smile", "not an AU reference"),
    ("schema_version: 1\nexpression: e\nbased_on: [hapiness]\n", 3, 12, "based_on.0", "did you mean 'happiness'"),
    ("schema_version: 1\ntimeline: t\nsegments:\n  - {to: happiness, over: 0}\n", 4, 27, "segments.0.over", "greater than 0"),
    ("schema_version: 1\ntimeline: t\nsegments:\n  - {hld: 1}\n", 4, 5, "segments.0", "needs one of the keys"),
    ("schema_version: 2\nau: 1\nname: X\n", 1, 17, "schema_version", "1"),
]


@pytest.mark.parametrize("text, line, col, field, fragment", CASES)
def test_located_errors(tmp_path, capsys, text, line, col, field, fragment):
    p = write(tmp_path, "bad.yaml", text)
    code, problems = run_validate(capsys, p)
    assert code == 2
    mine = [q for q in problems if q.get("path") == str(p)]
    assert mine, problems
    q = mine[0]
    assert (int(q["line"]), int(q["col"]), q["field"]) == (line, col, field), q
    assert fragment in q["msg"]
    assert list(tmp_path.iterdir()) == [p]  # nothing written


def test_all_problems_not_just_the_first(tmp_path, capsys):
    p = write(tmp_path, "AU12.yaml", "schema_version: 1\nau: 12\nname: X\ncolour: red\nmuscles:\n  a: -2\n  Bad: 1\n")
    code, problems = run_validate(capsys, p)
    assert code == 2
    assert {q["field"] for q in problems} == {"colour", "muscles.a", "muscles.Bad"}


def test_yaml_syntax_error_is_located(tmp_path, capsys):
    p = write(tmp_path, "x.yaml", "au: [1,\n")
    code, problems = run_validate(capsys, p)
    assert code == 2 and "invalid YAML" in problems[0]["raw"] and problems[0]["raw"].startswith(f"{p}:2:")


def test_file_of_unknown_kind(tmp_path, capsys):
    p = write(tmp_path, "x.yaml", "schema_version: 1\nname: x\n")
    code, problems = run_validate(capsys, p)
    assert code == 2 and "exactly one of the keys" in problems[0]["raw"]


def test_reference_cycle_is_named(tmp_path, capsys):
    write(tmp_path, "a.yaml", "schema_version: 1\nexpression: a\nbased_on: [b]\n")
    write(tmp_path, "b.yaml", "schema_version: 1\nexpression: b\nbased_on: [c]\n")
    write(tmp_path, "c.yaml", "schema_version: 1\nexpression: c\nbased_on: [a]\n")
    code, problems = run_validate(capsys, tmp_path)
    assert code == 2
    assert len(problems) == 1 and "reference cycle: a -> b -> c -> a" in problems[0]["msg"]


def validate_tiny_face(tmp_path, capsys, mutate):
    """Write the tiny fixture face after ``mutate(d)`` and validate it; returns (exit code, field -> message)."""
    from ruamel.yaml import YAML

    from conftest import tiny_face_dict

    d = tiny_face_dict()
    mutate(d)
    p = tmp_path / "tiny.yaml"
    with open(p, "w") as fh:
        YAML().dump(d, fh)
    code, problems = run_validate(capsys, p)
    return code, {q["field"]: q["msg"] for q in problems}


def test_face_problems_are_located(tmp_path, capsys):
    def mutate(d):
        d["lattice"]["rows"][2][0][0] = 0.5
        d["lattice"]["rows"][3][2][0] = -1.0
        d["lattice"]["rows"][5].pop()

    code, fields = validate_tiny_face(tmp_path, capsys, mutate)
    assert code == 2
    assert "midline" in fields["lattice.rows.2.0.0"]
    assert "x > 0" in fields["lattice.rows.3.2.0"]
    assert "m = 7" in fields["lattice.rows.5"]


def test_block_and_kind_problems(tmp_path, capsys):
    def mutate(d):
        d["muscles"]["cheek_puller"]["block"]["rows"] = [1, 20]
        d["muscles"]["cheek_puller"]["kind"] = "linaer"
        d["landmarks"]["cheek"]["col"] = 9

    code, fields = validate_tiny_face(tmp_path, capsys, mutate)
    assert code == 2
    assert "outside rows 0..7" in fields["muscles.cheek_puller.block.rows.1"]
    assert "did you mean 'linear'" in fields["muscles.cheek_puller.kind"]
    assert "outside cols 0..6" in fields["landmarks.cheek.col"]


def test_shipped_library_validates(capsys):
    from facs_engine.library import shipped_library_path

    assert main(["validate", str(shipped_library_path())]) == 0
    assert "valid" in capsys.readouterr().out


def test_a_library_of_some_kinds_skips_the_other_files_unparsed(tiny_library_dir):
    from facs_engine.errors import DataError
    from facs_engine.library import Library

    (tiny_library_dir / "faces" / "bad.yaml").write_text("face: bad\nlattice: [unclosed\n")  # bad YAML, not parsed
    lib = Library.load([tiny_library_dir], shipped=False, only={"au"})
    assert sorted(lib.aus) == [1, 2, 4, 26] and not lib.faces and not lib.expressions
    timelines = Library.load([tiny_library_dir], shipped=False, only={"timeline"})
    assert set(timelines.expressions) == {"grin", "grin_open"} and timelines.aus  # what timelines refer to
    with pytest.raises(DataError, match="bad.yaml"):
        Library.load([tiny_library_dir], shipped=False, only={"face"})


def test_a_file_whose_kind_does_not_show_is_parsed_and_checked(tiny_library_dir):
    from facs_engine.errors import DataError
    from facs_engine.library import Library

    (tiny_library_dir / "odd.yaml").write_text("{expression: odd, aus: {AU99: 1}}\n")  # flow style: kind unclear
    with pytest.raises(DataError, match="unknown AU AU99"):
        Library.load([tiny_library_dir], shipped=False, only={"au"})
    with pytest.raises(ValueError, match="unknown kinds"):
        Library.load([tiny_library_dir], shipped=False, only={"aus"})
