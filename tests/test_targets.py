"""One resolver for what a user names: faces and render targets (names, inline AUs, data files)."""

from __future__ import annotations

from pathlib import Path

import pytest
from ruamel.yaml import YAML

from conftest import tiny_face_dict
from facs_engine.errors import FacsError
from facs_engine.intensity import AURef
from facs_engine.plan import Plan
from facs_engine.plugins import Plugins
from facs_engine.rig import load_rig
from facs_engine.targets import TARGET_FILE_READERS, Target, data_files, names_file, resolve_face, resolve_target

BUILTIN = Plugins(entry_points=False)


def test_names_timelines_expressions_and_inline_aus(tiny_library):
    wave = resolve_target("wave", tiny_library)
    assert (wave.kind, wave.name, wave.fps, len(wave.plan)) == ("timeline", "wave", 24, 1 + 24)  # frame 0 at t = 0
    assert resolve_target("wave", tiny_library, fps=12).fps == 12
    grin = resolve_target("grin_open", tiny_library)
    assert grin.kind == "expression" and list(grin.plan) == [{AURef(1): 0.6, AURef(4): 0.2, AURef(26): 1.0}]
    aus = resolve_target("L1C+AU26", tiny_library)
    assert aus.kind == "aus" and list(aus.plan) == [{AURef(1, "L"): 0.6, AURef(26): 1.0}]
    neutral = resolve_target(None, tiny_library)
    assert (neutral.name, list(neutral.plan), neutral.fps, neutral.kind) == ("neutral", [{}], 24.0, "expression")


def test_unknown_names_suggest_the_closest(tiny_library):
    with pytest.raises(FacsError, match="did you mean 'grin'"):
        resolve_target("grni", tiny_library)


def test_a_timeline_file_outside_the_library_uses_the_librarys_expressions(tiny_library, tmp_path):
    tl = tmp_path / "quick.yaml"
    tl.write_text("schema_version: 1\ntimeline: quick\nsegments:\n  - {to: grin, over: 0.25}\n")
    t = resolve_target(str(tl), tiny_library)
    assert (t.kind, t.name, len(t.plan)) == ("timeline", "quick", 1 + 6)
    assert "quick" not in tiny_library.timelines  # the caller's library is not changed
    assert list(resolve_target(tl, tiny_library).plan) == list(t.plan)  # a Path works as well as its text


def test_an_expression_file_shadowing_a_timeline_name_is_the_expression(tiny_library, tmp_path):
    ex = tmp_path / "wave.yaml"
    ex.write_text("schema_version: 1\nexpression: wave\naus: {AU4: 0.5}\n")
    t = resolve_target(str(ex), tiny_library)
    assert t.kind == "expression" and list(t.plan) == [{AURef(4): 0.5}]


def test_file_errors_are_one_line(tiny_library, tmp_path):
    with pytest.raises(FacsError, match=r"missing\.yaml: no such file"):
        resolve_target("missing.yaml", tiny_library)
    au = tiny_library.aus[1].doc.path
    with pytest.raises(FacsError, match="not an expression or timeline file"):
        resolve_target(str(au), tiny_library)
    with pytest.raises(FacsError, match=r"gone\.yml: no such file"):
        resolve_target(str(tmp_path / "gone.yml"), tiny_library)
    other = tmp_path / "table.txt"
    other.write_text("x")
    with pytest.raises(FacsError, match="not a target file"):  # a Path is a file whatever its suffix
        resolve_target(other, tiny_library)
    with pytest.raises(FacsError, match="unknown target"):  # text without a known suffix is a name
        resolve_target(str(other), tiny_library)


def test_target_files_dispatch_on_their_suffix(tiny_library, tmp_path, monkeypatch):
    seen = []

    def read_table(path, library, fps, options=None):
        seen.append(path)
        return Target(path.stem, Plan.still({AURef(1): 0.5}), fps or 30.0, "capture")

    monkeypatch.setitem(TARGET_FILE_READERS, ".csv", read_table)
    table = tmp_path / "take1.csv"
    table.write_text("frame,AU01_r\n0,2.5\n")
    assert names_file("take1.csv") and data_files(str(table)) == []  # not a library data file
    t = resolve_target(str(table), tiny_library)
    assert (t.name, list(t.plan), t.fps, t.kind) == ("take1", [{AURef(1): 0.5}], 30.0, "capture")
    assert seen == [table]


def test_faces_by_name_by_file_and_the_default(tiny_library, tmp_path):
    assert resolve_face("tiny", tiny_library).face == "tiny"
    assert resolve_face(None, tiny_library).face == "tiny"  # the only face there is
    d = tiny_face_dict()
    d["face"] = "mine"
    path = tmp_path / "mine.yaml"
    with open(path, "w") as fh:
        YAML().dump(d, fh)
    assert resolve_face(str(path), tiny_library).face == "mine"
    assert "mine" not in tiny_library.faces
    with pytest.raises(FacsError, match="unknown face 'tinyy'.*did you mean 'tiny'"):
        resolve_face("tinyy", tiny_library)
    with pytest.raises(FacsError, match="not a face file"):
        resolve_face(str(tiny_library.expressions["grin"].doc.path), tiny_library)


def test_data_files_are_the_yaml_arguments_and_must_exist(tmp_path):
    f = tmp_path / "x.yaml"
    f.write_text("schema_version: 1\nexpression: x\n")
    assert data_files(None, "grin", "AU1+AU2", str(f)) == [f]
    with pytest.raises(FacsError, match="nope.yml: no such file"):
        data_files("nope.yml")


def test_load_rig_takes_a_name_a_file_or_a_face_model(tiny_library, tiny_face, tmp_path):
    by_name = load_rig("tiny", tiny_library, plugins=BUILTIN)
    by_model = load_rig(tiny_face, tiny_library, plugins=BUILTIN)
    path = tmp_path / "tiny_copy.yaml"
    with open(path, "w") as fh:
        YAML().dump(tiny_face_dict(), fh)
    by_file = load_rig(Path(path), tiny_library, plugins=BUILTIN)
    assert by_name.actuators == by_model.actuators == by_file.actuators
    assert by_name.au_numbers == (1, 2, 4, 26)
    assert (by_name.pose("AU1").vertices == by_file.pose("AU1").vertices).all()
