"""Entry point ``headless``: the offscreen OpenGL back end (:mod:`facs_engine_plugins.headless`)."""

from facs_engine.hookspecs import hookimpl


@hookimpl
def register_backends(register):
    register("facs_engine_plugins.headless:Headless", name="headless")  # imported when used
