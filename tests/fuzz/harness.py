"""The loader fuzz harness: mutate a shipped data file, load it beside the shipped library, and check
the user-error boundary — a file is either refused with a located DataError/FacsError, or accepted and
then renders (posed, planned, compiled) without any error. Anything else is a bug.

Short runs are in ``test_fuzz_loaders.py``; a long run (the figures in the closing notes)::

    .venv/bin/python tests/fuzz/harness.py --inputs 1000000 --jobs 2
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import os
import random
import resource
import signal
import sys
import tempfile
import time
import traceback
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from mutators import mutate  # noqa: E402

from facs_engine.errors import DataError, FacsError  # noqa: E402
from facs_engine.library import Library, shipped_library_path  # noqa: E402

TIME_LIMIT_S = 10  # one input, load and render together
MEMORY_LIMIT = 3 * 2**30  # address space of a long-run worker


@dataclasses.dataclass
class Context:
    """What every input reuses: the shipped library, its files' texts, the actuator kinds, a folder."""

    base: Library
    texts: dict[str, str]
    kinds: dict
    folder: Path

    @classmethod
    def make(cls) -> "Context":
        from facs_engine.api import default_plugins

        kinds = default_plugins().actuator_kinds()
        base = Library.load(actuator_kinds=kinds)
        root = shipped_library_path()
        texts = {str(p.relative_to(root)): p.read_text() for p in sorted(root.rglob("*.yaml"))}
        return cls(base, texts, kinds, Path(tempfile.mkdtemp(prefix="facs-fuzz-")))

    def pick(self, rng: random.Random) -> str:
        names = list(self.texts)
        faces = [n for n in names if n.startswith("faces/")]
        # Faces are few but the largest and richest files: give them a tenth of the inputs.
        return rng.choice(faces) if faces and rng.random() < 0.1 else rng.choice(names)


def load_beside(ctx: Context, path: Path) -> Library:
    """The shipped library with ``path`` added as a user's file, checked as ``validate`` checks it."""
    b = ctx.base
    lib = dataclasses.replace(
        b, faces=dict(b.faces), aus=dict(b.aus), expressions=dict(b.expressions), timelines=dict(b.timelines),
        files=list(b.files), broken=set(b.broken), sources=(path,),
    )
    problems = []
    try:
        lib._add(path, 1, problems)
    except DataError as exc:
        problems.extend(exc.problems)
    problems.extend(lib.check(ctx.kinds))
    if not problems:  # what ``validate`` does next: compile every face as render would
        problems.extend(lib.compile_problems(ctx.kinds))
    if problems:
        raise DataError(problems)
    return lib


def render_everything(lib: Library, path: Path, ctx: Context) -> None:
    """Do what ``render`` does with an accepted file: a user error here means validate let it through."""
    from facs_engine.api import load_rig, resolve_target

    entry = next((e for t in (lib.faces, lib.aus, lib.expressions, lib.timelines) for e in t.values() if e.doc.path == path), None)
    if entry is None:
        return  # overridden or duplicate: reported by validate, or identical to a shipped item
    model = entry.model
    face = getattr(model, "face", None) if "face" in type(model).model_fields else None
    rig = load_rig(face, library=lib)
    if "au" in type(model).model_fields:
        rig.pose({_ref(model.au): 1.0})
    elif "expression" in type(model).model_fields:
        rig.pose(lib.expression_aus(model.expression))
    elif "timeline" in type(model).model_fields:
        target = resolve_target(model.timeline, lib)
        for state in (target.states[0], target.states[len(target.states) // 2], target.states[-1]):
            rig.pose(state)
    else:
        rig.pose({})
        for number in lib.aus:
            try:
                rig.check_aus({_ref(number)})
            except FacsError:
                continue  # this face lacks the AU's muscles: render refuses it before writing, by design
            rig.pose({_ref(number): 1.0})


def _ref(number: int):
    from facs_engine.intensity import AURef

    return AURef(number)


def check_one(ctx: Context, seed: int) -> tuple[str, str, str]:
    """(outcome, file, detail) for one seed: outcome "refused", "accepted", "disagree" or "crash"."""
    rng = random.Random(seed)
    name = ctx.pick(rng)
    text = mutate(ctx.texts[name], rng)
    path = ctx.folder / Path(name).name
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning that reaches the user is a bug too
        try:
            lib = load_beside(ctx, path)
        except FacsError as exc:
            first = str(exc).splitlines()[0]
            located = first.startswith(str(path)) or not str(exc).startswith(str(ctx.folder))
            return ("refused" if located else "unlocated", name, first)
        except Exception:
            return ("crash", name, traceback.format_exc(limit=-3))
        try:
            render_everything(lib, path, ctx)
        except FacsError as exc:
            return ("disagree", name, str(exc).splitlines()[0])
        except Exception:
            return ("crash", name, traceback.format_exc(limit=-3))
    return ("accepted", name, "")


# -- the long run ------------------------------------------------------------------------------------
def _worker(args: tuple[int, int, int]) -> tuple[collections.Counter, list, float]:
    start, count, stride = args
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    ctx = Context.make()
    counts: collections.Counter = collections.Counter()
    bad: list = []
    slowest = 0.0

    def alarm(signum, frame):
        raise TimeoutError

    signal.signal(signal.SIGALRM, alarm)
    for k in range(count):
        seed = start + k * stride
        t0 = time.perf_counter()
        signal.alarm(TIME_LIMIT_S)
        try:
            outcome, name, detail = check_one(ctx, seed)
        except TimeoutError:
            outcome, name, detail = "hang", "?", f"over {TIME_LIMIT_S} s"
        except MemoryError:
            outcome, name, detail = "memory", "?", f"over {MEMORY_LIMIT >> 30} GiB"
        finally:
            signal.alarm(0)
        slowest = max(slowest, time.perf_counter() - t0)
        counts[outcome] += 1
        if outcome not in ("refused", "accepted") and len(bad) < 50:
            bad.append((seed, outcome, name, detail))
    return counts, bad, slowest


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--inputs", type=int, default=10_000)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--chunk", type=int, default=2000, help="inputs per task")
    args = ap.parse_args()
    import multiprocessing as mp

    tasks = []
    for first in range(0, args.inputs, args.chunk):
        n = min(args.chunk, args.inputs - first)
        tasks.append((args.seed + first, n, 1))
    t0 = time.perf_counter()
    total: collections.Counter = collections.Counter()
    bad: list = []
    slowest = 0.0
    with mp.get_context("spawn").Pool(args.jobs, maxtasksperchild=1) as pool:
        for counts, b, s in pool.imap_unordered(_worker, tasks):
            total.update(counts)
            bad.extend(b)
            slowest = max(slowest, s)
            done = sum(total.values())
            print(f"{done} inputs, {time.perf_counter() - t0:.0f} s: {dict(total)}", flush=True)
    print(f"inputs {sum(total.values())}  wall {time.perf_counter() - t0:.0f} s  slowest input {slowest:.2f} s")
    for key in ("refused", "accepted", "unlocated", "disagree", "crash", "hang", "memory"):
        print(f"  {key:10s} {total.get(key, 0)}")
    for seed, outcome, name, detail in bad[:20]:
        print(f"--- seed {seed} {outcome} {name}\n{detail}")
    return 0 if not any(total.get(k) for k in ("unlocated", "disagree", "crash", "hang", "memory")) else 1


if __name__ == "__main__":
    sys.exit(main())
