"""What the scheduler hands to back ends: the sequence's metadata once, then one Frame per frame."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # only for annotations: back ends receive the objects, the module needs no import
    import numpy as np

    from .face_mesh import FaceMesh
    from .library import Library
    from .rig import Rig


@dataclass(frozen=True)
class SequenceInfo:
    """Metadata of a sequence, given to a back end's ``start``.

    name : the timeline's (or expression's) name; fps : frames per second; frame_count : frames to come;
    mesh : topology, parts and rest positions (the same for every frame); face : the face's name;
    actuators : names of the compiled actuators, the order of ``Frame.coefficients``;
    creases : skin lattice rows whose normals average only the quads above (the upper-lid edge), in the
    rig's (refined) rows; rig, library : what made the frames, for back ends that pose live (the viewer).
    """

    name: str
    fps: float
    frame_count: int
    mesh: FaceMesh
    face: str
    actuators: tuple[str, ...]
    creases: tuple[int, ...] = ()
    rig: Rig | None = field(default=None, repr=False, compare=False)
    library: Library | None = field(default=None, repr=False, compare=False)


@dataclass(frozen=True)
class Frame:
    """One posed frame.

    index : 0-based frame number; time : seconds (index / fps);
    vertices : (V, 3) float32 positions in cm, the mesh's vertex order;
    intensities : AU intensities of this frame, e.g. {"AU6": 0.8, "L12": 0.5} (0..1);
    coefficients : (K,) float32 clamped stretch factors c, in ``SequenceInfo.actuators`` order;
    clamped : names of actuators whose summed c was clamped this frame;
    rotations : the motion channels after clamping: degrees (jaw, eyes_yaw, ...), head_forward in cm.
    """

    index: int
    time: float
    vertices: np.ndarray
    intensities: dict[str, float]
    coefficients: np.ndarray
    clamped: tuple[str, ...] = ()
    rotations: dict[str, float] = field(default_factory=dict)
