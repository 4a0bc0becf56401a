"""The plugin hooks of facs-engine (pluggy project name ``facs_engine``).

Every command line (``--help`` too) imports every entry-point module, so a plugin's module should
import only this module at its top and its heavy parts (numpy, pydantic, its Backend classes) inside
the hooks; see ``facs_engine_plugins.hooks`` for the built-in back ends.
"""

from __future__ import annotations

import pluggy

hookspec = pluggy.HookspecMarker("facs_engine")
hookimpl = pluggy.HookimplMarker("facs_engine")


@hookspec
def register_backends(register):
    """Register output back ends: call ``register(BackendClass)``, or ``register("pkg.module:Class", name=...)`` to import it only when used.

    Called when back ends are listed or one is used, never for ``--help``: import the classes here
    (or name them by path: a render imports only the back end it uses).
    """


@hookspec
def register_actuators(register):
    """Register actuator kinds: call ``register(ActuatorKindClass)`` for each."""


@hookspec
def register_commands(subparsers):
    """Add CLI subcommands: ``p = subparsers.add_parser(...)``; ``p.set_defaults(run=fn)`` with ``fn(args) -> int``.

    Called for every command line, ``--help`` included: import what ``fn`` needs inside ``fn``
    (``facs_engine.subdivision_cli`` registers ``subdivide`` this way).
    """
