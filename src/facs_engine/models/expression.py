"""Expression and timeline files: coordinated AUs, and how they play over time."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BeforeValidator, Discriminator, Field, StringConstraints, Tag, model_validator

from ..intensity import parse_au_ref, parse_intensity
from ..limits import how_to_raise, limits
from ..timebase import DEFAULT_FPS
from .common import SCHEMA_VERSION, Strict

#: A 0..1 intensity, given as a number or a FACS letter A-E.
Intensity = Annotated[float, BeforeValidator(parse_intensity), Field(description="0..1 or a FACS letter A-E")]


def _au_key(v: object) -> object:
    if isinstance(v, int) and not isinstance(v, bool):
        v = str(v)
    if isinstance(v, str):
        ref, letter = parse_au_ref(v)
        if letter is not None:
            raise ValueError(f"{v!r}: put the intensity in the value (AU12: C), not in the key")
        return str(ref)
    return v


#: An AU key: ``AU12`` (both sides), ``L12`` or ``R12`` (one side).
AUKey = Annotated[str, BeforeValidator(_au_key)]


def _distinct_au_keys(v: object) -> object:
    """Refuse two keys that name the same AU (``{AU12: A, 12: E}``): one would silently win."""
    if isinstance(v, dict):
        seen: dict[str, object] = {}
        for key in v:
            try:
                canonical = _au_key(key)
            except ValueError:
                continue  # reported by the key's own validation
            if isinstance(canonical, str) and canonical in seen:
                raise ValueError(f"{seen[canonical]!r} and {key!r} name the same AU {canonical}; give it once")
            seen[canonical] = key
    return v


#: AU -> intensity, each AU once.
AUIntensities = Annotated[dict[AUKey, Intensity], BeforeValidator(_distinct_au_keys)]
Name = Annotated[str, StringConstraints(pattern=r"^[A-Za-z0-9_.-]+$")]


class Expression(Strict):
    """A named set of AUs with intensities, optionally built on other expressions.

    The AUs of ``based_on`` are merged first (later ones win), then this file's AUs override them.
    """

    schema_version: Literal[1] = SCHEMA_VERSION
    expression: Name = Field(description="the expression's name")
    description: str = ""
    based_on: list[Name] = Field(default_factory=list, description="expressions whose AUs this one starts from")
    aus: AUIntensities = Field(default_factory=dict, description="AU -> intensity")


Ease = Literal["linear", "ease_in_out"]
def _target_kind(v: object) -> str:
    return "aus" if isinstance(v, dict) else "name"


#: A segment's target: an expression name or explicit AU intensities.
Target = Annotated[
    Annotated[Name, Tag("name")] | Annotated[AUIntensities, Tag("aus")],
    Discriminator(_target_kind),
]


class GoTo(Strict):
    """Move from the current state to ``to`` over ``over`` seconds (round(over * fps) frames, the last on ``to``)."""

    to: Target
    over: float = Field(gt=0, description="seconds")
    ease: Ease = "linear"


class Hold(Strict):
    """Keep the current intensities for ``hold`` seconds."""

    hold: float = Field(gt=0, description="seconds")


class Event(Strict):
    """A FACS event (the ``event:`` segment): onset to the ``event`` state, hold it for ``apex``
    seconds, offset back to where it started."""

    event: Target = Field(description="the apex state")
    onset: float = Field(gt=0, description="seconds")
    apex: float = Field(ge=0, description="seconds")
    offset: float = Field(gt=0, description="seconds")
    ease: Ease = "ease_in_out"


#: The old name of :class:`Event`, kept for call sites that still use it.
Apex = Event


def _segment_kind(v: object) -> str | None:
    if isinstance(v, dict):
        for key, kind in (("to", "goto"), ("hold", "hold"), ("event", "event")):
            if key in v:
                return kind
        return None
    return {GoTo: "goto", Hold: "hold", Event: "event"}.get(type(v))


#: A segment is told apart by its first key: ``to`` (GoTo), ``hold`` (Hold) or ``event`` (Event).
Segment = Annotated[
    Annotated[GoTo, Tag("goto")] | Annotated[Hold, Tag("hold")] | Annotated[Event, Tag("event")],
    Discriminator(
        _segment_kind,
        custom_error_type="segment_kind",
        custom_error_message="a segment needs one of the keys 'to' (go to), 'hold' or 'event' (onset/apex/offset)",
    ),
]


class Timeline(Strict):
    """Segments played in order from ``start`` (neutral by default) at ``fps`` frames per second."""

    schema_version: Literal[1] = SCHEMA_VERSION
    timeline: Name = Field(description="the timeline's name")
    description: str = ""
    fps: float = Field(DEFAULT_FPS, gt=0, le=1000, description="frames per second (the paper uses 24)")
    start: Target = Field(default_factory=dict, description="the state before the first segment; {} is neutral")
    segments: list[Segment] = Field(min_length=1)

    @model_validator(mode="after")
    def _frames(self) -> "Timeline":
        # Durations are bounded before any product with fps (1e308 s would overflow), and the total is
        # bounded before anything is planned (a render allocates per frame).
        lim = limits()
        total = 0
        for k, seg in enumerate(self.segments):
            for field in ("over", "hold", "onset", "apex", "offset"):
                t = getattr(seg, field, None)
                if t is None:
                    continue
                if t > lim.seconds:
                    raise ValueError(f"segments.{k}.{field}: {t:g} s is longer than a segment may be {how_to_raise('seconds', t)}")
                n = round(t * self.fps)
                if n < 1 and field != "apex":
                    raise ValueError(f"segments.{k}.{field}: {t:g} s is less than one frame at {self.fps:g} fps")
                total += n
        total += 1  # frame 0, the start state
        if total > lim.frames:
            raise ValueError(f"the timeline makes {total:,} frames at {self.fps:g} fps {how_to_raise('frames', total)}")
        return self
