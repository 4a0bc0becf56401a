"""``KEY=VALUE`` command-line settings (``--set``, ``--capture``) as a dict of typed values."""

from __future__ import annotations

import re
from typing import Sequence

from .errors import FacsError

_INT = re.compile(r"^[+-]?\d+$")
_FLOAT = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")
_BOOLS = {"true": True, "false": False, "yes": True, "no": False, "on": True, "off": False}


def parse_value(text: str) -> object:
    """An int, a float, a boolean (true/false/yes/no/on/off) or, for anything else, the text itself.

    Deliberately not YAML: ``#ffffff`` is a colour, not a comment, and ``[1`` is text, not an error.
    """
    t = text.strip()
    if _INT.match(t):
        return int(t)
    if _FLOAT.match(t):
        return float(t)
    return _BOOLS.get(t.lower(), text)


def parse_settings(pairs: Sequence[str], flag: str = "--set") -> dict[str, object]:
    """``["width=800", "background=#ffffff"]`` -> ``{"width": 800, "background": "#ffffff"}``.

    Raises FacsError for a pair without ``=`` or a key given twice.
    """
    out: dict[str, object] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        key = key.strip()
        if not sep or not key:
            raise FacsError(f"{flag} {pair!r}: write KEY=VALUE")
        if key in out:
            raise FacsError(f"{flag} {key}: given twice")
        out[key] = parse_value(value)
    return out
