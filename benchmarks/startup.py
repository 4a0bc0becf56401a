"""Start-up time of the command line: ``facs-engine --help`` and ``facs-engine list aus``.

    .venv/bin/python benchmarks/startup.py [--runs 15] [--explain]

Each command runs ``--runs`` times as a fresh process (what a user waits for); the best run is
compared with its goal (issue 8: ``--help`` <= 0.2 s, ``list aus`` <= 0.4 s), with the median and
the best CPU time (user + system; less sensitive to other processes on a shared machine) beside it,
the bare interpreter (``python -c pass``) as the floor no command can beat, and ``--help`` without
importing the entry-point modules (what the core itself costs; the rest is those modules' imports,
light by design: ``facs_engine_plugins.hooks``). ``--explain``
adds the top-level modules each command imports, by their share of the import time
(``python -X importtime``), to show what a command still pays for.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

GOALS = {"--help": 0.2, "list aus": 0.4}
#: ``--help`` as the CLI builds it, with the core's built-in plugins only (entry points found, not imported).
CORE_HELP = (
    "from facs_engine.cli import _parser; from facs_engine.plugins import ENTRY_POINT_GROUP, Plugins, installed_entry_points; "
    "installed_entry_points(ENTRY_POINT_GROUP); _parser(Plugins(entry_points=False)).format_help()"
)


def command() -> list[str]:
    """The installed console script next to this interpreter, else ``python -m facs_engine``."""
    script = Path(sys.executable).with_name("facs-engine")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "facs_engine"]


def timed(argv: list[str], runs: int) -> tuple[list[float], list[float]]:
    """Wall-clock and CPU (user + system) seconds of ``runs`` fresh processes running ``argv``."""
    wall, cpu = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        wall.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return wall, cpu


def import_shares(args: list[str], top: int = 8) -> list[tuple[str, float]]:
    """(top-level package, seconds) of the slowest imports of ``facs-engine args`` (cumulative times)."""
    code = "import sys; from facs_engine.cli import main; sys.exit(main(sys.argv[1:]))"
    r = subprocess.run([sys.executable, "-X", "importtime", "-c", code, *args], capture_output=True, text=True)
    totals: dict[str, float] = {}
    for line in r.stderr.splitlines():
        m = re.match(r"import time:\s+\d+ \|\s+(\d+) \| ( *)(\S+)", line)
        if m and not m.group(2):  # only imports made at the top level of the run, not nested ones
            pkg = m.group(3).split(".")[0]
            totals[pkg] = totals.get(pkg, 0.0) + int(m.group(1)) / 1e6
    return sorted(totals.items(), key=lambda kv: -kv[1])[:top]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=15, help="fresh processes per command (best of them counts)")
    ap.add_argument("--explain", action="store_true", help="also list what each command imports")
    args = ap.parse_args()
    base = command()
    print(f"# {platform.machine()} {os.cpu_count()} cpus, python {platform.python_version()}, "
          f"load {os.getloadavg()[0]:.2f} (1 min), best of {args.runs} runs; {' '.join(base)}")  # fmt: skip
    wall, cpu = timed([sys.executable, "-c", "pass"], args.runs)
    print(f"{'python -c pass':16s} best {min(wall):6.3f} s   cpu {min(cpu):6.3f} s   (the interpreter alone)")
    wall, cpu = timed([sys.executable, "-c", CORE_HELP], args.runs)
    print(f"{'--help, core':16s} best {min(wall):6.3f} s   cpu {min(cpu):6.3f} s   (entry points found, their modules not imported)")
    for what, goal in GOALS.items():
        wall, cpu = timed(base + what.split(), args.runs)
        best = min(wall)
        verdict = "OK" if best <= goal else "SLOW"
        print(f"{what:16s} best {best:6.3f} s   cpu {min(cpu):6.3f} s   median {statistics.median(wall):6.3f} s   "
              f"goal {goal:.1f} s   best/goal {best / goal:5.2f}  {verdict}")  # fmt: skip
        if args.explain:
            shares = ", ".join(f"{pkg} {t * 1e3:.0f} ms" for pkg, t in import_shares(what.split()))
            print(f"{'':16s} imports: {shares}")


if __name__ == "__main__":
    main()
