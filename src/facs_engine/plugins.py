"""The plugin manager: entry points (group ``facs_engine``), plugin folders, and the registries they fill.

:func:`default_plugins` is the process-wide manager (entry points are loaded once per process), as
llm keeps its own. The core's own plugins (:data:`BUILTIN_PLUGINS`) register through the same hooks
as third-party ones.

Every command line imports every entry-point module (``--help`` lists the plugins' commands), so an
entry-point module should import only what its hooks need to be defined, and its heavy parts (numpy,
pydantic, a Backend subclass) inside the hooks: ``register_backends`` runs only when back ends are
listed or one is used (``facs_engine_plugins.hooks`` does this for the built-in back ends).
"""

from __future__ import annotations

import functools
import importlib
import importlib.metadata
import importlib.util
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import pluggy

from . import hookspecs
from .errors import FacsError

ENTRY_POINT_GROUP = "facs_engine"

#: The core's plugin modules (as llm lists its default plugins): actuator kinds, the ``subdivide`` command.
BUILTIN_PLUGINS = ("facs_engine.actuators", "facs_engine.subdivision_cli", "facs_engine.capture_cli")

_DEFAULT: Plugins | None = None


def default_plugins() -> Plugins:
    """The process-wide plugin manager (entry points loaded on first use, once)."""
    global _DEFAULT
    if _DEFAULT is None:
        _DEFAULT = Plugins()
    return _DEFAULT


def installed_entry_points(group: str) -> list[tuple[importlib.metadata.EntryPoint, importlib.metadata.Distribution]]:
    """The entry points of ``group`` with their distributions, from ``sys.path`` less the current folder
    that the interpreter put first (``''`` for ``python -c`` and the REPL, its path for ``python -m``).

    A ``*.dist-info`` (or a build's ``*.egg-info``) lying where a command happens to run must not bring
    code into it (issue 10); folders a user puts on the path (``PYTHONPATH``, site-packages) all count.
    A distribution found twice counts once, the first on the path (as ``importlib.metadata.entry_points``).
    """
    path = [p for p in sys.path if p]
    if sys.path and sys.path[0] and os.path.realpath(sys.path[0]) == os.path.realpath(os.curdir):
        path = path[1:]
    found, names = [], set()
    for dist in importlib.metadata.distributions(path=path):
        eps = dist.entry_points.select(group=group)
        if not eps:  # read only these distributions' metadata: parsing all of it costs start-up time
            continue
        name = re.sub(r"[-_.]+", "-", dist.metadata["Name"] or "").lower()  # PEP 503
        if name not in names:
            names.add(name)
            found.extend((ep, dist) for ep in eps)
    return found


@dataclass(frozen=True)
class Registered:
    """A registered class (or the ``"module:Class"`` path it is imported from when first used) and
    where it came from (for ``facs-engine backends``)."""

    target: type | str
    source: str
    name: str = ""

    @functools.cached_property
    def cls(self) -> type:
        """The class; a path is imported now (a failure is a FacsError naming the plugin)."""
        if not isinstance(self.target, str):
            return self.target
        module_name, _, attr = self.target.partition(":")
        try:
            cls = getattr(importlib.import_module(module_name), attr)
        except Exception as exc:
            raise FacsError(f"{self.name!r} ({self.source}) failed to import {self.target}: "
                            f"{type(exc).__name__}: {exc}") from None
        if getattr(cls, "name", None) != self.name:
            raise FacsError(f"{self.source}: {self.target} is named {getattr(cls, 'name', None)!r}, "
                            f"registered as {self.name!r}")
        return cls


class Plugins:
    """A plugin manager plus the back-end and actuator registries its hooks fill."""

    def __init__(self, entry_points: bool = True):
        self.pm = pluggy.PluginManager(ENTRY_POINT_GROUP)
        self.pm.add_hookspecs(hookspecs)
        self._sources: dict[str, str] = {}
        # The core's own plugins register through the same hooks as everyone else's.
        for module_name in BUILTIN_PLUGINS:
            self.register(importlib.import_module(module_name), name=module_name, source=f"built-in ({module_name})")
        #: Entry points that failed to import: name -> why. Reported by ``facs-engine backends``.
        self.broken: dict[str, str] = {}
        if entry_points:
            self._load_entry_points()

    def _load_entry_points(self) -> None:
        for ep, dist in installed_entry_points(ENTRY_POINT_GROUP):
            if self.pm.get_plugin(ep.name) is not None:
                continue
            try:
                plugin = ep.load()
            except Exception as exc:  # a broken plugin must not take the others down with it
                self.broken[ep.name] = f"{ep.value} ({dist.metadata['Name']} {dist.version}): {type(exc).__name__}: {exc}"
                continue
            self.pm.register(plugin, name=ep.name)
            self._sources[ep.name] = f"entry point {ep.name} = {ep.value} ({dist.metadata['Name']} {dist.version})"

    def register(self, plugin: object, name: str | None = None, source: str = "registered from Python") -> None:
        """Register a plugin object (module or class with hook implementations)."""
        name = self.pm.register(plugin, name=name)
        self._sources[name] = source

    def unregister(self, plugin: object) -> None:
        self.pm.unregister(plugin)

    def load_dir(self, folder: str | Path) -> list[str]:
        """Import every ``*.py`` in ``folder`` as a plugin module; returns the names registered."""
        folder = Path(folder)
        if not folder.is_dir():
            raise FacsError(f"--plugins-dir {folder}: not a folder")
        names = []
        for path in sorted(folder.glob("*.py")):
            name = f"facs_engine_dir_plugin_{path.stem}"
            spec = importlib.util.spec_from_file_location(name, path)
            assert spec is not None and spec.loader is not None
            module: ModuleType = importlib.util.module_from_spec(spec)
            sys.modules[name] = module
            try:
                spec.loader.exec_module(module)
            except Exception as exc:
                del sys.modules[name]
                raise FacsError(f"{path}: plugin failed to import: {type(exc).__name__}: {exc}") from None
            if self.pm.get_plugin(name) is not None:
                self.pm.unregister(name=name)
            self.register(module, name=name, source=f"plugins dir {path}")
            names.append(name)
        return names

    # -- registries ------------------------------------------------------------------------------
    def _collect(self, hook_name: str) -> dict[str, Registered]:
        found: dict[str, Registered] = {}
        hook = getattr(self.pm.hook, hook_name)
        for impl in hook.get_hookimpls():
            source = self._sources.get(impl.plugin_name, impl.plugin_name)

            def register(cls: type | str, name: str | None = None, _source: str = source) -> None:
                if isinstance(cls, str):  # "module:Class", imported when used
                    if ":" not in cls or not isinstance(name, str) or not name:
                        raise FacsError(f"{_source}: register({cls!r}) needs a 'module:Class' path and a name=")
                    found[name] = Registered(cls, _source, name)
                    return
                key = getattr(cls, "name", None)
                if not isinstance(key, str) or not key:
                    raise FacsError(f"{_source}: registered class {cls!r} has no 'name'")
                found[key] = Registered(cls, _source, key)

            impl.function(register=register)
        return found

    def backends(self) -> dict[str, Registered]:
        """Back-end name -> class and source."""
        return self._collect("register_backends")

    def actuator_kinds(self) -> dict[str, Registered]:
        """Actuator kind name -> class and source."""
        return self._collect("register_actuators")
