"""Moved to :mod:`facs_engine.atomic` (the core's one atomic writer); kept so old imports still work."""

from facs_engine.atomic import atomic_writer, is_temp_name, temp_name, write_atomic

__all__ = ["atomic_writer", "write_atomic", "temp_name", "is_temp_name"]
