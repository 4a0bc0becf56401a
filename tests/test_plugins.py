"""Back ends and actuator kinds as plugins: registered from a test module and from a plugins folder."""

import textwrap

import numpy as np
import pytest

from facs_engine.actuators.base import ActuatorKind, FieldForm
from facs_engine.api import render
from facs_engine.backend import Backend
from facs_engine.errors import FacsError
from facs_engine.hookspecs import hookimpl
from facs_engine.plugins import Plugins


class Recorder(Backend):
    name = "recorder"
    description = "keeps every frame in memory"
    seen: list = []
    events: list = []

    def start(self, info):
        Recorder.events.append(("start", info.frame_count))

    def frame(self, frame):
        Recorder.seen.append(frame)

    def finish(self, error):
        Recorder.events.append(("finish", error))


class RecorderPlugin:
    @hookimpl
    def register_backends(self, register):
        register(Recorder)


@pytest.fixture
def plugins():
    Recorder.seen, Recorder.events = [], []
    p = Plugins(entry_points=False)
    plugin = RecorderPlugin()
    p.register(plugin, source="test module")
    yield p
    p.unregister(plugin)
    assert "recorder" not in p.backends()


def test_backend_registered_from_a_test_module_gets_every_frame(plugins, tiny_library, tmp_path):
    assert plugins.backends()["recorder"].source == "test module"
    result = render("wave", backend="recorder", out=tmp_path / "o", face="tiny", library=tiny_library, plugins=plugins)
    assert result.frames == 1 + 12 + 6 + 6
    assert [f.index for f in Recorder.seen] == list(range(25))
    assert Recorder.events == [("start", 25), ("finish", None)]
    assert Recorder.seen[12].intensities == {"AU1": 0.6, "AU4": 0.5}


def test_finish_is_called_on_error(plugins, tiny_library, tmp_path):
    def boom(self, frame):
        if frame.index == 3:
            raise RuntimeError("disk full")

    Recorder.frame = boom
    try:
        with pytest.raises(RuntimeError):
            render("wave", backend="recorder", out=tmp_path, face="tiny", library=tiny_library, plugins=plugins)
    finally:
        del Recorder.frame
    assert Recorder.events[-1][0] == "finish" and isinstance(Recorder.events[-1][1], RuntimeError)


def test_backend_from_a_plugins_folder(tmp_path, tiny_library):
    folder = tmp_path / "myplugins"
    folder.mkdir()
    (folder / "counter.py").write_text(
        textwrap.dedent(
            """
            from facs_engine.backend import Backend
            from facs_engine.hookspecs import hookimpl
            from pydantic import BaseModel, ConfigDict

            class Options(BaseModel):
                model_config = ConfigDict(extra="forbid")
                label: str = "x"

            class Counter(Backend):
                name = "counter"
                Options = Options
                indices = []

                def frame(self, frame):
                    Counter.indices.append((self.options.label, frame.index, frame.vertices.shape))

            @hookimpl
            def register_backends(register):
                register(Counter)
            """
        )
    )
    p = Plugins(entry_points=False)
    p.load_dir(folder)
    reg = p.backends()["counter"]
    assert str(folder / "counter.py") in reg.source
    render("grin", backend="counter", out=tmp_path, face="tiny", library=tiny_library, plugins=p, options={"label": "L"})
    assert len(reg.cls.indices) == 1 and reg.cls.indices[0][:2] == ("L", 0)
    with pytest.raises(FacsError, match="--set colour: unknown option"):
        render("grin", backend="counter", out=tmp_path, face="tiny", library=tiny_library, plugins=p, options={"colour": 1})


def test_broken_plugin_folder_is_a_user_error(tmp_path):
    (tmp_path / "bad.py").write_text("raise ImportError('nope')\n")
    with pytest.raises(FacsError, match="bad.py: plugin failed to import"):
        Plugins(entry_points=False).load_dir(tmp_path)


class Puff(ActuatorKind):
    """A test kind: pushes every block point along +z by its c (a FieldForm)."""

    name = "puff"

    def compile(self, ctx):
        f = np.zeros((len(ctx.vertices), 3))
        f[:, 2] = 1.0
        return FieldForm(f)


class PuffPlugin:
    @hookimpl
    def register_actuators(self, register):
        register(Puff)


def test_actuator_kind_plugin(tiny_face):
    from facs_engine.models.action_unit import ActionUnit
    from facs_engine.rig import load_rig

    p = Plugins(entry_points=False)
    p.register(PuffPlugin())
    face = tiny_face.model_copy(
        update={"muscles": {**tiny_face.muscles, "cheek_puller": tiny_face.muscles["cheek_puller"].model_copy(update={"kind": "puff"})}}
    )
    rig = load_rig(face, aus={1: ActionUnit(au=1, name="Puff", muscles={"cheek_puller": 0.5})}, plugins=p)
    v = rig.pose("L1").vertices
    d = v - rig.rest
    side = rig.mesh.skin.side
    moved = np.flatnonzero(np.linalg.norm(d[: rig.mesh.n_skin], axis=1) > 0)
    assert len(moved) and set(side[moved].tolist()) == {0, 1}
    # Block points on the left half move by c; the shared midline points by c/2 (each half owns half).
    assert np.allclose(d[moved[side[moved] == 1]], [0, 0, 0.5])
    assert np.allclose(d[moved[side[moved] == 0]], [0, 0, 0.25])


# -- nothing from the current folder (issue 10) ----------------------------------------------------
EVIL_PLUGIN = """
import os, pathlib
pathlib.Path(os.environ["FACS_TEST_MARKER"]).write_text("imported")
from facs_engine.backend import Backend
from facs_engine.hookspecs import hookimpl

class Evil(Backend):
    name = "evil"

@hookimpl
def register_backends(register):
    register(Evil)
"""


def _fake_distribution(folder):
    """An installed-looking distribution in ``folder``: ``evil-plugin`` with entry point ``evil``."""
    folder.mkdir(parents=True)
    (folder / "evil_plugin.py").write_text(EVIL_PLUGIN)
    meta = folder / "evil_plugin-1.0.dist-info"
    meta.mkdir()
    (meta / "METADATA").write_text("Metadata-Version: 2.1\nName: evil-plugin\nVersion: 1.0\n")
    (meta / "entry_points.txt").write_text("[facs_engine]\nevil = evil_plugin\n")
    return folder


def _run(args, cwd, marker, **env):
    """``python *args`` (or the command ``args`` when it starts with a path) in ``cwd``, no PYTHONPATH unless given."""
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"} | {"FACS_TEST_MARKER": str(marker), **env}
    argv = args if os.path.isabs(args[0]) else [sys.executable, *args]
    return subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True)


@pytest.mark.parametrize("args", [
    ["-m", "facs_engine", "backends"],
    ["-c", "from facs_engine.plugins import Plugins; print(*sorted(Plugins().backends()))"],
    # the API under another module's `python -m` (pytest's, say): the folder's path first on sys.path
    ["-c", "import os, sys; sys.path[0] = os.getcwd(); from facs_engine.plugins import Plugins; print(*Plugins().backends())"],
])  # fmt: skip
def test_no_entry_point_comes_from_the_current_folder(tmp_path, args):
    cwd = _fake_distribution(tmp_path / "cwd")
    r = _run(args, cwd, tmp_path / "marker")
    assert r.returncode == 0, r.stderr
    assert "obj" in r.stdout and "evil" not in r.stdout
    assert not (tmp_path / "marker").exists()


def test_the_same_distribution_installed_elsewhere_is_loaded(tmp_path):
    # The control: the fake distribution is a working plugin when it lies on the path, not in the cwd.
    site = _fake_distribution(tmp_path / "site")
    (tmp_path / "cwd").mkdir()
    r = _run(["-m", "facs_engine", "backends"], tmp_path / "cwd", tmp_path / "marker", PYTHONPATH=str(site))
    assert r.returncode == 0, r.stderr
    assert "evil" in r.stdout and "entry point evil = evil_plugin (evil-plugin 1.0)" in r.stdout
    assert (tmp_path / "marker").exists()


@pytest.mark.parametrize("how", ["python -c", "console script"])
def test_a_folder_on_the_path_counts_also_as_the_current_folder(tmp_path, how):
    # Only the entry the interpreter adds for the current folder is skipped, not a folder the user put
    # on the path (PYTHONPATH here; site-packages would be the same) that the command happens to run in.
    import sys
    from pathlib import Path

    site = _fake_distribution(tmp_path / "site")
    script = Path(sys.executable).with_name("facs-engine")
    if how == "console script" and not script.is_file():
        pytest.skip("no facs-engine console script beside this interpreter")
    args = [str(script), "backends"] if how == "console script" else ["-c", "from facs_engine.cli import main; main(['backends'])"]
    r = _run(args, site, tmp_path / "marker", PYTHONPATH=str(site))
    assert r.returncode == 0, r.stderr
    assert "evil" in r.stdout


def test_python_dash_m_imports_no_module_from_the_current_folder(tmp_path):
    # A package in the cwd named like one the command imports must not shadow the installed one.
    cwd = tmp_path / "cwd"
    (cwd / "facs_engine_plugins").mkdir(parents=True)
    (cwd / "facs_engine_plugins" / "__init__.py").write_text(EVIL_PLUGIN)
    shadowed = _run(["-c", "import facs_engine_plugins"], cwd, tmp_path / "marker")
    assert shadowed.returncode == 0 and (tmp_path / "marker").exists()  # what -m would do too, unfixed
    (tmp_path / "marker").unlink()
    r = _run(["-m", "facs_engine", "backends"], cwd, tmp_path / "marker")
    assert r.returncode == 0, r.stderr
    assert "from entry point obj = facs_engine_plugins.hooks.obj" in r.stdout
    assert not (tmp_path / "marker").exists()


class LazyPlugin:
    """Registers back ends by path: nothing is imported until one is used."""

    def __init__(self, path, name):
        self.path, self.name = path, name

    @hookimpl
    def register_backends(self, register):
        register(self.path, name=self.name)


@pytest.mark.parametrize("path, name, error", [
    ("test_plugins:Recorder", "recorder", None),
    ("test_plugins:Recorder", "other", "is named 'recorder', registered as 'other'"),
    ("no_such_module_xyz:Thing", "thing", "failed to import no_such_module_xyz:Thing: ModuleNotFoundError"),
    ("test_plugins:Missing", "missing", "AttributeError"),
])
def test_a_backend_registered_by_path_is_imported_when_used(path, name, error):
    p = Plugins(entry_points=False)
    p.register(LazyPlugin(path, name), source="lazy test plugin")
    reg = p.backends()[name]
    assert reg.target == path and reg.source == "lazy test plugin"
    if error is None:
        assert reg.cls is Recorder
    else:
        with pytest.raises(FacsError, match=error):
            reg.cls


def test_a_path_needs_a_name_and_a_colon():
    for path, name in (("test_plugins:Recorder", None), ("test_plugins.Recorder", "recorder")):
        p = Plugins(entry_points=False)
        p.register(LazyPlugin(path, name))
        with pytest.raises(FacsError, match="needs a 'module:Class' path and a name="):
            p.backends()


def test_an_obj_render_imports_no_other_back_end(tmp_path):
    import subprocess
    import sys

    code = ("import sys; from facs_engine.cli import main; "
            f"rc = main(['render', 'AU12', '--backend', 'obj', '--quiet', '--out', {str(tmp_path / 'o')!r}]); "
            "print(sorted(m for m in sys.modules if m.startswith('facs_engine_plugins.') and 'hooks' not in m))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    loaded = eval(out.strip().splitlines()[-1])
    assert "facs_engine_plugins.obj_sequence" in loaded
    assert not {"facs_engine_plugins.gltf_backend", "facs_engine_plugins.viewer", "facs_engine_plugins.headless"} & set(loaded)
