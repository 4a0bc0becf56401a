"""The kill -9 loop both back ends' tests share: start a render, kill it at a random moment, check the folder."""

from __future__ import annotations

import random
import time
from pathlib import Path
from typing import Callable

from facs_engine.atomic import is_temp_name


def kill_trials(out: Path, start: Callable, check: Callable[[Path], dict], span: float, trials: int,
                counts: tuple[int, int], seed: int) -> dict[str, int]:
    """``trials`` renders into ``out`` (``start(out, name, frames, seed)`` returns the process once it is
    ready), each killed after a random share of ``span`` s (one run's writing time); ``check`` asserts
    the folder after each kill and returns its manifest. Returns what happened, counted."""
    rng = random.Random(seed)
    outcomes = {"killed": 0, "finished": 0, "temp files seen": 0, "complete after kill": 0}
    for trial in range(trials):
        proc = start(out, f"run-{trial}", counts[trial % 2], trial + 1)
        time.sleep(rng.uniform(0, span * 1.1))
        proc.kill()
        rc = proc.wait(timeout=60)
        outcomes["finished" if rc == 0 else "killed"] += 1
        outcomes["temp files seen"] += sum(1 for p in out.iterdir() if is_temp_name(p.name))
        m = check(out)
        # complete: this run finished writing (the kill came later), or it was killed before its
        # start touched the folder, which still holds the last complete run (check verified the files).
        outcomes["complete after kill"] += bool(m["complete"] and rc != 0)
    # Most kills must land mid-run, or the test would prove little.
    assert outcomes["killed"] - outcomes["complete after kill"] >= trials // 2, outcomes
    return outcomes
