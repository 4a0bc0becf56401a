"""facs-engine: animate a human face from FACS action units.

    >>> import facs_engine as fe
    >>> rig = fe.load_rig()                      # the shipped default face and FACS library
    >>> pose = rig.pose("AU6+AU12C")             # (V, 3) float32 vertices in pose.vertices
    >>> fe.render("smile", backend="obj", out="out/smile")

The names below are imported on first use (PEP 562), so ``import facs_engine`` and the CLI's
``--help`` do not pay for numpy, scipy and every data model up front.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .lazy import lazy_attributes

__version__ = "0.1.0"

#: Public name -> the module that defines it.
_EXPORTS = {
    "AURef": "intensity",
    "DataError": "errors",
    "FacsError": "errors",
    "Library": "library",
    "load_library": "library",
    "Pose": "rig",
    "Rig": "rig",
    "load_rig": "rig",
    "read_table": "api",
    "render": "api",
    "RenderResult": "api",
    "Target": "targets",
    "resolve_face": "targets",
    "resolve_target": "targets",
}

__all__ = sorted(_EXPORTS)

if TYPE_CHECKING:
    from .api import RenderResult, read_table, render
    from .errors import DataError, FacsError
    from .intensity import AURef
    from .library import Library, load_library
    from .rig import Pose, Rig, load_rig
    from .targets import Target, resolve_face, resolve_target


__getattr__ = lazy_attributes(__name__, _EXPORTS, globals())


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])
