"""Moved to :mod:`facs_engine.formats.png`; kept so old imports still work."""

from facs_engine.formats.png import encode_png, read_png, write_png

__all__ = ["encode_png", "read_png", "write_png"]
