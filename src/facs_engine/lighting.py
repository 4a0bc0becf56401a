"""Lighting presets as data: ``presets/lighting/<name>.yaml`` beside this module, or a user's file."""

from __future__ import annotations

from pathlib import Path

from .errors import FacsError
from .models.lighting import Lighting
from .suggest import did_you_mean
from .yamlio import read_document, validate

PRESETS = Path(__file__).resolve().parent / "presets" / "lighting"
#: The preset a renderer uses unless told otherwise.
DEFAULT_LIGHTING = "default"


def lighting_presets() -> dict[str, Path]:
    """Shipped preset name -> file."""
    return {p.stem: p for p in sorted(PRESETS.glob("*.yaml"))}


def load_lighting(name_or_path: str | Path = DEFAULT_LIGHTING) -> Lighting:
    """A shipped preset by name (``default``, ``lab``, ``studio``) or a preset file by path.

    Raises FacsError for an unknown name, DataError (``path:line:col: field: message``) for a bad file.
    """
    presets = lighting_presets()
    path = presets.get(str(name_or_path))
    if path is None:
        path = Path(name_or_path)
        if path.suffix not in (".yaml", ".yml") or not path.exists():
            raise FacsError(f"unknown lighting {str(name_or_path)!r}" + did_you_mean(str(name_or_path), presets))
    return validate(read_document(path), Lighting)  # type: ignore[return-value]
