"""The entry points of the built-in back ends: each module holds only its plugin's hook implementations.

Every command line imports these modules (``facs-engine --help`` lists their commands), so each
imports its back end (numpy, pydantic, the GL layer) inside ``register_backends``, which runs only when
back ends are listed or one is used, and a command's implementation inside the function the command
runs. A third-party plugin keeps its entry-point module light the same way. The back ends themselves
stay where they were (``facs_engine_plugins.obj_sequence``, ``.gltf_backend``, ``.headless``,
``.viewer``), importable directly.
"""
