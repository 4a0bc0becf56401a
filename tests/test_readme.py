"""The README's examples run verbatim, in order, as a new user runs them in a fresh clone.

Every fenced block labelled ``sh`` (``bash``, ``shell``), ``python`` or ``yaml`` is an example; unlabelled
fences (synopses, the layout) are not run. They all run in README order in one sandbox: a copy of the
repository with this interpreter's virtual environment linked in as ``.venv``, so nothing is written
into the checkout.

- sh: each command (comment lines skipped, ``\\`` continuations joined) runs by itself with bash from
  the copy's root, the venv's ``bin`` first on PATH (as after ``source .venv/bin/activate``); a non-zero
  exit fails. Skipped, with the reason shown by ``pytest -rs``: ``./scripts/test`` (this suite),
  package installs, the viewer without a display, the GL back ends without the render extra.
- python: a block whose first line is ``# PATH -> COMMAND`` is a file: it is written to PATH and COMMAND
  runs as an sh command; any other block runs as a script with the venv's python.
- yaml: each block is written to a scratch file and checked by ``facs-engine validate``.

Checks of what particular examples produce (frame files, printed lines) follow the generic runner.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
LANGUAGES = {"sh": "sh", "bash": "sh", "shell": "sh", "python": "python", "py": "python", "yaml": "yaml", "yml": "yaml"}
TIMEOUT_S = 600
VIEWER_SECONDS = 15  # a viewer still running after this long, with no error, has opened
IN_VENV = sys.prefix != sys.base_prefix


@dataclass(frozen=True)
class Example:
    kind: str  # "sh", "python" or "yaml"
    text: str
    line: int  # 1-based line in README.md where the command (sh) or the block's text starts

    @property
    def id(self) -> str:
        first = self.text.strip().splitlines()[0][:60]
        return f"README.md:{self.line}:{self.kind}:{first}"


def sh_commands(text: str, line: int) -> list[tuple[int, str]]:
    """(line, command) of every command of an sh block: comment lines dropped, continuations joined."""
    out: list[tuple[int, str]] = []
    pending, start = "", 0
    for k, raw in enumerate(text.splitlines()):
        if not pending:
            start = line + k
            if not raw.strip() or raw.lstrip().startswith("#"):
                continue
        if raw.endswith("\\"):
            pending += raw[:-1] + " "
            continue
        out.append((start, pending + raw))
        pending = ""
    if pending:
        out.append((start, pending))
    return out


def examples(readme: str) -> list[Example]:
    """Every example of the README, in order."""
    out: list[Example] = []
    lines = readme.splitlines()
    k = 0
    while k < len(lines):
        m = re.match(r"^```(\S*)\s*$", lines[k])
        if not m:
            k += 1
            continue
        end = next(j for j in range(k + 1, len(lines)) if lines[j].startswith("```"))
        kind = LANGUAGES.get(m.group(1).lower())
        body = "\n".join(lines[k + 1 : end]) + "\n"
        if kind == "sh":
            out += [Example("sh", cmd, n) for n, cmd in sh_commands(body, k + 2)]
        elif kind is not None:
            out.append(Example(kind, body, k + 2))
        k = end + 1
    return out


EXAMPLES = examples(README.read_text())


# -- running -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Outcome:
    skipped: str = ""  # the reason, when not run
    returncode: int = 0
    stdout: str = ""
    stderr: str = ""


def _backend_in(words: list[str]) -> str | None:
    for k, w in enumerate(words):
        if w == "--backend" and k + 1 < len(words):
            return words[k + 1]
        if w.startswith("--backend="):
            return w.partition("=")[2]
    return None


def skip_reason(command: str) -> str:
    """Why this sh command is not run here ("" to run it)."""
    words = shlex.split(command, comments=True)
    if not words:
        return "no command"
    if words[0] == "./scripts/test":
        return "runs this test suite"
    if words[0] in ("pip", "pip3", "sudo", "apt", "apt-get") or words[1:3] == ["-m", "pip"]:
        return "installs packages"
    if not IN_VENV and (words[0].startswith("./scripts/") or ".venv/" in command):
        return "the suite is not running in a virtual environment"
    uses_cli = any(w == "facs-engine" or w.endswith("/facs-engine") for w in words)
    viewer = uses_cli and ("view" in words or "edit" in words or _backend_in(words) == "viewer")
    gl = viewer or (uses_cli and _backend_in(words) == "headless")
    if gl and importlib.util.find_spec("moderngl") is None:
        return "the OpenGL back ends need the render extra (pip install '.[render]')"
    if viewer and not os.environ.get("DISPLAY"):
        return "the viewer opens a window and no display is set (DISPLAY)"
    return ""


class Sandbox:
    """A copy of the repository in which the README's examples run one after another."""

    def __init__(self, root: Path):
        shutil.copytree(
            ROOT,
            root,
            symlinks=True,
            ignore=shutil.ignore_patterns(".git", ".venv", "out", "__pycache__", "*.egg-info", ".pytest_cache"),
        )
        if IN_VENV:
            (root / ".venv").symlink_to(Path(sys.prefix), target_is_directory=True)
        self.root = root
        self.scratch = root / ".readme_examples"
        self.scratch.mkdir()
        self.env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
        self.outcomes: dict[Example, Outcome] = {}

    def run_through(self, example: Example) -> Outcome:
        """Run every example up to and including ``example`` that has not run yet; its outcome."""
        for ex in EXAMPLES[: EXAMPLES.index(example) + 1]:
            if ex not in self.outcomes:
                self.outcomes[ex] = self._run(ex)
        return self.outcomes[example]

    def _run(self, ex: Example) -> Outcome:
        if ex.kind == "sh":
            return self.sh(ex.text)
        path = self.scratch / f"line{ex.line}.{'py' if ex.kind == 'python' else 'yaml'}"
        path.write_text(ex.text)
        if ex.kind == "yaml":
            return self.sh(f"facs-engine validate {shlex.quote(str(path))}")
        m = re.match(r"#\s*(\S+)\s+->\s+(.+)", ex.text.splitlines()[0])
        if m:
            target = self.root / m.group(1)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(ex.text)
            return self.sh(m.group(2))
        return self._process([sys.executable, str(path)])

    def sh(self, command: str) -> Outcome:
        reason = skip_reason(command)
        if reason:
            return Outcome(skipped=reason)
        args = ["bash", "-o", "pipefail", "-c", command]
        words = shlex.split(command, comments=True)
        if "view" in words or "edit" in words or _backend_in(words) == "viewer":
            return self._window(args)
        return self._process(args)

    def _process(self, args: list[str]) -> Outcome:
        r = subprocess.run(args, cwd=self.root, env=self.env, capture_output=True, text=True, timeout=TIMEOUT_S)
        return Outcome("", r.returncode, r.stdout, r.stderr)

    def _window(self, args: list[str]) -> Outcome:
        p = subprocess.Popen(args, cwd=self.root, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            out, err = p.communicate(timeout=VIEWER_SECONDS)
            return Outcome("", p.returncode, out, err)
        except subprocess.TimeoutExpired:
            p.terminate()
            out, err = p.communicate()
            return Outcome("", 0, out, err)


@pytest.fixture(scope="module")
def sandbox(tmp_path_factory) -> Sandbox:
    return Sandbox(tmp_path_factory.mktemp("readme") / "clone")


def find(kind: str, fragment: str) -> Example:
    found = [ex for ex in EXAMPLES if ex.kind == kind and fragment in ex.text]
    assert found, f"the README has no {kind} example with {fragment!r}"
    return found[0]


def ran(sandbox: Sandbox, example: Example) -> Outcome:
    out = sandbox.run_through(example)
    if out.skipped:
        pytest.skip(out.skipped)
    assert out.returncode == 0, f"{example.id}\n--- stdout\n{out.stdout}\n--- stderr\n{out.stderr}"
    return out


# -- every example -----------------------------------------------------------------------------------
def _marks(ex: Example) -> list:
    marks = [pytest.mark.slow]
    if ex.kind == "sh" and _backend_in(shlex.split(ex.text, comments=True)) in ("headless", "viewer"):
        marks.append(pytest.mark.gl)
    return marks


@pytest.mark.parametrize("example", [pytest.param(ex, id=ex.id, marks=_marks(ex)) for ex in EXAMPLES])
def test_readme_example_runs(sandbox, example):
    ran(sandbox, example)


def test_the_readme_has_examples_of_every_kind():
    assert {ex.kind for ex in EXAMPLES} == {"sh", "python", "yaml"}
    assert examples("```sh\n# a comment\nfacs-engine a \\\n  b  # c\n\nls\n```\n```\nnot run\n```\n") == [
        Example("sh", "facs-engine a    b  # c", 3),
        Example("sh", "ls", 6),
    ]


# -- what particular examples produce ------------------------------------------------------------------
@pytest.mark.slow
def test_demo_writes_the_frames_the_readme_names(sandbox):
    ran(sandbox, find("sh", "./scripts/demo"))
    claimed = re.search(r"`frame_0000\.obj … (frame_\d+\.obj)`", README.read_text())
    assert claimed, "the README no longer names the demo's last frame"
    names = sorted(p.name for p in (sandbox.root / "out" / "smile").glob("frame_*.obj"))
    assert names[0] == "frame_0000.obj" and names[-1] == claimed.group(1) and len(names) == 25


@pytest.mark.slow
def test_plugin_example_prints_how_far_the_mouth_corner_moved(sandbox):
    out = ran(sandbox, find("python", "register_backends")).stdout.splitlines()
    rows = [line.split() for line in out if "moved" in line]
    assert [r[0] for r in rows] == ["0", "6", "12", "18", "24"]
    moved = [float(r[-2]) for r in rows]
    assert moved[0] == 0.0 and moved == sorted(moved) and moved[-1] > 0.2  # cm: the smile pulls it up and out
    summary = [line for line in out if "frame(s) of smile" in line]
    assert summary == ["25 frame(s) of smile"]  # no "-> out/smile": the back end writes no files


@pytest.mark.slow
def test_python_api_example_renders_the_example_library(sandbox):
    from facs_engine.api import load_library
    from facs_engine.plan import plan_timeline

    out = ran(sandbox, find("python", "import facs_engine as fe")).stdout
    lib = load_library([ROOT / "examples" / "my_library"])
    n = len(plan_timeline(lib.timelines["greeting"].model, lib))
    assert out.splitlines()[-1] == f"{n} frames -> out/greeting"
    assert f"# {n} frames" in find("python", "import facs_engine as fe").text
    assert len(list((sandbox.root / "out" / "greeting").glob("*.obj"))) == n
