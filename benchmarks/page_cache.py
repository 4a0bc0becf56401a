"""What writing files costs on this machine as a function of how long memory was free before.

    .venv/bin/python benchmarks/page_cache.py [--gb 4.6] [--settle 0 1.1 3 8] [--rounds 2]

Writes GB of files (240 of them, one ``write`` each, like ``benchmarks/obj_sequence.py``'s floor)
after deleting as many bytes of earlier files and waiting SETTLE seconds, for each SETTLE in turn,
ROUNDS times. On a virtual machine that hands freed memory back to its host (virtio-balloon free page
reporting), page cache that lands on handed-back memory costs more system time to fill: the longer
memory was free, the dearer the write. This is why the OBJ benchmark starts every measured run from
the same state and compares the render with a floor started as late as its first frame.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import tempfile
import time
from pathlib import Path

FILES = 240


def write(folder: Path, view: memoryview) -> tuple[float, float]:
    """(wall s, system CPU s) of writing FILES files of len(view) bytes into a new ``folder``."""
    folder.mkdir()
    t = time.perf_counter()
    sys0 = resource.getrusage(resource.RUSAGE_SELF).ru_stime
    for k in range(FILES):
        fd = os.open(folder / f"f{k:04d}", os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        try:
            done = 0
            while done < len(view):
                done += os.write(fd, view[done:])
        finally:
            os.close(fd)
    return time.perf_counter() - t, resource.getrusage(resource.RUSAGE_SELF).ru_stime - sys0


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gb", type=float, default=4.6)
    ap.add_argument("--settle", type=float, nargs="+", default=[0.0, 1.1, 3.0, 8.0])
    ap.add_argument("--rounds", type=int, default=2)
    args = ap.parse_args(argv)
    size = int(args.gb * 1e9 / FILES)
    view = memoryview(os.urandom(size))
    tmp = Path(tempfile.mkdtemp(prefix="facs-page-cache-"))
    print(f"load before: {'/'.join(f'{x:.2f}' for x in os.getloadavg())}; {FILES} files of {size / 1e6:.1f} MB")
    try:
        previous = tmp / "previous"
        write(previous, view)  # something of the same size to delete before each measured write
        for _ in range(args.rounds):
            for settle in args.settle:
                shutil.rmtree(previous)
                os.sync()
                time.sleep(settle)
                wall, system = write(tmp / "now", view)
                print(f"written {settle:4.1f} s after deleting {args.gb:g} GB: {wall:5.2f} s wall, {system:5.2f} s system "
                      f"({args.gb / wall:.2f} GB/s)", flush=True)
                (tmp / "now").rename(previous)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"load after: {'/'.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
