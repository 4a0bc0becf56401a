"""The core's import layers, read statically from the source (lazy imports inside functions count).

* The core (``src/facs_engine``) never imports GL or window libraries, nor the back ends' package.
* The data and compile layers (models, actuators, library, rig, plugins, targets, the ``subdivide``
  command) never reach the facade (``api``) or the command line (``cli``), directly or through
  other core modules: the facade sits on top of them, not beside them.
* Start-up (run in fresh interpreters): the CLI parser, with every entry-point module imported,
  imports no numpy, scipy, pydantic, ruamel or GL; ``list aus`` no numpy.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import facs_engine
import facs_engine.actuators
from facs_engine.plugins import BUILTIN_PLUGINS

SRC = Path(facs_engine.__file__).parent
FORBIDDEN_IN_CORE = {"moderngl", "glfw", "imgui_bundle", "facs_engine_plugins"}
TOP = {"facs_engine.api", "facs_engine.cli", "facs_engine.__main__"}
LOWER = ["facs_engine.models", "facs_engine.actuators", "facs_engine.library", "facs_engine.rig", "facs_engine.plugins",
         "facs_engine.targets", "facs_engine.subdivision_cli", "facs_engine.scheduler"]  # fmt: skip


def module_name(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def _executed(tree: ast.AST):
    """Every node except those under ``if TYPE_CHECKING:`` (annotations only; never run)."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            todo.extend(node.orelse)
            continue
        todo.extend(ast.iter_child_nodes(node))


def imports(source: str, module: str, is_package: bool = False) -> set[str]:
    """Absolute names of every module ``source`` imports anywhere (relative imports resolved)."""
    package = module if is_package else module.rpartition(".")[0]
    out: set[str] = set()
    for node in _executed(ast.parse(source)):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                prefix = ".".join(base + ([node.module] if node.module else []))
            else:
                prefix = node.module or ""
            out.add(prefix)
            # ``from . import x`` and ``from .pkg import sub`` may name modules: keep both readings.
            out.update(f"{prefix}.{a.name}" for a in node.names)
    return out


def core_graph() -> dict[str, set[str]]:
    graph = {}
    for path in sorted(SRC.rglob("*.py")):
        name = module_name(path)
        graph[name] = imports(path.read_text(encoding="utf-8"), name, path.name == "__init__.py")
    # plugins.py imports its built-in plugin modules by name (importlib), as llm does.
    graph["facs_engine.plugins"] |= set(BUILTIN_PLUGINS)
    # Packages whose attributes are imported on first use (PEP 562): ``from facs_engine import render``
    # imports facs_engine.api.
    for package in (facs_engine, facs_engine.actuators):
        for attr, mod in package._EXPORTS.items():
            graph[f"{package.__name__}.{attr}"] = {f"{package.__name__}.{mod}"}
    return graph


def reachable(graph: dict[str, set[str]], start: str) -> dict[str, str]:
    """Core modules reachable from ``start`` -> the module that imports each (for the message)."""
    seen = {start: ""}
    todo = [start]
    while todo:
        mod = todo.pop()
        for dep in graph.get(mod, ()):
            if dep in graph and dep not in seen:
                seen[dep] = mod
                todo.append(dep)
    return seen


def chain(seen: dict[str, str], end: str) -> str:
    path = [end]
    while seen[path[-1]]:
        path.append(seen[path[-1]])
    return " <- ".join(path)


def test_the_import_reader_resolves_relative_and_lazy_imports():
    src = "from .api import render\nfrom . import cli\ndef f():\n    import moderngl\n    from ..rig import Rig\n"
    found = imports(src, "facs_engine.models.face")
    assert {"facs_engine.models.api", "facs_engine.models.cli", "moderngl", "facs_engine.rig"} <= found
    typing_only = "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .api import X\nelse:\n    import glfw\n"
    assert "glfw" in imports(typing_only, "facs_engine.m") and "facs_engine.api" not in imports(typing_only, "facs_engine.m")
    assert "facs_engine.actuators.base" in imports("from .base import X", "facs_engine.actuators", is_package=True)


def test_the_core_never_imports_gl_or_the_back_ends():
    bad = {
        f"{mod} imports {dep}"
        for mod, deps in core_graph().items()
        for dep in deps
        if dep.split(".")[0] in FORBIDDEN_IN_CORE
    }
    assert not bad, sorted(bad)


@pytest.mark.parametrize("start", LOWER)
def test_lower_layers_never_reach_the_api_or_the_cli(start):
    graph = core_graph()
    starts = [m for m in graph if m == start or m.startswith(start + ".")]
    assert starts, f"no module {start}"
    for s in starts:
        seen = reachable(graph, s)
        hits = [chain(seen, m) for m in TOP if m in seen]
        assert not hits, hits


def test_the_graph_sees_a_reach_through_another_module():
    graph = {"a.low": {"a.mid"}, "a.mid": {"a.api"}, "a.api": set()}
    assert chain(reachable(graph, "a.low"), "a.api") == "a.api <- a.mid <- a.low"


def test_the_cli_and_package_import_no_heavy_module_until_a_command_needs_it():
    # What `facs-engine --help` costs in the core itself: the parser with the built-in plugins.
    code = (
        "import sys, facs_engine, facs_engine.cli as cli\n"
        "from facs_engine.plugins import Plugins\n"
        "cli._parser(Plugins(entry_points=False)).format_help()\n"
        "heavy = sorted({m.split('.')[0] for m in sys.modules} & {'numpy', 'scipy', 'pydantic', 'ruamel'})\n"
        "print(','.join(heavy))\n"
        "assert facs_engine.AURef.__name__ == 'AURef' and 'numpy' not in sys.modules\n"
        "from facs_engine.actuators import ActuatorKind\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == ""


HEAVY = {"numpy", "scipy", "pydantic", "ruamel", "moderngl", "glfw", "imgui_bundle"}


def heavy_imports(code: str, heavy: set[str]) -> list[str]:
    """The packages of ``heavy`` imported by running ``code`` (which must succeed) in a fresh interpreter."""
    probe = f"{code}\nimport sys\nprint(*sorted({{m.split('.')[0] for m in sys.modules}} & set(sys.argv[1:])))\n"
    r = subprocess.run([sys.executable, "-c", probe, *sorted(heavy)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout.split()


def test_the_entry_point_modules_and_the_whole_parser_import_no_heavy_module():
    # Every command line imports every entry-point module: they import their back ends in their hooks.
    code = (
        "import facs_engine.cli as cli\nfrom facs_engine.plugins import Plugins\n"
        "plugins = Plugins()\ntext = cli._parser(plugins).format_help()\n"
        "assert {'obj', 'gltf', 'headless', 'viewer'} <= {n for n, _ in plugins.pm.list_name_plugin()}, plugins.broken\n"
        "assert not plugins.broken and 'view' in text and 'subdivide' in text, plugins.broken\n"
    )
    assert heavy_imports(code, HEAVY) == []


def test_list_aus_imports_no_numpy():
    # It reads AU files only: no face file, so no actuator kind (numpy) is needed to check one.
    code = (
        "import contextlib, io\nfrom facs_engine.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()) as out:\n    assert main(['list', 'aus']) == 0\n"
        "assert 'AU12' in out.getvalue()\n"
    )
    assert heavy_imports(code, {"numpy", "scipy"}) == []


def test_the_back_ends_register_from_their_light_entry_points():
    from facs_engine.plugins import Plugins
    from facs_engine_plugins.gltf_backend import GltfBackend
    from facs_engine_plugins.headless import Headless
    from facs_engine_plugins.obj_sequence import ObjSequence
    from facs_engine_plugins.viewer import ViewerBackend

    found = Plugins().backends()
    for name, cls in {"obj": ObjSequence, "gltf": GltfBackend, "headless": Headless, "viewer": ViewerBackend}.items():
        assert found[name].cls is cls
        assert f"entry point {name} = facs_engine_plugins.hooks.{name} " in found[name].source


def test_lazy_attributes_are_the_modules_own_and_unknown_names_fail():
    from facs_engine.intensity import AURef
    from facs_engine.rig import load_rig

    assert facs_engine.AURef is AURef and facs_engine.load_rig is load_rig
    assert set(facs_engine.__all__) <= set(dir(facs_engine))
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        facs_engine.nope  # noqa: B018
