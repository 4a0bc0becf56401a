"""GLSL sources, kept as ``shaders/*.glsl`` files beside this module.

``source(name, **defines)`` returns a file's text with ``#include "other.glsl"`` lines replaced by that
file (an include cycle is an error) and ``#define NAME value`` lines inserted after the
``#version`` line. ``program(ctx, "gouraud")`` builds ``gouraud.vert.glsl`` + ``gouraud.frag.glsl``; its
defines go to both stages.
"""

from __future__ import annotations

import re
from functools import lru_cache
from importlib.resources import files

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.MULTILINE)


@lru_cache(maxsize=None)
def _read(name: str) -> str:
    return files(__package__).joinpath("shaders", name).read_text(encoding="utf-8")


def _expand(name: str, seen: tuple[str, ...]) -> str:
    if name in seen:
        raise ValueError(f"GLSL include cycle: {' -> '.join(seen + (name,))}")
    return _INCLUDE.sub(lambda m: _expand(m.group(1), seen + (name,)), _read(name))


def source(name: str, **defines: int | float | str) -> str:
    """The GLSL text of ``shaders/<name>``, includes expanded, ``defines`` after ``#version``."""
    text = _expand(name, ())
    if defines:
        head, sep, rest = text.partition("\n")
        if not head.startswith("#version"):
            raise ValueError(f"shaders/{name}: defines need a #version first line")
        text = head + sep + "".join(f"#define {k} {v}\n" for k, v in defines.items()) + rest
    return text


def program(ctx, vertex: str, fragment: str | None = None, **defines):
    """A moderngl program from ``<vertex>.vert.glsl`` and ``<fragment or vertex>.frag.glsl``, ``defines`` in both."""
    return ctx.program(
        vertex_shader=source(f"{vertex}.vert.glsl", **defines),
        fragment_shader=source(f"{fragment or vertex}.frag.glsl", **defines),
    )
