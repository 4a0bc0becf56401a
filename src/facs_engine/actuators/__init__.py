"""Actuator kinds. Built-in kinds register through the same ``register_actuators`` hook as plugins."""

from __future__ import annotations

from ..hookspecs import hookimpl
from .base import ActuatorContext, ActuatorKind, FibreForm, FieldForm, NonlinearForm
from .muscle import LinearMuscle

__all__ = ["ActuatorContext", "ActuatorKind", "FibreForm", "FieldForm", "NonlinearForm", "LinearMuscle"]


@hookimpl
def register_actuators(register):
    register(LinearMuscle)
