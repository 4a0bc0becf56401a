"""Entry point ``obj``: the OBJ sequence back end (:mod:`facs_engine_plugins.obj_sequence`)."""

from facs_engine.hookspecs import hookimpl


@hookimpl
def register_backends(register):
    from ..obj_sequence import ObjSequence

    register(ObjSequence)
