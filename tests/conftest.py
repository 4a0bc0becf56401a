"""Fixtures: tiny lattices and faces that make tests fast and hand-checkable."""

from __future__ import annotations

import math
import shutil
import subprocess
import time
from pathlib import Path

import pytest

from facs_engine.models.face import FaceRig


def ellipsoid_rows(n: int = 8, m: int = 7, rx: float = 8.0, ry: float = 11.0, rz: float = 9.0) -> list:
    """An n x m designed half of an ellipsoid head: rows from the crown down, col 0 front, col m-1 back."""
    rows = []
    for i in range(n):
        theta = math.pi * (i + 1) / (n + 1)
        row = []
        for j in range(m):
            phi = math.pi * j / (m - 1)
            x = 0.0 if j in (0, m - 1) else rx * math.sin(theta) * math.sin(phi)
            row.append([x, ry * math.cos(theta), rz * math.sin(theta) * math.cos(phi)])
        rows.append(row)
    return rows


def tiny_face_dict(n: int = 8, m: int = 7) -> dict:
    """A valid face-file dict: ellipsoid lattice, one bilateral and one midline muscle, a jaw, an eye."""
    rows = ellipsoid_rows(n, m)
    p = rows[n // 2][1]
    return {
        "schema_version": 1,
        "face": "tiny",
        "lattice": {"crown": [0.0, 11.0, 0.0], "rows": rows, "creases": [2]},
        "landmarks": {"cheek": {"row": n // 2, "col": 1}, "chin": {"row": n - 2, "col": 0}},
        "components": {
            "eye": {
                "kind": "eye",
                "radius": 1.0,
                "iris_radius": 0.5,
                "pupil_radius": 0.2,
                "place": {"translate": [3.0, 2.0, 4.0]},
            }
        },
        "jaw": {"pivot": [0.0, -1.0, -2.0], "block": {"rows": [n - 3, n - 1], "cols": [0, 3]}, "falloff_rows": 1},
        "muscles": {
            "cheek_puller": {
                "fibres": [{"bone": [p[0] + 2.0, p[1] + 2.0, p[2] - 3.0], "skin": list(p)}],
                "max_stretch": 0.5,
                "radius": 4.0,
                "block": {"rows": [1, n - 2], "cols": [0, m // 2]},
            },
            "brow_midline": {
                "side": "midline",
                "fibres": [{"bone": [0.0, 9.0, 3.0], "skin": list(rows[1][0])}],
                "radius": 3.0,
                "block": {"rows": [0, 3], "cols": [0, 2]},
            },
        },
    }


@pytest.fixture
def tiny_face() -> FaceRig:
    return FaceRig.model_validate(tiny_face_dict())


TINY_FILES = {
    "aus/AU01.yaml": "schema_version: 1\nau: 1\nname: Cheek Test\nmuscles:\n  cheek_puller: -0.6\n",
    "aus/AU02.yaml": "schema_version: 1\nau: 2\nname: Stretch Test\nmuscles:\n  cheek_puller: 0.5\n",
    "aus/AU04.yaml": "schema_version: 1\nau: 4\nname: Brow Test\nmuscles:\n  brow_midline: -0.8\n",
    "aus/AU26.yaml": "schema_version: 1\nau: 26\nname: Jaw Drop\nrotations:\n  jaw: 12\n",
    "expressions/grin.yaml": "schema_version: 1\nexpression: grin\naus:\n  AU1: C\n  AU4: 0.5\n",
    "expressions/grin_open.yaml": "schema_version: 1\nexpression: grin_open\nbased_on: [grin]\naus:\n  AU26: E\n  AU4: 0.2\n",
    "timelines/wave.yaml": (
        "schema_version: 1\ntimeline: wave\nfps: 24\nsegments:\n"
        "  - {to: grin, over: 0.5}\n  - {hold: 0.25}\n  - {to: {AU1: 0}, over: 0.25, ease: ease_in_out}\n"
    ),
}


@pytest.fixture
def tiny_library_dir(tmp_path):
    """A library folder with the tiny face, four AUs, two expressions and a timeline."""
    from ruamel.yaml import YAML

    root = tmp_path / "lib"
    (root / "faces").mkdir(parents=True)
    yaml = YAML()
    with open(root / "faces" / "tiny.yaml", "w") as fh:
        yaml.dump(tiny_face_dict(), fh)
    for rel, text in TINY_FILES.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return root


@pytest.fixture
def tiny_library(tiny_library_dir):
    from facs_engine.library import Library
    from facs_engine.plugins import Plugins

    return Library.load([tiny_library_dir], shipped=False, actuator_kinds=Plugins(entry_points=False).actuator_kinds())


# -- GL tests skip, with the reason, when the render extra (moderngl, glfw) is not installed -------------
def _missing_render_packages() -> list[str]:
    import importlib.util

    return [n for n in ("moderngl", "glfw") if importlib.util.find_spec(n) is None]


def pytest_collection_modifyitems(config, items):
    missing = _missing_render_packages()
    if not missing:
        return
    skip = pytest.mark.skip(
        reason=f"the render extra is not installed ({', '.join(missing)} missing): pip install -e '.[test,render]'"
    )
    for item in items:
        if item.get_closest_marker("gl") is not None:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def lib():
    """The shipped FACS library (loaded once per test session)."""
    from facs_engine.api import load_library

    return load_library()


@pytest.fixture(scope="session")
def rig(lib):
    """The default face compiled against the shipped AUs (once per test session)."""
    from facs_engine.api import load_rig

    return load_rig(library=lib)


@pytest.fixture(scope="module")
def xvfb():
    """The name (":N") of a fresh Xvfb display, stopped after the module's tests."""
    exe = shutil.which("Xvfb")
    if exe is None:
        pytest.fail("Xvfb is not installed (apt-get install xvfb; scripts/bootstrap.sh does it as root)")
    for n in range(91, 160):
        if Path(f"/tmp/.X{n}-lock").exists() or Path(f"/tmp/.X11-unix/X{n}").exists():
            continue
        proc = subprocess.Popen([exe, f":{n}", "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and proc.poll() is None and not Path(f"/tmp/.X11-unix/X{n}").exists():
            time.sleep(0.05)
        if proc.poll() is None and Path(f"/tmp/.X11-unix/X{n}").exists():
            yield f":{n}"
            proc.terminate()
            try:
                proc.wait(5)
            except subprocess.TimeoutExpired:
                proc.kill()
            return
        proc.kill()
    pytest.fail("could not start Xvfb on any display :91..:159")
