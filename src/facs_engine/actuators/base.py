"""What an actuator kind is, and the three forms a compiled actuator can take.

A kind turns one muscle of the face file (on one side) into a compiled actuator:

* :class:`FibreForm` — the paper's form: per-fibre weights ``b_ij`` and muscle vectors ``m_i``; the
  displacement is ``sum_i c * b_ij * m_i``. Linear in ``c``; compiled into the rig's sparse operator.
* :class:`FieldForm` — any other displacement field linear in ``c`` (e.g. a sphincter); also compiled
  into the operator.
* :class:`NonlinearForm` — a callable applied after the linear part (e.g. a rotation).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, ClassVar

import numpy as np
from pydantic import BaseModel

from ..models.face import Muscle


@dataclass(frozen=True)
class ActuatorContext:
    """Everything a kind needs to compile one muscle on one side.

    name : "zygomaticus_major.L" or ".R" (a midline muscle also compiles as two halves)
    side : "L" or "R"
    bone, skin : (F, 3) float64 fibre end points, already mirrored for side "R"
    vertices : (K,) int32 skin vertex indices inside the muscle's block on this side
    rest : (V_skin, 3) float64 rest positions of the skin
    params : the kind's validated ``Params`` model, or None
    face : the whole face rig (components, landmarks, lattice), for kinds that need more context
    topology : the skin's SkinTopology (rows, cols, sides of every vertex)
    """

    name: str
    side: str
    muscle: Muscle
    bone: np.ndarray
    skin: np.ndarray
    vertices: np.ndarray
    rest: np.ndarray
    params: BaseModel | None
    face: Any = None
    topology: Any = None


@dataclass(frozen=True)
class FibreForm:
    """weights : (K, F) float64 b_ij for the context's vertices; vectors : (F, 3) float64 m_i."""

    weights: np.ndarray
    vectors: np.ndarray


@dataclass(frozen=True)
class FieldForm:
    """field : (K, 3) float64 displacement of the context's vertices per unit c."""

    field: np.ndarray


@dataclass(frozen=True)
class NonlinearForm:
    """apply(vertices (V, 3) float32, c) moves the skin in place."""

    apply: Callable[[np.ndarray, float], None]


Compiled = FibreForm | FieldForm | NonlinearForm


class ActuatorKind:
    """Base of an actuator kind; subclass, set ``name`` (and ``Params``), implement :meth:`compile`."""

    name: ClassVar[str]
    #: pydantic model (extra="forbid") for ``muscle.params``; None when the kind takes none.
    Params: ClassVar[type[BaseModel] | None] = None

    def compile(self, ctx: ActuatorContext) -> Compiled:  # pragma: no cover - interface
        raise NotImplementedError

    def parse_params(self, params: dict[str, Any]) -> BaseModel | None:
        if self.Params is None:
            if params:
                raise ValueError(f"actuator kind {self.name!r} takes no params")
            return None
        return self.Params.model_validate(params)
