"""Outputs that cannot be written are refused before any work, with one line and exit status 2."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from facs_engine.cli import main
from facs_engine.errors import FacsError
from facs_engine.output_paths import check_output_file, check_output_folder


def test_an_existing_file_is_not_an_output_folder(tmp_path):
    f = tmp_path / "f"
    f.write_text("x")
    with pytest.raises(FacsError, match="exists and is not a folder"):
        check_output_folder(f)
    with pytest.raises(FacsError, match="is a file, not a folder"):
        check_output_folder(f / "sub")


def test_a_folder_is_not_an_output_file(tmp_path):
    with pytest.raises(FacsError, match="is a folder"):
        check_output_file(tmp_path)
    assert check_output_file(tmp_path / "new" / "face.yaml") == tmp_path / "new" / "face.yaml"


@pytest.mark.skipif(os.geteuid() != 0, reason="drops to an unprivileged user, which needs root")
def test_unwritable_places_are_refused_for_an_unprivileged_user():
    import shutil
    import tempfile
    from pathlib import Path

    base = Path(tempfile.mkdtemp(prefix="facs-ro-", dir="/tmp"))  # pytest's tmp_path is root-only
    os.chmod(base, 0o755)
    ro = base / "ro"
    ro.mkdir(mode=0o555)
    code = (  # import everything first: the interpreter's own files may be unreadable to nobody
        "import os, sys\n"
        "from facs_engine.cli import main\n"
        "import facs_engine.api, facs_engine.posing, facs_engine.formats.obj, facs_engine_plugins.obj_sequence\n"
        "from facs_engine.plugins import default_plugins; default_plugins().backends()\n"
        "from facs_engine.library import load_library; from facs_engine.rig import load_rig; load_rig(library=load_library())\n"
        "os.setgid(65534); os.setuid(65534)\n"
        "from facs_engine.library import shipped_library_path\n"
        "if not os.access(shipped_library_path(), os.R_OK | os.X_OK): sys.exit(77)  # checkout unreadable to nobody\n"
        f"sys.exit(main(['render', 'AU12', '--out', {str(ro / 'x')!r}, '--quiet']))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    if r.returncode == 77:
        shutil.rmtree(base)
        pytest.skip("the checkout is not readable by the unprivileged user (e.g. under /root)")
    assert r.returncode == 2, r.stderr
    assert "permission denied" in r.stderr and "Traceback" not in r.stderr
    code = code.replace(str(ro / "x"), "/")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert not (ro / "x").exists()
    shutil.rmtree(base)


def test_cli_refuses_bad_outputs_with_one_line(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    cases = [
        ["render", "AU12", "--backend", "obj", "--out", str(f), "--quiet"],
        ["render", "AU12", "--backend", "headless", "--out", str(f), "--quiet"],
        ["subdivide", "default", "--rows", "26:30", "-o", str(tmp_path)],
        ["schema", "--out", str(f)],
    ]
    for argv in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("facs-engine: error:"), (argv, err)
    assert f.read_text() == "x"


def test_set_values_are_not_yaml(tmp_path):
    from facs_engine.keyvalue import parse_settings

    assert parse_settings(["background=#ffffff", "precision=4", "mp4=true", "crf=18.5", "name=a b"]) == {
        "background": "#ffffff", "precision": 4, "mp4": True, "crf": 18.5, "name": "a b",
    }
    with pytest.raises(FacsError, match="given twice"):
        parse_settings(["a=1", "a=2"])


def test_a_boolean_is_not_a_number_option(tmp_path, capsys):
    assert main(["render", "AU12", "--out", str(tmp_path / "o"), "--set", "precision=true", "--quiet"]) == 2
    assert "--set precision: a number is expected, not a boolean" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_limits_on_the_command_line(tmp_path, capsys):
    assert main(["--limit", "frames=5", "render", "smile", "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert "--limit frames=" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
    assert main(["--limit", "nope=1", "list", "aus"]) == 2


def test_a_render_over_the_output_limit_is_refused_before_writing(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["--limit", "output_gb=0.001", "render", "smile", "--out", str(out), "--quiet"]) == 2
    assert "would write about" in capsys.readouterr().err
    assert not out.exists()


def test_a_bug_says_it_is_one(tmp_path, capsys):
    plugin = tmp_path / "plugins"
    plugin.mkdir()
    (plugin / "broken.py").write_text(
        "from facs_engine.backend import Backend\nfrom facs_engine.hookspecs import hookimpl\n"
        "class Broken(Backend):\n    name = 'broken'\n    writes_files = False\n"
        "    def frame(self, frame):\n        raise ZeroDivisionError('oops')\n"
        "@hookimpl\ndef register_backends(register):\n    register(Broken)\n"
    )
    assert main(["--plugins-dir", str(plugin), "render", "AU12", "--backend", "broken", "--quiet"]) == 70
    err = capsys.readouterr().err
    assert "Traceback" in err and "internal error (a bug" in err
