"""facs-engine: animate a human face from FACS action units.

    >>> import facs_engine as fe
    >>> rig = fe.load_rig()                      # the shipped default face and FACS library
    >>> pose = rig.pose("AU6+AU12C")             # (V, 3) float32 vertices in pose.vertices
    >>> fe.render("smile", backend="obj", out="out/smile")
"""

from .api import load_library, load_rig, read_table, render, resolve_target
from .errors import DataError, FacsError
from .library import Library
from .rig import Pose, Rig

__version__ = "0.1.0"

__all__ = ["load_library", "load_rig", "read_table", "render", "resolve_target", "DataError", "FacsError", "Library", "Pose", "Rig"]
