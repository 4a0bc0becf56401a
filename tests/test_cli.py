"""The command line: render, list, backends, schema; user errors exit non-zero without a traceback."""

import json
import subprocess
import sys

import pytest

from facs_engine.cli import main


def test_render_timeline_from_a_library_folder(tiny_library_dir, tmp_path, capsys):
    out = tmp_path / "o"
    code = main(["render", "wave", "--library", str(tiny_library_dir), "--face", "tiny", "--out", str(out), "--quiet"])
    assert code == 0, capsys.readouterr().err
    objs = sorted(out.glob("*.obj"))
    assert len(objs) == 1 + 12 + 6 + 6  # the start state at t = 0, then every segment's frames
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["fps"] == 24 and manifest["frame_count"] == 25
    assert manifest["frames"][0]["time"] == 0.0 and manifest["frames"][0]["intensities"] == {}
    assert manifest["frames"][12]["intensities"] == {"AU1": 0.6, "AU4": 0.5}


def test_render_inline_aus_and_fps(tiny_library_dir, tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["render", "L1C+AU26", "--library", str(tiny_library_dir), "--face", "tiny", "--out", str(out)]) == 0
    assert len(list(out.glob("*.obj"))) == 1
    assert "1 frame(s)" in capsys.readouterr().out


def test_render_a_timeline_file(tiny_library_dir, tmp_path):
    tl = tmp_path / "blink.yaml"
    tl.write_text("schema_version: 1\ntimeline: quick\nsegments:\n  - {to: grin, over: 0.25}\n")
    out = tmp_path / "o"
    args = ["render", str(tl), "--library", str(tiny_library_dir), "--face", "tiny", "--out", str(out), "--fps", "12"]
    assert main(args + ["--quiet"]) == 0
    assert len(list(out.glob("*.obj"))) == 1 + 3


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["render", "grni"], "did you mean 'grin'"),
        (["render", "grin", "--backend", "objj"], "unknown backend 'objj' (did you mean 'obj'?)"),
        (["render", "grin", "--set", "bogus=1"], "--set bogus: unknown option"),
        (["render", "grin", "--set", "novalue"], "write KEY=VALUE"),
        (["render", "missing.yaml"], "missing.yaml: no such file"),
        (["render", "grin", "--face", "tinyy"], "did you mean 'tiny'"),
        (["render", "AU1+AU99"], "unknown AU AU99"),
        (["render", "grin", "--fps", "0"], "must be in (0, 1000]"),
    ],
)
def test_user_errors_are_one_line_and_write_nothing(tiny_library_dir, tmp_path, capsys, args, fragment):
    out = tmp_path / "o"
    extra = ["--library", str(tiny_library_dir), "--out", str(out)]
    if "--face" not in args:
        extra += ["--face", "tiny"]
    code = main(args + extra)
    err = capsys.readouterr().err
    assert code != 0
    assert fragment in err, err
    assert "Traceback" not in err
    assert not out.exists()


def test_render_with_no_target_is_the_neutral_default_face(tmp_path, capsys):
    assert main(["render", "--out", str(tmp_path / "n")]) == 0
    manifest = json.loads((tmp_path / "n" / "manifest.json").read_text())
    assert manifest["frame_count"] == 1 and manifest["face"] == "default"
    assert manifest["frames"][0]["intensities"] == {}


def test_clamping_is_reported(tiny_library_dir, tmp_path, capsys):
    code = main(["render", "AU2+L2", "--library", str(tiny_library_dir), "--face", "tiny", "--out", str(tmp_path / "o")])
    assert code == 0
    assert "warning: clamped cheek_puller.L in 1 of 1 frames" in capsys.readouterr().err


def test_list_and_backends(tiny_library_dir, capsys):
    assert main(["list", "aus", "--library", str(tiny_library_dir)]) == 0
    assert "Jaw Drop" in capsys.readouterr().out
    assert main(["list", "muscles", "--library", str(tiny_library_dir), "--face", "tiny"]) == 0
    out = capsys.readouterr().out
    assert "cheek_puller" in out and "brow_midline" in out and "midline" in out
    assert main(["list", "expressions", "--library", str(tiny_library_dir)]) == 0
    assert "grin_open" in capsys.readouterr().out
    assert main(["backends"]) == 0
    out = capsys.readouterr().out
    assert "obj" in out and "entry point" in out


def test_schema_command(tmp_path, capsys):
    assert main(["schema", "--out", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "au.schema.json", "expression.schema.json", "face.schema.json", "lighting.schema.json", "timeline.schema.json"
    ]


def test_python_dash_m_entry_point(tmp_path):
    r = subprocess.run([sys.executable, "-m", "facs_engine", "render", "nothing_like_this"], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.startswith("facs-engine: error: unknown target") and "Traceback" not in r.stderr


def test_same_inputs_give_byte_identical_files(tiny_library_dir, tmp_path):
    runs = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        assert main(["render", "wave", "--library", str(tiny_library_dir), "--face", "tiny", "--out", str(out), "--quiet"]) == 0
        runs.append({p.name: p.read_bytes() for p in sorted(out.iterdir()) if p.suffix in (".obj", ".mtl")})
    assert runs[0] == runs[1] and len(runs[0]) == 25 + 1  # 25 frames and the MTL


def test_subdivide_command_is_registered_through_the_hook(tmp_path, capsys):
    out = tmp_path / "fine.yaml"
    assert main(["subdivide", "default", "--rows", "24:30", "--levels", "1", "-o", str(out)]) == 0
    assert main(["list", "faces", "--library", str(out)]) == 0
    assert "fine " in capsys.readouterr().out
    assert main(["subdivide", "default", "--rows", "30:20", "-o", str(tmp_path / "bad.yaml")]) != 0
    assert not (tmp_path / "bad.yaml").exists()


def test_render_a_file_target_keeps_the_given_library(tiny_library, tmp_path):
    from facs_engine.api import render

    tl = tmp_path / "quick.yaml"
    tl.write_text("schema_version: 1\ntimeline: quick\nsegments:\n  - {to: grin, over: 0.25}\n")  # grin is in tiny only
    result = render(str(tl), out=tmp_path / "o", face="tiny", library=tiny_library, progress=False)
    assert result.frames == 1 + 6


def test_list_help_names_every_listing(capsys):
    from facs_engine.cli import LISTINGS

    assert main(["list", "--help"]) == 0
    out = capsys.readouterr().out
    assert all(what in out for what in LISTINGS) and set(LISTINGS) == {"aus", "muscles", "expressions", "timelines", "faces"}


def test_list_columns_line_up_whatever_the_name_length(tiny_library_dir, capsys):
    long = "a_rather_long_expression_name_for_columns"
    (tiny_library_dir / "expressions" / "long.yaml").write_text(f"schema_version: 1\nexpression: {long}\naus: {{AU4: 0.5}}\n")
    assert main(["list", "expressions", "--library", str(tiny_library_dir)]) == 0
    lines = [ln for ln in capsys.readouterr().out.splitlines() if ln.split()[0] in (long, "grin", "grin_open")]
    assert len(lines) == 3
    for line in lines:  # the AU column starts one space after the longest name, on every line
        after_name = line[len(line.split()[0]):]
        assert len(line) - len(after_name.lstrip()) == len(long) + 1, line


def test_columns_pad_all_but_the_last():
    from facs_engine.cli import columns

    assert columns([("a", "bb", "c"), ("ccc", "d", "eeeee")]) == ["a   bb c", "ccc d  eeeee"]
    assert columns([]) == []


def test_list_aus_reads_no_face_file(tiny_library_dir, capsys):
    # A broken face does not stop `list aus` (it parses only AU files); `list faces` reports it.
    (tiny_library_dir / "faces" / "broken.yaml").write_text("schema_version: 1\nface: broken\nlattice: 3\n")
    assert main(["list", "aus", "--library", str(tiny_library_dir)]) == 0
    assert "Jaw Drop" in capsys.readouterr().out
    assert main(["list", "faces", "--library", str(tiny_library_dir)]) != 0
    assert "broken.yaml" in capsys.readouterr().err


def test_a_face_file_works_for_render_list_and_subdivide(tiny_library_dir, tmp_path, capsys):
    from ruamel.yaml import YAML

    from conftest import tiny_face_dict

    d = tiny_face_dict()
    d["face"] = "mine"
    face = tmp_path / "mine.yaml"
    with open(face, "w") as fh:
        YAML().dump(d, fh)
    lib = ["--library", str(tiny_library_dir)]
    assert main(["render", "grin", "--face", str(face), "--out", str(tmp_path / "o"), "--quiet", *lib]) == 0
    assert json.loads((tmp_path / "o" / "manifest.json").read_text())["face"] == "mine"
    assert main(["list", "muscles", "--face", str(face)]) == 0
    assert "cheek_puller" in capsys.readouterr().out
    assert main(["subdivide", str(face), "--rows", "1:3", "-o", str(tmp_path / "fine.yaml")]) == 0
    assert main(["render", "--face", str(tmp_path / "gone.yaml"), "--out", str(tmp_path / "x")]) != 0
    assert "gone.yaml: no such file" in capsys.readouterr().err and not (tmp_path / "x").exists()
