"""The ``headless`` back end: Gouraud-shaded PNG frames and/or an H.264 MP4, with no display.

Output folder layout (``--out DIR``)::

    DIR/<prefix>0000.png    frame 0 (zero-padded to at least 4 digits), written atomically
    DIR/<prefix>0001.png    ...
    DIR/<name>.mp4          with ``--set mp4=true``: the whole sequence at the timeline's fps, H.264
    DIR/manifest.json       ``complete: true`` only once every file of the run is whole (as the obj back
                            end's: a run first marks it incomplete and removes temp files of killed runs)
                            (yuv420p); written under a temporary name and renamed at a successful finish

The GL context (EGL or OSMesa, ``--set gl=``), buffers, shaders and framebuffers are made once in
``start``. Frames are pipelined one deep: ``frame(N)`` computes frame N's normals, then reads back
frame N-1 (whose last GL pass ran on llvmpipe's threads meanwhile, and while the scheduler deformed
frame N), hands it to the encoders, uploads frame N's vertices and submits its draw. PNG compression
runs on a thread per core and the MP4 encoder (the ffmpeg binary that the imageio-ffmpeg wheel
carries) is fed raw RGB frames from a writer thread; images live in a small ring of reused arrays,
so a frame allocates no image memory.

Rewrite the test goldens with ``python -m facs_engine_plugins.headless --regenerate-goldens``.
"""

from __future__ import annotations

import json
import os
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

from facs_engine.atomic import is_temp_name, temp_name, write_atomic
from facs_engine.frame_files import FrameFiles
from .gl import HEADLESS_PACKAGES, unavailable_reason
from .gl.settings import RenderSettings
from .png import write_png

#: Images in flight (being encoded or waiting for an encoder), at least: bounds memory while GL runs
#: ahead. With more PNG encoder threads the ring has two more images than encoders, so that on many
#: cores every encoder has a frame (each PNG is one zlib stream, compressed on one thread).
RING_SIZE = 6


class HeadlessOptions(RenderSettings):
    """The render settings, at least 16 x 16, plus what to write and which headless GL to use."""

    width: int = Field(640, ge=16, le=8192, description="image width, pixels")
    height: int = Field(480, ge=16, le=8192, description="image height, pixels")
    gl: Literal["auto", "egl", "osmesa"] = Field("auto", description="headless GL: EGL, OSMesa, or the first that works (EGL first)")
    png: bool = Field(True, description="write one PNG per frame")
    mp4: bool = Field(False, description="write <name>.mp4 (H.264) at the sequence's fps")
    crf: int = Field(18, ge=0, le=51, description="MP4 quality (x264 CRF; lower is better)")
    compression: int = Field(2, ge=0, le=9, description="PNG zlib level (2: ~4x faster than 6, ~20% larger)")
    threads: int = Field(0, ge=0, le=256, description="PNG encoder threads (0: one per core)")
    prefix: str = Field(
        "frame_", pattern=r"^(?:[A-Za-z0-9_-][A-Za-z0-9_.-]*)?$", description="file name prefix of the PNG frames"
    )


def _safe_name(text: str, fallback: str = "sequence") -> str:
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", text).lstrip(".")
    return name or fallback


class ImageRing:
    """A fixed set of reused (H, W, 3) uint8 images: ``acquire(users)`` blocks until one is free, and
    it is free again once each of its ``users`` has called ``release`` on it."""

    def __init__(self, shape: tuple[int, int, int], count: int = RING_SIZE):
        self._free: queue.Queue = queue.Queue()
        for _ in range(count):
            self._free.put(np.empty(shape, dtype=np.uint8))
        self._users: dict[int, int] = {}
        self._lock = threading.Lock()

    def acquire(self, users: int) -> np.ndarray:
        image = self._free.get()
        with self._lock:
            self._users[id(image)] = users
        return image

    def release(self, image: np.ndarray) -> None:
        with self._lock:
            left = self._users[id(image)] - 1
            if left:
                self._users[id(image)] = left
                return
            del self._users[id(image)]
        self._free.put(image)


def _png_job(ring: ImageRing, path: Path, image: np.ndarray, level: int) -> None:
    try:
        write_png(path, image, level)
    finally:
        ring.release(image)


class Mp4Writer:
    """Feeds raw RGB frames to ffmpeg (H.264, yuv420p) on a writer thread; renames on success."""

    def __init__(self, path: Path, width: int, height: int, fps: float, crf: int = 18, release=None):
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
            # RGB -> Y'CbCr with the BT.709 matrix, and the stream tagged so, so players decode the colours
            # the renderer made (untagged, many assume BT.601 and shift skin tones).
            "-an", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2,scale=out_color_matrix=bt709:out_range=tv",
            "-c:v", "libx264", "-preset", "veryfast", "-crf", str(crf), "-pix_fmt", "yuv420p",
            "-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc", "bt709", "-color_range", "tv",
            "-x264-params", "colorprim=bt709:transfer=bt709:colormatrix=bt709",
            "-movflags", "+faststart", "-f", "mp4", str(self.tmp),
        ]  # fmt: skip
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.queue: queue.Queue = queue.Queue(maxsize=8)
        self._release = release or (lambda image: None)  # called with each image once written
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, name="facs-mp4-writer", daemon=True)
        self.thread.start()

    def _run(self) -> None:
        assert self.proc.stdin is not None
        while True:
            item = self.queue.get()
            if item is None:
                break
            try:
                if self.error is None:
                    self.proc.stdin.write(memoryview(item).cast("B"))
            except BaseException as exc:  # ffmpeg died: remember, drain the queue
                self.error = exc
            finally:
                self._release(item)

    def write(self, image: np.ndarray) -> None:
        """Queue a C-contiguous (H, W, 3) uint8 image (not to be changed until ``release`` gets it)."""
        if self.error is not None:
            self._release(image)
            self._fail("ffmpeg stopped accepting frames")
        self.queue.put(np.ascontiguousarray(image))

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


MANIFEST = "manifest.json"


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
    _ring: ImageRing | None = None
    _in_flight: int | None = None  # the index of the frame submitted to GL and not read back yet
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
        # The truth before anything else: an earlier manifest must not vouch for this run's files,
        # and temp files of killed runs (frames, the MP4, the manifest) go.
        self._info = info
        self._mp4_name = f"{_safe_name(info.name)}.mp4" if o.mp4 else None
        self._write_manifest(complete=False, error="the run has not finished (or was killed)")
        FrameFiles(self.out, o.prefix, "png", info.frame_count).remove_temp(["*.mp4", MANIFEST])
        workers = (o.threads or os.cpu_count() or 1) if o.png else 0
        self._ring = ImageRing((o.height, o.width, 3), max(RING_SIZE, workers + 2))
        self._in_flight = None
        if o.png:
            self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="facs-png")
        if o.mp4:
            self._mp4 = Mp4Writer(self.out / f"{_safe_name(info.name)}.mp4", o.width, o.height, info.fps, o.crf,
                                  release=self._ring.release)

    def frame_file(self, index: int) -> str:
        return f"{self.options.prefix}{index:0{self._width}d}.png"

    def frame(self, frame: Frame) -> None:
        r = self.renderer
        normals = r.vertex_normals(frame.vertices)  # while GL finishes frame N-1
        self._collect()
        r.set_vertices(frame.vertices, normals)
        r.set_intensities(frame.intensities)
        r.submit()
        self._in_flight = frame.index

    def _collect(self) -> None:
        """Read back the frame in flight (waiting for GL) and hand it to the encoders."""
        if self._in_flight is None:
            return
        index, self._in_flight = self._in_flight, None
        users = (self._mp4 is not None) + (self._pool is not None)
        image = self.renderer.read_pixels(self._ring.acquire(users))
        if self._mp4 is not None:
            self._mp4.write(image)
        if self._pool is not None:
            done = [f for f in self._pending if f.done()]
            for f in done:  # surface an encoder failure early; keep the list short
                self._pending.remove(f)
                f.result()
            name = self.frame_file(index)
            self._pending.append(self._pool.submit(_png_job, self._ring, self.out / name, image, self.options.compression))
            self._written.append(name)

    def finish(self, error: BaseException | None) -> None:
        """Wait for the encoders, close the MP4, release GL: whatever ``start`` made, also after a failure."""
        if not self._started:
            return
        self._started = False
        failure: BaseException | None = None
        try:
            if self.renderer is not None:
                try:
                    self._collect()  # the last frame submitted: complete, also when a later one failed
                except BaseException as exc:
                    failure = exc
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
            self._write_manifest(complete=False, error=str(failure) or type(failure).__name__)
            raise failure
        if error is not None:
            self._write_manifest(complete=False, error=str(error) or type(error).__name__)
            return
        self._remove_stale()  # frames of earlier runs go, also when this run wrote only an MP4
        self._write_manifest(complete=True, error=None)

    def _write_manifest(self, complete: bool, error: str | None) -> None:
        info, o = getattr(self, "_info", None), self.options
        if info is None:  # start failed before it touched the folder: nothing to vouch for
            return
        manifest = {
            "format": "facs-engine headless", "version": 1, "name": info.name, "face": info.face,
            "fps": float(info.fps), "width": o.width, "height": o.height, "frame_count": len(self._written),
            "frames": list(self._written), "mp4": self._mp4_name if complete else None,
            "options": o.model_dump(mode="json"), "complete": complete,
        }  # fmt: skip
        if error is not None:
            manifest["error"] = error
        write_atomic(self.out / MANIFEST, json.dumps(manifest, indent=1, allow_nan=False).encode() + b"\n")

    def _remove_stale(self) -> None:
        """Delete ``<prefix><digits>.png`` files of earlier runs that this run did not write, and stray temp files."""
        keep = set(self._written)
        for path in self.out.iterdir():
            if path.name in keep or not path.is_file():
                continue
            if self._frame_re.fullmatch(path.name) or (is_temp_name(path.name) and self.options.prefix in path.name):
                path.unlink(missing_ok=True)


def main(argv: list[str] | None = None) -> int:
    """``--regenerate-goldens``: rerun the golden-image tests in rewrite mode (a source checkout only)."""
    import argparse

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
