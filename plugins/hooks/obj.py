"""Entry point ``obj``: the OBJ sequence back end (:mod:`facs_engine_plugins.obj_sequence`)."""

from facs_engine.hookspecs import hookimpl


@hookimpl
def register_backends(register):
    register("facs_engine_plugins.obj_sequence:ObjSequence", name="obj")  # imported when used
