"""AU intensities: the 0..1 scale, FACS letters A-E, OpenFace's 0-5, and AU references like ``L12C``.

See CONVENTIONS.md for the mapping.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal

#: FACS intensity letters on the 0..1 scale: A trace, B slight, C marked, D severe, E maximum.
LETTERS: dict[str, float] = {"A": 0.2, "B": 0.4, "C": 0.6, "D": 0.8, "E": 1.0}

Side = Literal["", "L", "R"]

_AU_REF = re.compile(r"^(?P<side>[LR])?(?:AU)?(?P<num>\d{1,3})(?P<letter>[A-E])?$")


def parse_intensity(value: object) -> float:
    """A number in 0..1 or a FACS letter A-E, as a float in 0..1. Raises ValueError otherwise."""
    if isinstance(value, bool):
        raise ValueError("an intensity is a number in 0..1 or a letter A-E, not a boolean")
    if isinstance(value, str):
        key = value.strip().upper()
        if key in LETTERS:
            return LETTERS[key]
        try:
            value = float(key)
        except ValueError:
            raise ValueError(f"intensity {value!r} is neither a number in 0..1 nor a FACS letter A-E") from None
    if isinstance(value, (int, float)):
        v = float(value)
        if not 0.0 <= v <= 1.0:
            raise ValueError(f"intensity {v:g} is outside 0..1 (use the letters A-E or from_openface() for 0-5)")
        return v
    raise ValueError(f"an intensity is a number in 0..1 or a letter A-E, got {type(value).__name__}")


def from_openface(r: float) -> float:
    """OpenFace's AU_r intensity (0-5) on this engine's 0..1 scale: r / 5, clipped."""
    return min(max(float(r) / 5.0, 0.0), 1.0)


def to_letter(v: float) -> str:
    """The FACS letter nearest to a 0..1 intensity ('' for 0 and values under half of A)."""
    if v < LETTERS["A"] / 2:
        return ""
    return min(LETTERS, key=lambda k: abs(LETTERS[k] - v))


@dataclass(frozen=True, order=True)
class AURef:
    """One AU, on both sides ("") or one side ("L"/"R")."""

    number: int
    side: Side = ""

    def __str__(self) -> str:
        return f"{self.side}{self.number}" if self.side else f"AU{self.number}"


def parse_au_ref(text: str) -> tuple[AURef, float | None]:
    """``"AU12"``, ``"12"``, ``"L12"``, ``"AU12C"``, ``"R14A"`` -> (AURef, letter intensity or None)."""
    m = _AU_REF.match(text.strip().upper()) if isinstance(text, str) else None
    if m is None:
        raise ValueError(
            f"{text!r} is not an AU reference; write AU12, L12 or R12, optionally with a letter A-E (AU12C)"
        )
    ref = AURef(int(m["num"]), m["side"] or "")  # type: ignore[arg-type]
    return ref, (LETTERS[m["letter"]] if m["letter"] else None)


def parse_au_list(text: str) -> dict[AURef, float]:
    """Inline AUs ``"AU6+AU12C"`` or ``"1+2+5B"``; an AU with no letter is at full intensity (1.0).

    ``AU12:0.35`` gives a numeric intensity. Repeated AUs are an error.
    """
    out: dict[AURef, float] = {}
    parts = [p for p in re.split(r"\s*\+\s*", text.strip()) if p]
    if not parts:
        raise ValueError("no AUs given")
    for part in parts:
        ref_text, _, num = part.partition(":")
        ref, letter = parse_au_ref(ref_text)
        if num and letter is not None:
            raise ValueError(f"{part!r}: give a letter or a number, not both")
        value = parse_intensity(num) if num else (letter if letter is not None else 1.0)
        if ref in out:
            raise ValueError(f"{ref} is given twice in {text!r}")
        out[ref] = value
    return out


def looks_like_au_list(text: str) -> bool:
    """True when ``text`` parses as inline AUs (so the CLI can tell them from names and paths)."""
    try:
        parse_au_list(text)
    except ValueError:
        return False
    return True
