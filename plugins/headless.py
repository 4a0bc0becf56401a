"""The ``headless`` back end: Gouraud-shaded PNG frames and/or an H.264 MP4, with no display.

Output folder layout (``--out DIR``)::

    DIR/<prefix>0000.png    frame 0 (zero-padded to at least 4 digits), written atomically
    DIR/<prefix>0001.png    ...
    DIR/<name>.mp4          with ``--set mp4=true``: the whole sequence at the timeline's fps, H.264
                            (yuv420p); written under a temporary name and renamed at a successful finish

The GL context (EGL or OSMesa, ``--set gl=``), buffers, shaders and framebuffers are made once in
``start``; a frame uploads the vertices that moved and the recomputed normals, draws, and reads the
image back. PNG compression runs in a small thread pool and the MP4 encoder (the ffmpeg binary that
the imageio-ffmpeg wheel carries) is fed raw RGB frames from a writer thread, so encoding overlaps
the rendering of the next frames.

Rewrite the test goldens with ``python -m facs_engine_plugins.headless --regenerate-goldens``.
"""

from __future__ import annotations

import queue
import re
import subprocess
import sys
import threading
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field

from facs_engine.backend import Backend
from facs_engine.errors import FacsError
from facs_engine.frame import Frame, SequenceInfo
from facs_engine.hookspecs import hookimpl

from .atomic import is_temp_name, temp_name
from .gl import HEADLESS_PACKAGES, unavailable_reason
from .gl.settings import RenderSettings
from .png import write_png

#: PNG frames compressed at once (bounds memory while the GL thread runs ahead).
_MAX_PENDING = 6


class HeadlessOptions(RenderSettings):
    """The render settings, at least 16 x 16, plus what to write and which headless GL to use."""

    width: int = Field(640, ge=16, le=8192, description="image width, pixels")
    height: int = Field(480, ge=16, le=8192, description="image height, pixels")
    gl: Literal["auto", "egl", "osmesa"] = Field("auto", description="headless GL: EGL, OSMesa, or the first that works (EGL first)")
    png: bool = Field(True, description="write one PNG per frame")
    mp4: bool = Field(False, description="write <name>.mp4 (H.264) at the sequence's fps")
    crf: int = Field(18, ge=0, le=51, description="MP4 quality (x264 CRF; lower is better)")
    compression: int = Field(2, ge=0, le=9, description="PNG zlib level (2: ~4x faster than 6, ~20% larger)")
    prefix: str = Field(
        "frame_", pattern=r"^(?:[A-Za-z0-9_-][A-Za-z0-9_.-]*)?$", description="file name prefix of the PNG frames"
    )


def _safe_name(text: str, fallback: str = "sequence") -> str:
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", text).lstrip(".")
    return name or fallback


class Mp4Writer:
    """Feeds raw RGB frames to ffmpeg (H.264, yuv420p) on a writer thread; renames on success."""

    def __init__(self, path: Path, width: int, height: int, fps: float, crf: int = 18):
        try:
            import imageio_ffmpeg
        except ImportError:
            raise FacsError(
                "--set mp4=true needs the Python package imageio-ffmpeg (it carries ffmpeg): "
                "pip install -e '.[render]'"
            ) from None
        self.path = path
        self.tmp = temp_name(path)
        exe = imageio_ffmpeg.get_ffmpeg_exe()
        cmd = [
            exe, "-hide_banner", "-loglevel", "error", "-y",
            "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{width}x{height}", "-r", f"{fps:g}", "-i", "-",
            "-an", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast",
            "-crf", str(crf), "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", str(self.tmp),
        ]  # fmt: skip
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.queue: queue.Queue = queue.Queue(maxsize=8)
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, name="facs-mp4-writer", daemon=True)
        self.thread.start()

    def _run(self) -> None:
        assert self.proc.stdin is not None
        while True:
            item = self.queue.get()
            if item is None:
                break
            if self.error is not None:
                continue
            try:
                self.proc.stdin.write(item)
            except BaseException as exc:  # ffmpeg died: remember, drain the queue
                self.error = exc

    def write(self, image: np.ndarray) -> None:
        if self.error is not None:
            self._fail("ffmpeg stopped accepting frames")
        self.queue.put(np.ascontiguousarray(image).tobytes())

    def _fail(self, what: str) -> None:
        err = b""
        if self.proc.poll() is not None and self.proc.stderr is not None:
            err = self.proc.stderr.read() or b""
        raise FacsError(f"backend headless: mp4: {what}: {err.decode(errors='replace').strip() or self.error}")

    def close(self, ok: bool) -> None:
        self.queue.put(None)
        self.thread.join()
        assert self.proc.stdin is not None
        try:
            self.proc.stdin.close()
        except OSError:
            pass
        if not ok:
            self.proc.kill()
            self.proc.wait()
            self.tmp.unlink(missing_ok=True)
            return
        rc = self.proc.wait()
        if rc != 0 or self.error is not None:
            err = (self.proc.stderr.read() if self.proc.stderr else b"").decode(errors="replace").strip()
            self.tmp.unlink(missing_ok=True)
            raise FacsError(f"backend headless: ffmpeg failed (exit {rc}): {err or self.error}")
        self.tmp.replace(self.path)


class Headless(Backend):
    """Offscreen Gouraud-shaded render of every frame to PNG files and/or an MP4."""

    name = "headless"
    description = unavailable_reason(HEADLESS_PACKAGES) or (
        "offscreen OpenGL (EGL/OSMesa) render: PNG per frame and/or an H.264 MP4; four views"
    )
    Options = HeadlessOptions

    renderer = None
    _pool: ThreadPoolExecutor | None = None
    _mp4: "Mp4Writer | None" = None
    _started = False

    def start(self, info: SequenceInfo) -> None:
        from .gl.scene import SceneRenderer
        from .gl.skin_maps import SkinMaps

        o = self.options
        if not (o.png or o.mp4):
            raise FacsError("backend headless: nothing to write: set png=true or mp4=true")
        self.out = Path(self.out) if self.out is not None else Path("out") / _safe_name(info.name)
        self._width = max(4, len(str(max(info.frame_count - 1, 0))))
        self._frame_re = re.compile(re.escape(o.prefix) + r"\d{4,}\.png")
        self._pending: list[Future] = []
        self._written: list[str] = []
        # From here on ``finish`` releases whatever was made, also when a later step fails.
        self._started = True
        # GL first: without a context nothing is written, not even the folder.
        maps = SkinMaps.from_rig(info.rig) if o.appearance and info.rig is not None else None
        self.renderer = SceneRenderer(info.mesh, o.render_settings(), creases=info.creases, gl=o.gl, maps=maps)
        self.out.mkdir(parents=True, exist_ok=True)
        if o.png:
            self._pool = ThreadPoolExecutor(max_workers=2, thread_name_prefix="facs-png")
        if o.mp4:
            self._mp4 = Mp4Writer(self.out / f"{_safe_name(info.name)}.mp4", o.width, o.height, info.fps, o.crf)

    def frame_file(self, index: int) -> str:
        return f"{self.options.prefix}{index:0{self._width}d}.png"

    def frame(self, frame: Frame) -> None:
        r = self.renderer
        r.set_vertices(frame.vertices)
        r.set_intensities(frame.intensities)
        r.render()
        image = r.read()
        if self._mp4 is not None:
            self._mp4.write(image)
        if self._pool is not None:
            while len(self._pending) >= _MAX_PENDING:
                self._pending.pop(0).result()
            name = self.frame_file(frame.index)
            self._pending.append(self._pool.submit(write_png, self.out / name, image, self.options.compression))
            self._written.append(name)

    def finish(self, error: BaseException | None) -> None:
        """Wait for the encoders, close the MP4, release GL: whatever ``start`` made, also after a failure."""
        if not self._started:
            return
        self._started = False
        failure: BaseException | None = None
        try:
            for f in self._pending:
                try:
                    f.result()
                except BaseException as exc:  # keep the first failure, still wait for the rest
                    failure = failure or exc
            self._pending = []
        finally:
            pool, self._pool = self._pool, None
            mp4, self._mp4 = self._mp4, None
            renderer, self.renderer = self.renderer, None
            try:
                if pool is not None:
                    pool.shutdown(wait=True)
                if mp4 is not None:
                    mp4.close(ok=error is None and failure is None)
            finally:
                if renderer is not None:
                    renderer.release()
        if failure is not None and error is None:
            raise failure
        if error is None and self.options.png:
            self._remove_stale()

    def _remove_stale(self) -> None:
        """Delete ``<prefix><digits>.png`` files of earlier runs that this run did not write, and stray temp files."""
        keep = set(self._written)
        for path in self.out.iterdir():
            if path.name in keep or not path.is_file():
                continue
            if self._frame_re.fullmatch(path.name) or (is_temp_name(path.name) and self.options.prefix in path.name):
                path.unlink(missing_ok=True)


@hookimpl
def register_backends(register):
    register(Headless)


def main(argv: list[str] | None = None) -> int:
    """``--regenerate-goldens``: rerun the golden-image tests in rewrite mode (a source checkout only)."""
    import argparse
    import os

    p = argparse.ArgumentParser(prog="python -m facs_engine_plugins.headless")
    p.add_argument("--regenerate-goldens", action="store_true", help="rewrite tests/plugins/goldens/*.png")
    args = p.parse_args(argv)
    if not args.regenerate_goldens:
        p.print_help()
        return 2
    test = Path(__file__).resolve().parents[1] / "tests" / "plugins" / "test_headless.py"
    if not test.is_file():
        print(f"no test file {test}: regenerate goldens from a source checkout", file=sys.stderr)
        return 1
    env = dict(os.environ, FACS_REGENERATE_GOLDENS="1")
    return subprocess.call([sys.executable, "-m", "pytest", "-q", str(test), "-k", "golden"], env=env, cwd=test.parents[2])


if __name__ == "__main__":
    sys.exit(main())
