"""Actuator kinds: the paper's ``linear`` muscle, the ``eyelid`` and Waters' ``sphincter``.

The built-in kinds register through the same ``register_actuators`` hook as a plugin's, so a face
file names them the same way. The kinds' modules (numpy, pydantic) are imported when the hook is
called, not when the plugin manager starts (``facs-engine --help`` needs none of them).
"""

from __future__ import annotations

from ..hookspecs import hookimpl
from ..lazy import lazy_attributes

#: Public names of this package -> the module that defines them (imported on first access).
_EXPORTS = {
    "ActuatorContext": "base",
    "ActuatorKind": "base",
    "FibreForm": "base",
    "FieldForm": "base",
    "NonlinearForm": "base",
    "LinearMuscle": "muscle",
    "Eyelid": "eyelid",
    "Sphincter": "sphincter",
}

__all__ = list(_EXPORTS)


__getattr__ = lazy_attributes(__name__, _EXPORTS, globals())


@hookimpl
def register_actuators(register):
    from .eyelid import Eyelid
    from .muscle import LinearMuscle
    from .sphincter import Sphincter

    for kind in (LinearMuscle, Eyelid, Sphincter):
        register(kind)
