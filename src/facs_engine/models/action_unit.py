"""An AU file of the FACS library: which muscles (and rotations) a full-intensity AU drives."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from .common import SCHEMA_VERSION, Strict
from .face import MuscleName

#: Rotation channels an AU may drive, in degrees at full intensity.
ROTATION_CHANNELS = ("jaw", "eyes_yaw", "eyes_pitch", "head_yaw", "head_pitch", "head_roll")
#: Translation channels, in cm at full intensity.
TRANSLATION_CHANNELS = ("head_forward",)
#: Every motion channel of a frame, in this order.
CHANNELS = ROTATION_CHANNELS + TRANSLATION_CHANNELS


class Rotations(Strict):
    """Rotations of a full-intensity AU, degrees. jaw > 0 opens; yaw > 0 turns to the face's left;
    pitch > 0 looks/tilts up; roll > 0 tilts the crown toward the face's left."""

    jaw: float = 0.0
    eyes_yaw: float = 0.0
    eyes_pitch: float = 0.0
    head_yaw: float = 0.0
    head_pitch: float = 0.0
    head_roll: float = 0.0


class Translations(Strict):
    """Translations of a full-intensity AU, cm. head_forward > 0 moves the head along the face's +z
    (AU57), < 0 back (AU58); the neck bends to follow, its lowest row stays in place."""

    head_forward: float = 0.0


class ActionUnit(Strict):
    """One FACS action unit."""

    schema_version: Literal[1] = SCHEMA_VERSION
    au: int = Field(ge=1, le=99, description="the FACS number")
    name: str = Field(min_length=1, description="the FACS name, e.g. 'Upper Lip Raiser'")
    description: str = ""
    muscles: dict[MuscleName, Annotated[float, Field(ge=-1.0)]] = Field(
        default_factory=dict,
        description="muscle name -> stretch coefficient c at full intensity (negative contracts, >= -1)",
    )
    rotations: Rotations = Field(default_factory=Rotations)
    translations: Translations = Field(default_factory=Translations)
    wrinkles: dict[MuscleName, Annotated[float, Field(ge=0.0, le=1.0)]] = Field(
        default_factory=dict,
        description="wrinkle region (the face's appearance.wrinkles) -> weight at full intensity, 0..1; "
        "AUs sharing a region add, clamped to 1",
    )
