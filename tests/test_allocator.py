"""keep_freed_memory: with glibc, a frame loop's big buffers come back from the heap, not as new pages."""

from __future__ import annotations

import platform
import subprocess
import sys

import pytest

from facs_engine.allocator import keep_freed_memory


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="mallopt is glibc's")
def test_big_buffers_are_reused_instead_of_faulted_in_again():
    # In a fresh process: count the page faults of a loop that allocates and frees 8 MB buffers.
    code = """
import resource, sys, numpy as np
from facs_engine.allocator import keep_freed_memory
if sys.argv[1] == "keep":
    assert keep_freed_memory()
np.ones(1 << 20)
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(50):
    a = np.ones(1 << 20)  # 8 MB
    del a
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""
    faults = {mode: int(subprocess.run([sys.executable, "-c", code, mode], capture_output=True, text=True,
                                       check=True).stdout) for mode in ("default", "keep")}
    # By default every buffer is new pages (50 x 8 MB: thousands of faults, fewer with huge pages); kept, a few.
    assert faults["keep"] * 10 < faults["default"], faults

