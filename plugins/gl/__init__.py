"""The OpenGL layer of the render back ends (``headless``, ``viewer``), one concept per module.

* :mod:`.settings` -- :class:`RenderSettings`, the one pydantic model of what a render looks like;
* :mod:`.color` -- sRGB <-> linear, colour parsing;
* :mod:`.camera` -- orbit cameras, the paper's four views and their framing (pure numpy);
* :mod:`.shaders` -- GLSL sources in ``shaders/*.glsl``, loaded with a tiny ``#include``;
* :mod:`.occlusion` -- the per-vertex ambient-occlusion bake;
* :mod:`.scene` -- :class:`SceneRenderer`, the renderer both back ends share;
* :mod:`.context` -- headless contexts (EGL, OSMesa);
* the viewer: :mod:`.window` (a glfw window and its context), :mod:`.playback` (the timeline),
  :mod:`.sliders` (the live pose as data), :mod:`.panel` (the side panel in Dear ImGui, :mod:`.imgui_layer`),
  :mod:`.input` (keys and mouse), :mod:`.viewer` (the :class:`Viewer` that composes them).

Nothing here imports moderngl or glfw at module import time; :func:`missing_packages` says whether
the ``render`` extra is installed without importing it.
"""

from __future__ import annotations

import importlib.util

#: The Python packages of the ``render`` extra each back end needs.
HEADLESS_PACKAGES = ("moderngl",)
VIEWER_PACKAGES = ("moderngl", "glfw", "imgui_bundle")


def missing_packages(names: tuple[str, ...]) -> list[str]:
    """The names in ``names`` that cannot be imported (found without importing them)."""
    return [n for n in names if importlib.util.find_spec(n) is None]


def unavailable_reason(names: tuple[str, ...]) -> str | None:
    """One line saying why a back end needing ``names`` cannot run here, or None when it can."""
    missing = missing_packages(names)
    if not missing:
        return None
    from .context import RENDER_EXTRA_HINT

    return f"unavailable: needs the Python package{'s' if len(missing) > 1 else ''} {', '.join(missing)}; {RENDER_EXTRA_HINT}"
