"""The README's examples run as written."""

import re
from pathlib import Path

from facs_engine.cli import main

README = (Path(__file__).resolve().parent.parent / "README.md").read_text()


def blocks(lang):
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


def test_plugin_example_runs_through_plugins_dir(tmp_path, capsys):
    code = next(b for b in blocks("python") if "register_backends" in b)
    folder = tmp_path / "my_plugins"
    folder.mkdir()
    (folder / "count.py").write_text(code)
    assert main(["--plugins-dir", str(folder), "render", "smile", "--backend", "count", "--set", "every=12", "--quiet"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in out] == ["0", "12"]


def test_yaml_examples_validate(tmp_path, capsys):
    for k, text in enumerate(blocks("yaml")):
        (tmp_path / f"example_{k}.yaml").write_text(text)
    assert main(["validate", str(tmp_path)]) == 0, capsys.readouterr().err


def test_python_api_example(tmp_path, monkeypatch):
    code = next(b for b in blocks("python") if "import facs_engine as fe" in b)
    lib_dir = tmp_path / "my_library"
    lib_dir.mkdir()
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    assert len(list((tmp_path / "out" / "smile").glob("*.obj"))) == 24
