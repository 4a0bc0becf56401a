"""Headless OpenGL contexts for the render back ends: OSMesa (via ctypes) or EGL, hosting moderngl.

``create_context("auto")`` tries EGL first (``libegl1`` with Mesa's EGL driver: a GPU when there is
one, else llvmpipe; needs no display), then OSMesa (pure software; Debian package ``libosmesa6``),
which Mesa 25.1 removed, so newer distributions lack it; ``"osmesa"`` still picks it explicitly.
Both give an OpenGL 3.3+ core context; when neither works a :class:`facs_engine.errors.FacsError`
names the system package to install.

moderngl is imported lazily, inside functions, so importing this module never needs GL.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from dataclasses import dataclass
from typing import Any

from facs_engine.errors import FacsError

RENDER_EXTRA_HINT = "install the render extra: pip install -e '.[render]' (or run scripts/bootstrap.sh)"

GL_KINDS = ("auto", "egl", "osmesa")
#: The order ``gl=auto`` tries.
AUTO_ORDER = ("egl", "osmesa")

# OSMesa constants (GL/osmesa.h)
_OSMESA_RGBA = 0x1908
_OSMESA_FORMAT = 0x22
_OSMESA_DEPTH_BITS = 0x30
_OSMESA_STENCIL_BITS = 0x31
_OSMESA_ACCUM_BITS = 0x32
_OSMESA_PROFILE = 0x33
_OSMESA_CORE_PROFILE = 0x34
_OSMESA_CONTEXT_MAJOR_VERSION = 0x36
_OSMESA_CONTEXT_MINOR_VERSION = 0x37
_GL_UNSIGNED_BYTE = 0x1401

_OSMESA_LIBS = ("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so")


def _load_osmesa() -> ctypes.CDLL:
    errors = []
    names = list(_OSMESA_LIBS)
    found = ctypes.util.find_library("OSMesa")
    if found and found not in names:
        names.append(found)
    for name in names:
        try:
            lib = ctypes.CDLL(name)
        except OSError as exc:
            errors.append(str(exc))
            continue
        lib.OSMesaMakeCurrent.restype = ctypes.c_ubyte
        lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_int]
        lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
        lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
        lib.OSMesaDestroyContext.restype = None
        lib.OSMesaDestroyContext.argtypes = [ctypes.c_void_p]
        lib.OSMesaCreateContextExt.restype = ctypes.c_void_p
        lib.OSMesaCreateContextExt.argtypes = [ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_void_p]
        if hasattr(lib, "OSMesaCreateContextAttribs"):
            lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
            lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
        return lib
    raise OSError("; ".join(errors) or "libOSMesa not found")


class OSMesaLoader:
    """A moderngl context loader over an OSMesa context: ``load_opengl_function``, ``release``.

    The context is made current on a tiny client buffer; all real rendering goes to moderngl
    framebuffer objects, so the buffer's size does not matter. ``__enter__`` makes it current again
    (moderngl calls it for ``with ctx:``), which matters when several contexts live in one process.
    """

    _SIZE = 4

    def __init__(self) -> None:
        self.lib = _load_osmesa()
        self.handle = None
        if hasattr(self.lib, "OSMesaCreateContextAttribs"):
            attrs = [
                _OSMESA_FORMAT, _OSMESA_RGBA,
                _OSMESA_DEPTH_BITS, 24,
                _OSMESA_STENCIL_BITS, 8,
                _OSMESA_ACCUM_BITS, 0,
                _OSMESA_PROFILE, _OSMESA_CORE_PROFILE,
                _OSMESA_CONTEXT_MAJOR_VERSION, 3,
                _OSMESA_CONTEXT_MINOR_VERSION, 3,
                0,
            ]  # fmt: skip
            self.handle = self.lib.OSMesaCreateContextAttribs((ctypes.c_int * len(attrs))(*attrs), None)
        if not self.handle:
            self.handle = self.lib.OSMesaCreateContextExt(_OSMESA_RGBA, 24, 8, 0, None)
        if not self.handle:
            raise OSError("OSMesaCreateContext failed")
        self._buffer = (ctypes.c_ubyte * (4 * self._SIZE * self._SIZE))()
        self.make_current()

    def make_current(self) -> None:
        if not self.handle:
            raise RuntimeError("the OSMesa context was released")
        if not self.lib.OSMesaMakeCurrent(self.handle, self._buffer, _GL_UNSIGNED_BYTE, self._SIZE, self._SIZE):
            raise OSError("OSMesaMakeCurrent failed")

    # -- the loader protocol moderngl uses ------------------------------------------------------------
    def load_opengl_function(self, name: str) -> int:
        return self.lib.OSMesaGetProcAddress(name.encode()) or 0

    def load(self, name: str) -> int:  # older moderngl spelling
        return self.load_opengl_function(name)

    def __enter__(self):
        self.make_current()
        return self

    def __exit__(self, *args) -> None:
        pass

    def release(self) -> None:
        if self.handle:
            self.lib.OSMesaDestroyContext(self.handle)
            self.handle = None


@dataclass
class GLContext:
    """A moderngl context and how it was made (``kind``: "osmesa", "egl" or "window")."""

    ctx: Any
    kind: str
    loader: OSMesaLoader | None = None
    _flush: Any = None

    def flush(self) -> None:
        """glFlush: start the queued commands (llvmpipe then rasterises on its threads) and return."""
        if self._flush is None:
            self._flush = _gl_function(self, "glFlush", ctypes.CFUNCTYPE(None)) or (lambda: None)
        self._flush()

    def make_current(self) -> None:
        if self.loader is not None:
            self.loader.make_current()
        elif self.kind == "egl":
            # glcontext's EGL backend makes itself current in __enter__ (and restores in __exit__);
            # entering without exiting leaves it current, which is what we want.
            self.ctx.mglo.__enter__()

    @property
    def renderer(self) -> str:
        return str(self.ctx.info.get("GL_RENDERER", "?"))

    def release(self) -> None:
        if self.ctx is not None:
            self.make_current()
            self.ctx.release()  # moderngl calls loader.release() for OSMesa
            self.ctx = None


def _gl_function(glc: GLContext, name: str, prototype):
    """A core GL entry point that moderngl does not expose, from the context's own loader; None if absent."""
    try:
        if glc.loader is not None:
            address = glc.loader.load_opengl_function(name)
        else:
            egl = ctypes.CDLL(ctypes.util.find_library("EGL") or "libEGL.so.1")
            egl.eglGetProcAddress.restype = ctypes.c_void_p
            egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
            address = egl.eglGetProcAddress(name.encode())
    except OSError:
        return None
    return prototype(address) if address else None


def _osmesa() -> GLContext:
    import moderngl

    loader = OSMesaLoader()
    try:
        ctx = moderngl.create_context(context=loader, require=330)
    except Exception:
        loader.release()
        raise
    return GLContext(ctx, "osmesa", loader)


def _egl() -> GLContext:
    import moderngl

    ctx = moderngl.create_standalone_context(backend="egl", require=330)
    return GLContext(ctx, "egl")


def _import_moderngl() -> None:
    try:
        import moderngl  # noqa: F401
    except ImportError as exc:
        raise FacsError(
            f"the render back ends need the Python package moderngl ({exc}); {RENDER_EXTRA_HINT}"
        ) from None


def create_context(kind: str = "auto") -> GLContext:
    """A headless OpenGL 3.3+ context: ``kind`` is "egl", "osmesa" or "auto" (EGL, then OSMesa)."""
    if kind not in GL_KINDS:
        raise FacsError(f"--set gl={kind}: choose one of {', '.join(GL_KINDS)}")
    _import_moderngl()
    order = AUTO_ORDER if kind == "auto" else (kind,)
    why: dict[str, str] = {}
    for k in order:
        try:
            return _osmesa() if k == "osmesa" else _egl()
        except Exception as exc:  # a missing library shows as OSError, a bad context as moderngl.Error
            why[k] = f"{type(exc).__name__}: {exc}"
    hints = {
        "osmesa": "OSMesa (Debian package libosmesa6: apt-get install libosmesa6)",
        "egl": "EGL (Debian packages libegl1 libegl-mesa0: apt-get install libegl1 libegl-mesa0)",
        # Mesa 25.1 dropped OSMesa; where the package no longer exists, EGL is the way.
    }
    lines = [f"no headless OpenGL 3.3 context could be created (--set gl={kind}):"]
    lines += [f"  {hints[k]} failed: {why[k]}" for k in order]
    raise FacsError("\n".join(lines))

