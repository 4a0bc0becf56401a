"""Keep freed memory in the process for a frame loop (glibc's malloc; elsewhere nothing to do).

glibc serves blocks above its mmap threshold (128 KiB, rising to at most 32 MiB as blocks are freed)
with fresh ``mmap`` pages and returns them on ``free``. A frame loop allocates the same multi-MB numpy
buffers every frame, so every frame pays the kernel for zeroed pages again: formatting 30k OBJ lines
took 4.9 ms with that and 3.2 ms without (the byte grid's allocation alone 1.2 ms against 0.09 ms).
:func:`keep_freed_memory` raises the mmap and trim thresholds, so such buffers come from the heap and
go back to it. Process-wide, so the command line calls it for ``render``; a program embedding the
engine decides for itself (or sets ``MALLOC_MMAP_THRESHOLD_`` and ``MALLOC_TRIM_THRESHOLD_``).
"""

from __future__ import annotations

import sys

#: Blocks up to this size come from the heap (bigger ones, rare and long-lived, still use mmap).
MMAP_THRESHOLD = 256 << 20
#: Free memory at the heap's top kept before returning it to the system.
TRIM_THRESHOLD = 512 << 20
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # glibc's <malloc.h>


def keep_freed_memory() -> bool:
    """Raise glibc's mmap and trim thresholds; True if they were set (False off glibc)."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        libc = ctypes.CDLL(None)
        mallopt = libc.mallopt
    except (OSError, AttributeError):  # musl and other C libraries without mallopt
        return False
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    return bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))
