"""Entry point ``gltf``: the glTF 2.0 back end (:mod:`facs_engine_plugins.gltf_backend`)."""

from facs_engine.hookspecs import hookimpl


@hookimpl
def register_backends(register):
    register("facs_engine_plugins.gltf_backend:GltfBackend", name="gltf")  # imported when used
