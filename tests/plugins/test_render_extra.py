"""Without the ``render`` extra the GL tests skip with a reason and the back ends say why they can't run.

The extra's absence is simulated in a child process: ``sys.modules[name] = None`` makes both
``import moderngl`` and ``importlib.util.find_spec("moderngl")`` report it missing.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
_BLOCK = "import sys; sys.modules['moderngl'] = None; sys.modules['glfw'] = None; "


def _run(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", _BLOCK + code], capture_output=True, text=True, timeout=300, cwd=HERE.parents[1])


@pytest.mark.slow
def test_gl_tests_skip_cleanly_without_the_render_extra():
    files = [str(HERE / "test_headless.py"), str(HERE / "test_viewer.py")]
    res = _run(f"import pytest; sys.exit(pytest.main(['-q', '-rs', '-p', 'no:cacheprovider', *{files!r}]))")
    out = res.stdout + res.stderr
    assert res.returncode == 0, out[-3000:]
    assert "error" not in out.lower().split("short test summary")[-1], out[-3000:]
    assert " passed" not in out and " skipped" in out, out[-3000:]  # every test there needs GL
    assert "render extra is not installed (moderngl, glfw missing)" in out, out[-3000:]


def test_backends_list_headless_and_viewer_as_unavailable_with_why():
    res = _run("from facs_engine.cli import main; sys.exit(main(['backends']))")
    assert res.returncode == 0, res.stderr
    lines = {line.split()[0]: line for line in res.stdout.splitlines() if line and not line.startswith(" ")}
    assert "unavailable" in lines["headless"] and "moderngl" in lines["headless"], res.stdout
    assert "unavailable" in lines["viewer"] and "glfw" in lines["viewer"], res.stdout
    assert "unavailable" not in lines["obj"]


def test_rendering_without_the_extra_is_one_clear_error(tmp_path):
    res = _run(
        "from facs_engine.cli import main; "
        f"sys.exit(main(['render', 'AU12', '--backend', 'headless', '--out', {str(tmp_path / 'o')!r}]))"
    )
    assert res.returncode != 0
    assert "moderngl" in res.stderr and "render" in res.stderr, res.stderr
    assert "Traceback" not in res.stderr, res.stderr
    assert not (tmp_path / "o").exists()  # nothing half-made on disk
