"""validate refuses, located, everything render would refuse about a face (issue 10: validate <=> render)."""

from __future__ import annotations

import io
import re
from pathlib import Path

import pytest
from ruamel.yaml import YAML

from facs_engine.cli import main
from facs_engine.library import shipped_library_path

DEFAULT = shipped_library_path() / "faces" / "default.yaml"


def face_file(tmp_path: Path, edit) -> Path:
    """The shipped default face renamed ``mine`` with ``edit(doc)`` applied, as a user's face file."""
    yaml = YAML()
    yaml.width = 1 << 16
    doc = yaml.load(DEFAULT.read_text())
    doc["face"] = "mine"
    edit(doc)
    buf = io.StringIO()
    yaml.dump(doc, buf)
    p = tmp_path / "mine.yaml"
    p.write_text(buf.getvalue())
    return p


CASES = {
    "eyelid margin names no landmark": (lambda d: d["muscles"]["levator_palpebrae"]["params"].__setitem__("margin", "no_such_landmark"), "no landmark 'no_such_landmark'"),
    "eyelid margin row off the lattice": (lambda d: d["muscles"]["levator_palpebrae"]["params"].__setitem__("margin", 400), "outside rows"),
    "eyelid names no eye": (lambda d: d["muscles"]["levator_palpebrae"]["params"].__setitem__("eye", "third_eye"), "no eye component"),
    "sphincter semi-axis zero": (lambda d: d["muscles"]["orbicularis_oris"]["params"]["semi_axes"].__setitem__(1, 0.0), "greater than 0"),
    "subdivision rows off the lattice": (lambda d: d.__setitem__("subdivision", [{"rows": [40, 90], "levels": 1}]), "subdivision"),
    "nan in a fibre": (lambda d: d["muscles"]["levator_palpebrae"]["fibres"][0]["bone"].__setitem__(0, float("nan")), "finite"),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(CASES))
def test_validate_refuses_what_render_would(tmp_path, capsys, case):
    edit, expected = CASES[case]
    p = face_file(tmp_path, edit)
    assert main(["validate", str(p)]) == 2
    err = capsys.readouterr().err
    assert expected in err, err
    assert re.match(rf"{re.escape(str(p))}:\d+:\d+: ", err), err  # located in the user's file
    assert "Traceback" not in err
    out = tmp_path / "out"
    assert main(["render", "AU12", "--face", str(p), "--out", str(out), "--quiet"]) == 2
    assert not out.exists()


@pytest.mark.slow
def test_what_validate_passes_renders(tmp_path, capsys):
    p = face_file(tmp_path, lambda d: d["muscles"]["levator_palpebrae"]["params"].__setitem__("gap", 0.05))
    assert main(["validate", str(p)]) == 0
    assert main(["render", "AU5+AU12", "--face", str(p), "--out", str(tmp_path / "o"), "--quiet"]) == 0
