"""Validation figures of issue 10: refusing a 50 MB hostile file (time and peak memory, against the
goals 2 s and 300 MB) and validating the shipped library (goal 1 s), each in a fresh process.

    .venv/bin/python benchmarks/validate.py
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

CHILD = textwrap.dedent(
    """
    import resource, sys, time
    t0 = time.perf_counter()
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    {body}
    dt = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB on Linux
    print(f"{{dt:.3f}} {{peak / 1024:.0f}} {{(peak - base) / 1024:.0f}}")
    """
)

HOSTILE = """
from facs_engine.errors import DataError
from facs_engine.yamlio import read_document
try:
    read_document(sys.argv[1])
except DataError as exc:
    print(str(exc)[:160], file=sys.stderr)
"""

SHIPPED = """
from facs_engine.library import Library
from facs_engine.plugins import default_plugins
kinds = default_plugins().actuator_kinds()
lib = Library.load(actuator_kinds=kinds)
assert not lib.compile_problems(kinds)
"""


def run(body: str, *args: str) -> tuple[float, float, float, str]:
    r = subprocess.run([sys.executable, "-c", CHILD.format(body=textwrap.indent(body, "")), *args],
                       capture_output=True, text=True, check=True)
    dt, peak, grown = r.stdout.split()
    return float(dt), float(peak), float(grown), r.stderr.strip()


def main() -> None:
    print(f"load: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        big = Path(tmp) / "hostile.yaml"
        with open(big, "w") as f:  # 50 MB of nested flow lists: the kind of file that took 7 min and 4 GB
            line = "- " + "[" * 20 + "1" + "]" * 20 + "\n"
            f.write("schema_version: 1\nexpression: x\naus:\n")
            f.write(line * (50 * 2**20 // len(line)))
        best = min((run(HOSTILE, str(big)) for _ in range(3)), key=lambda r: r[0])
        print(f"refuse a {big.stat().st_size / 2**20:.0f} MiB hostile file: {best[0]:.3f} s (goal 2 s, {best[0] / 2:.2f}x), "
              f"peak RSS {best[1]:.0f} MiB (goal 300 MiB, {best[1] / 300:.2f}x): {best[3]}")
    best = min((run(SHIPPED) for _ in range(3)), key=lambda r: r[0])
    print(f"validate the shipped library (load, cross-check, compile every face): {best[0]:.3f} s in process "
          f"(goal 1 s, {best[0]:.2f}x), peak RSS {best[1]:.0f} MiB")


if __name__ == "__main__":
    main()
