"""'Did you mean' suggestions for unknown names."""

from __future__ import annotations

import difflib
import re
from typing import Iterable


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` for the closest known name, or a short list of known names, or ''."""
    known = sorted(set(known), key=_natural)
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
    if close:
        return f" (did you mean {close[0]!r}?)"
    if known and len(known) <= 12:
        return f" (known: {', '.join(known)})"
    return ""


def _natural(name: str) -> list:
    """Sort key putting AU2 before AU10."""
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]
