"""Entry point ``headless``: the offscreen OpenGL back end (:mod:`facs_engine_plugins.headless`)."""

from facs_engine.hookspecs import hookimpl


@hookimpl
def register_backends(register):
    from ..headless import Headless

    register(Headless)
