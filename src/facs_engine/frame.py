"""What the frame poser hands to back ends: the sequence's metadata once, then one Frame per frame."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .face_mesh import FaceMesh

if TYPE_CHECKING:  # only for annotations: back ends receive the objects, the module needs no import
    from .library import Library
    from .rig import Rig


@dataclass(frozen=True)
class SequenceInfo:
    """Metadata of a sequence, given to a back end's ``start``.

    name : the timeline's (or expression's) name; fps : frames per second; frame_count : frames to come
    (a timeline: 1 for its start state + round(t * fps) per segment; an expression: 1);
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

    index : 0-based frame number; time : seconds, index / fps (frame 0 is the start state at t = 0);
    vertices : (V, 3) float32 positions in cm, the mesh's vertex order;
    intensities : AU intensities of this frame, interpolated between the segment's key states like the
    coefficients, e.g. {"AU6": 0.8, "L12": 0.5} (0..1);
    coefficients : (K,) float32 stretch factors c, in ``SequenceInfo.actuators`` order: the clamped
    coefficients of the segment's start and end states, interpolated by the segment's profile;
    clamped : names of actuators whose summed c was clamped in a key state this frame draws on (the
    start unless the frame is the end, the end unless it is the start);
    rotations : the motion channels, interpolated the same way between the clamped key states:
    degrees (jaw, eyes_yaw, ...), head_forward in cm.
    """

    index: int
    time: float
    vertices: np.ndarray
    intensities: dict[str, float]
    coefficients: np.ndarray
    clamped: tuple[str, ...] = ()
    rotations: dict[str, float] = field(default_factory=dict)
