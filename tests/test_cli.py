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
    assert len(objs) == 24
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["fps"] == 24 and manifest["frame_count"] == 24
    assert manifest["frames"][11]["intensities"] == {"AU1": 0.6, "AU4": 0.5}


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
    assert len(list(out.glob("*.obj"))) == 3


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
    assert r.returncode == 1
    assert r.stderr.startswith("facs-engine: error: unknown target") and "Traceback" not in r.stderr


def test_same_inputs_give_byte_identical_files(tiny_library_dir, tmp_path):
    runs = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        assert main(["render", "wave", "--library", str(tiny_library_dir), "--face", "tiny", "--out", str(out), "--quiet"]) == 0
        runs.append({p.name: p.read_bytes() for p in sorted(out.iterdir()) if p.suffix in (".obj", ".mtl")})
    assert runs[0] == runs[1] and len(runs[0]) == 25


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
    assert result.frames == 6
