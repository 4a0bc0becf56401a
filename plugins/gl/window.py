"""A glfw window with an OpenGL 3.3 core context that moderngl draws into (the viewer's, an editor's).

The glfw wheel bundles libglfw; it runs under X11 or Xvfb (Mesa's llvmpipe when there is no GPU) or
Wayland. glfw and moderngl are imported when a window opens, not when this module is imported.
"""

from __future__ import annotations

import os

from facs_engine.errors import FacsError

from .context import GLContext


def require_glfw():
    """The glfw module, or a FacsError naming the extra to install."""
    try:
        import glfw
    except ImportError:
        raise FacsError("the viewer needs the Python package glfw: pip install -e '.[render]'") from None
    return glfw


def have_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class GlfwLoader:
    """moderngl's loader protocol over glfw: GL entry points from glfwGetProcAddress (GLX or EGL alike)."""

    def __init__(self, glfw, window):
        self.glfw, self.window = glfw, window

    def load_opengl_function(self, name: str) -> int:
        return self.glfw.get_proc_address(name) or 0

    def load(self, name: str) -> int:  # older moderngl spelling
        return self.load_opengl_function(name)

    def __enter__(self):
        self.glfw.make_context_current(self.window)
        return self

    def __exit__(self, *args) -> None:
        pass

    def release(self) -> None:
        pass


class Window:
    """An open glfw window (``handle``) and its moderngl context (``glc``); :meth:`close` ends both.

    Sizes: ``size`` in window (screen) units, ``framebuffer_size`` in pixels; ``scale`` is pixels per
    unit (2 on a HiDPI screen).
    """

    def __init__(self, width: int, height: int, title: str, visible: bool = True):
        glfw = require_glfw()
        if not have_display():
            raise FacsError("the viewer needs a display (DISPLAY is not set): run it under X11, or xvfb-run -a facs-engine view ...")
        if not glfw.init():
            raise FacsError("glfw could not initialise (no usable display?); try xvfb-run -a")
        _terminate_at_exit(glfw)
        self.glfw = glfw
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        glfw.window_hint(glfw.VISIBLE, bool(visible))
        glfw.window_hint(glfw.SAMPLES, 0)
        self.handle = glfw.create_window(int(width), int(height), title, None, None)
        if not self.handle:
            raise FacsError("glfw could not open an OpenGL 3.3 core window")
        glfw.make_context_current(self.handle)
        glfw.swap_interval(0)
        import moderngl

        try:
            ctx = moderngl.create_context(context=GlfwLoader(glfw, self.handle), require=330)
        except Exception:
            self._destroy()
            raise
        self.glc = GLContext(ctx, "window")
        self.ctx = ctx

    @property
    def framebuffer_size(self) -> tuple[int, int]:
        return self.glfw.get_framebuffer_size(self.handle)

    @property
    def size(self) -> tuple[int, int]:
        return self.glfw.get_window_size(self.handle)

    @property
    def scale(self) -> float:
        fw, _ = self.framebuffer_size
        ww, _ = self.size
        return fw / ww if ww else 1.0

    def make_current(self) -> None:
        self.glfw.make_context_current(self.handle)

    def swap(self) -> None:
        self.glfw.swap_buffers(self.handle)

    def poll(self) -> None:
        self.glfw.poll_events()

    def wait(self, seconds: float) -> None:
        self.glfw.wait_events_timeout(seconds)

    def should_close(self) -> bool:
        return bool(self.glfw.window_should_close(self.handle))

    def request_close(self) -> None:
        self.glfw.set_window_should_close(self.handle, True)

    def close(self) -> None:
        """Release the context and destroy the window (call after releasing what was drawn with it)."""
        if self.handle is None:
            return
        self.make_current()
        self.ctx.release()
        self._destroy()

    def _destroy(self) -> None:
        self.glfw.destroy_window(self.handle)
        self.handle = None


_TERMINATE_REGISTERED = False


def _terminate_at_exit(glfw) -> None:
    """glfw stays initialised for the process and terminates at exit: under Xvfb/GLX, glfwInit after
    a glfwTerminate finds no GLXFBConfig once imgui-bundle's own libglfw is loaded (a second window
    in one process, e.g. the editor after the viewer, would fail)."""
    global _TERMINATE_REGISTERED
    if not _TERMINATE_REGISTERED:
        import atexit

        atexit.register(glfw.terminate)
        _TERMINATE_REGISTERED = True


def run_and_close(app, frames: int | None, screenshot: str | None, run=None) -> int:
    """The ``view`` and ``edit`` commands' loop: run ``app`` (a viewer or an editor) until its window
    closes or ``frames`` were drawn, write the window to ``screenshot`` (a PNG) if given, close it.
    ``run(max_frames=...)`` replaces ``app.run`` as the loop (live input drives the viewer its own way)."""
    try:
        (run or app.run)(max_frames=frames)
        if screenshot:
            app.screenshot("window", path=screenshot)
            print(screenshot)
    finally:
        app.close()
    return 0
