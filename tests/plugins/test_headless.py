"""The headless OpenGL back end: image checks that can fail, goldens per view, OSMesa and EGL.

Images are small (256 x 256 or less) so the suite stays fast on llvmpipe. Goldens are renders of the
tiny fixture face (stable, unlike the shipped face, which is still being tuned); rewrite them with
``python -m facs_engine_plugins.headless --regenerate-goldens`` (or FACS_REGENERATE_GOLDENS=1 pytest
tests/plugins/test_headless.py -k golden) and look at the PNGs before committing them.
"""

from __future__ import annotations

import json

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from facs_engine.api import load_library, render  # noqa: E402
from facs_engine.errors import FacsError  # noqa: E402
from facs_engine.intensity import parse_au_list  # noqa: E402
from facs_engine.plugins import Plugins  # noqa: E402
from facs_engine.rig import load_rig  # noqa: E402
from facs_engine.scheduler import Scheduler  # noqa: E402
from facs_engine_plugins import headless  # noqa: E402
from facs_engine_plugins.gl.camera import CAMERAS  # noqa: E402
from facs_engine_plugins.gl.context import create_context  # noqa: E402
from facs_engine_plugins.gl.scene import SceneRenderer, draw_ranges  # noqa: E402
from facs_engine_plugins.png import encode_png, write_png  # noqa: E402
from PIL import Image  # noqa: E402

pytestmark = pytest.mark.gl

GOLDENS = Path(__file__).parent / "goldens"
REGENERATE = os.environ.get("FACS_REGENERATE_GOLDENS") == "1"
SIZE = 256


def read_png(path) -> np.ndarray:
    """The pixels of a PNG, decoded by Pillow (an independent decoder): (H, W[, C]) uint8."""
    with Image.open(path) as im:
        return np.asarray(im).copy()


def _gl_available(kind: str) -> bool:
    try:
        create_context(kind).release()
        return True
    except FacsError:
        return False


# -- shared renderers -------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def shipped():
    lib = load_library()
    if "smile" not in lib.timelines or "happiness" not in lib.expressions:
        pytest.skip("the shipped library has no smile timeline / happiness expression yet")
    from facs_engine.api import load_rig

    return lib, load_rig(library=lib)  # the installed actuator kinds (the default face uses plugin kinds)


@pytest.fixture(scope="module")
def default_renderer(shipped):
    lib, rig = shipped
    r = SceneRenderer(rig.mesh, width=SIZE, height=SIZE, creases=rig.face.lattice.creases, lighting="default")
    yield r
    r.release()


def _foreground(img: np.ndarray, bg: tuple[float, float, float]) -> np.ndarray:
    ref = np.round(np.asarray(bg) * 255).astype(int)
    return np.abs(img.astype(int) - ref).max(axis=2) > 6


def _asymmetry(img: np.ndarray) -> float:
    """Fraction of pixels that differ clearly (> 32 of 255 in a channel) from their left-right mirror."""
    a = img.astype(np.int32)
    return float((np.abs(a - a[:, ::-1]).max(axis=2) > 32).mean())


# -- the default face -------------------------------------------------------------------------------
def test_neutral_face_fills_a_sensible_part_of_the_frame(default_renderer, shipped):
    _, rig = shipped
    img = default_renderer.image(rig.rest, "front")
    fg = _foreground(img, default_renderer.background)
    frac = fg.mean()
    assert 0.2 < frac < 0.75, frac
    rows, cols = np.flatnonzero(fg.any(axis=1)), np.flatnonzero(fg.any(axis=0))
    # The head is framed with a small margin on the tall side and centred left-right.
    assert rows[0] <= 0.1 * SIZE and rows[-1] >= 0.9 * SIZE
    centre = (cols[0] + cols[-1]) / 2
    assert abs(centre - (SIZE - 1) / 2) <= 2
    # Shaded, not flat: the face has a real range of tones.
    lum = img[fg].mean(axis=1)
    assert lum.max() - lum.min() > 80


def test_front_view_is_symmetric_for_a_bilateral_expression_only(default_renderer, shipped):
    lib, rig = shipped
    neutral = _asymmetry(default_renderer.image(rig.rest, "front"))
    both = _asymmetry(default_renderer.image(rig.pose(lib.expression_aus("happiness")).vertices, "front"))
    one = _asymmetry(default_renderer.image(rig.pose(parse_au_list("L12+L6D")).vertices, "front"))
    # Symmetric lighting, a mirror-symmetric mesh and triangulation: only anti-aliased edges differ.
    assert neutral < 0.001, neutral
    assert both < 0.001, both
    assert one > max(4 * both, 0.0015), (one, both)


def _smile_frames(lib, rig):
    from facs_engine.api import resolve_target

    target = resolve_target("smile", lib)
    frames = list(Scheduler(rig, lib).frames(target.states, target.fps))
    return frames


def test_smile_moves_the_mouth_corners_up(default_renderer, shipped):
    lib, rig = shipped
    frames = _smile_frames(lib, rig)
    first, last = frames[0].vertices, frames[-1].vertices
    cam = default_renderer.camera("front")
    img0 = default_renderer.image(first, "front")
    img1 = default_renderer.image(last, "front")
    for side in ("L", "R"):
        p0 = cam.project(rig.landmark(first, f"mouth_corner.{side}"), SIZE, SIZE)[0]
        p1 = cam.project(rig.landmark(last, f"mouth_corner.{side}"), SIZE, SIZE)[0]
        assert p1[1] < p0[1] - 1.5, (side, p0, p1)  # image y grows downward
        assert abs(p1[0] - p0[0]) < 8
        # The pixels there changed: the dark lip line left its old place near the corner.
        x = int(round((p0[0] + p1[0]) / 2))
        y0, y1 = int(round(p0[1])), int(round(p1[1]))
        lo, hi = min(y0, y1) - 6, max(y0, y1) + 6
        col0 = img0[lo:hi, x - 1 : x + 2].astype(float).mean(axis=(1, 2))
        col1 = img1[lo:hi, x - 1 : x + 2].astype(float).mean(axis=(1, 2))
        assert np.abs(col0 - col1).max() > 8, side
        # The line's darkest row went up (or stayed), never down.
        assert np.argmin(col1) <= np.argmin(col0) + 1, (side, np.argmin(col0), np.argmin(col1))


def test_iris_is_visible_in_the_front_view(default_renderer, shipped):
    _, rig = shipped
    mesh = rig.mesh
    img = default_renderer.image(rig.rest, "front")
    cam = default_renderer.camera("front")
    for name, colour in mesh.iris_colors.items():
        part = mesh.part(name)
        a, b = part.vertices
        verts = rig.rest[a:b]
        front = verts[np.argmax(verts[:, 2])]  # the pupil's pole, on the gaze axis
        x, y = cam.project(front, SIZE, SIZE)[0]
        patch = img[int(y) - 3 : int(y) + 4, int(x) - 3 : int(x) + 4].reshape(-1, 3).astype(int)
        assert patch.sum(axis=1).min() < 150, (name, "no dark pupil")
        want = np.argmax(colour)
        chan = patch[:, want]
        others = np.delete(patch, want, axis=1).max(axis=1)
        assert (chan > others + 8).any(), (name, "no iris-coloured pixel", patch)


# -- goldens (tiny fixture face) ---------------------------------------------------------------------
def _tiny(tmp_path_factory):
    from conftest import TINY_FILES, tiny_face_dict  # tests/conftest.py: the tiny face and its library
    from ruamel.yaml import YAML

    root = tmp_path_factory.mktemp("tinylib")
    (root / "faces").mkdir()
    face = tiny_face_dict()
    face["components"]["eye"]["place"]["translate"] = [3.0, 2.0, 7.8]  # out of the skin, so it shows
    with open(root / "faces" / "tiny.yaml", "w") as fh:
        YAML().dump(face, fh)
    for rel, text in TINY_FILES.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    builtin = Plugins(entry_points=False)
    lib = load_library([root], shipped=False, plugins=builtin)
    rig = load_rig("tiny", lib, plugins=builtin)
    return lib, rig, root


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    return _tiny(tmp_path_factory)


GOLDEN_W, GOLDEN_H = 160, 128


def _golden_render(rig, lib, camera: str, gl: str, **settings) -> np.ndarray:
    verts = rig.pose(lib.expression_aus("grin_open")).vertices
    r = SceneRenderer(rig.mesh, width=GOLDEN_W, height=GOLDEN_H, creases=rig.face.lattice.creases, gl=gl, **settings)
    try:
        return r.image(verts, camera)
    finally:
        r.release()


def _compare(img: np.ndarray, path: Path) -> None:
    if REGENERATE:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_png(path, img, level=9)
        return
    if not path.is_file():
        pytest.fail(f"no golden {path}: run python -m facs_engine_plugins.headless --regenerate-goldens")
    want = read_png(path)
    assert want.shape == img.shape
    diff = np.abs(want.astype(int) - img.astype(int))
    # llvmpipe is deterministic on one machine; allow for other Mesa builds' rounding and MSAA patterns.
    assert diff.mean() < 1.0, (path.name, diff.mean())
    assert (diff.max(axis=2) > 40).mean() < 0.005, (path.name, (diff.max(axis=2) > 40).mean())


@pytest.mark.parametrize("camera", CAMERAS)
def test_golden_image_per_view(tiny, camera):
    lib, rig, _ = tiny
    _compare(_golden_render(rig, lib, camera, "auto"), GOLDENS / f"tiny_{camera}.png")


def test_golden_of_the_msaa_path(tiny):
    """aa=msaa: 4x multisampling in linear light, the default before FXAA (the golden kept from then)."""
    lib, rig, _ = tiny
    _compare(_golden_render(rig, lib, "front", "auto", aa="msaa", samples=4), GOLDENS / "tiny_front_msaa.png")


def _edge_error(img: np.ndarray, ref: np.ndarray) -> tuple[float, float]:
    """Mean absolute error against ``ref`` on its edge pixels (a luma step > 24 of 255), and elsewhere."""
    lum = ref.astype(float).mean(axis=2)
    step = np.zeros_like(lum)
    step[1:-1, 1:-1] = np.maximum(np.abs(lum[2:, 1:-1] - lum[:-2, 1:-1]), np.abs(lum[1:-1, 2:] - lum[1:-1, :-2]))
    edge = step > 24
    err = np.abs(img.astype(float) - ref.astype(float)).mean(axis=2)
    return float(err[edge].mean()), float(err[~edge].mean())


def test_fxaa_brings_edges_toward_a_supersampled_reference(shipped):
    lib, rig = shipped
    verts = rig.pose(lib.expression_aus("happiness")).vertices

    def shot(**settings):
        r = SceneRenderer(rig.mesh, width=320, height=240, creases=rig.face.lattice.creases, **settings)
        try:
            return r.image(verts, "front")
        finally:
            r.release()

    ref = shot(aa="none", supersample=4)  # 16 samples per pixel, box-filtered in linear light
    edge_none, flat_none = _edge_error(shot(aa="none"), ref)
    edge_fxaa, flat_fxaa = _edge_error(shot(aa="fxaa"), ref)
    edge_msaa, _ = _edge_error(shot(aa="msaa", samples=4), ref)
    assert edge_fxaa < 0.9 * edge_none, (edge_fxaa, edge_none)
    assert edge_msaa < edge_fxaa, (edge_msaa, edge_fxaa)
    # Away from edges FXAA leaves the picture alone (no blur of the shading).
    assert flat_fxaa < flat_none + 0.1, (flat_fxaa, flat_none)


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_shader_encoding_matches_the_hardware_srgb_path(shipped, shading):
    """aa=none encodes to sRGB in the shader; aa=msaa with no samples stores linear light in an sRGB
    target: the same geometry and lighting, so the pictures agree but for rounding (and Gouraud's
    colours being interpolated encoded)."""
    lib, rig = shipped
    verts = rig.pose(lib.expression_aus("happiness")).vertices
    shots = []
    for settings in ({"aa": "none"}, {"aa": "msaa", "samples": 0}):
        r = SceneRenderer(rig.mesh, width=160, height=120, creases=rig.face.lattice.creases, shading=shading, **settings)
        try:
            assert r.encoded == (settings["aa"] == "none")
            shots.append(r.image(verts, "front").astype(int))
        finally:
            r.release()
    diff = np.abs(shots[0] - shots[1])
    assert diff.mean() < 0.5, diff.mean()
    # Gouraud: up to ~7 of 255 on the few pixels inside large triangles spanning dark to light (eyes).
    assert np.percentile(diff.max(axis=2), 99.5) <= (2 if shading == "phong" else 8), np.percentile(diff.max(axis=2), 99.5)


@pytest.mark.parametrize("gl", ["osmesa", "egl"])
def test_golden_under_osmesa_and_egl(tiny, gl):
    if not _gl_available(gl):
        pytest.fail(f"no {gl} context: install {'libosmesa6' if gl == 'osmesa' else 'libegl1 libegl-mesa0'} (scripts/bootstrap.sh)")
    lib, rig, _ = tiny
    glc = create_context(gl)
    try:
        assert glc.kind == gl
        assert glc.ctx.version_code >= 330, glc.ctx.version_code  # the core profile the shaders need
        assert glc.renderer != "?"
    finally:
        glc.release()
    img = _golden_render(rig, lib, "front", gl)
    if REGENERATE:
        return
    _compare(img, GOLDENS / "tiny_front.png")


def test_no_gl_at_all_names_the_packages(monkeypatch):
    from facs_engine_plugins.gl import context as gl_context

    def missing(*a, **k):
        raise OSError("cannot open shared object file")

    monkeypatch.setattr(gl_context, "_osmesa", missing)
    monkeypatch.setattr(gl_context, "_egl", missing)
    with pytest.raises(FacsError) as exc:
        gl_context.create_context("auto")
    assert "libosmesa6" in str(exc.value) and "libegl1" in str(exc.value)
    with pytest.raises(FacsError, match="libegl1"):
        gl_context.create_context("egl")


@pytest.mark.parametrize("opts", [
    {"samples": 0, "supersample": 2, "shading": "phong"},
    {"samples": 4, "supersample": 2, "camera": "perspective", "wireframe": True, "background": "#203040"},
    {"shading": "phong"},  # FXAA, encoded in the fragment shader
    {"aa": "none", "camera": "four", "wireframe": True, "background": "#203040"},
    {"aa": "msaa", "samples": 4, "shading": "phong"},
])  # fmt: skip
def test_other_render_paths_produce_a_face(tiny, tmp_path, opts):
    lib, rig, _ = tiny
    render("grin", backend="headless", out=tmp_path, library=lib, face="tiny", progress=False,
           options={"width": 48, "height": 40, **opts})
    img = read_png(tmp_path / "frame_0000.png")
    assert img.shape == (40, 48, 3)
    bg = np.array([int(opts.get("background", "#9ea1a6")[k : k + 2], 16) for k in (1, 3, 5)])
    corner = img[0, 0].astype(int)
    assert np.abs(corner - bg).max() <= 2  # the background colour, sRGB in = sRGB out
    assert (np.abs(img.astype(int) - bg).max(axis=2) > 20).mean() > 0.2  # and a face


def test_auto_tries_egl_first_then_osmesa(monkeypatch):
    from facs_engine_plugins.gl import context as gl_context

    tried = []

    def fake(kind, works):
        def make():
            tried.append(kind)
            if not works:
                raise OSError(f"no {kind}")
            return gl_context.GLContext(ctx=None, kind=kind)

        return make

    monkeypatch.setattr(gl_context, "_egl", fake("egl", True))
    monkeypatch.setattr(gl_context, "_osmesa", fake("osmesa", True))
    assert gl_context.create_context("auto").kind == "egl" and tried == ["egl"]
    tried.clear()
    monkeypatch.setattr(gl_context, "_egl", fake("egl", False))  # e.g. no libEGL: fall back
    assert gl_context.create_context("auto").kind == "osmesa" and tried == ["egl", "osmesa"]
    tried.clear()
    assert gl_context.create_context("osmesa").kind == "osmesa" and tried == ["osmesa"]  # explicit: only it


def test_auto_gives_a_working_context_of_the_first_kind_that_works():
    glc = create_context("auto")
    try:
        assert glc.kind == ("egl" if _gl_available("egl") else "osmesa")
    finally:
        glc.release()


def test_gl_option_unknown_kind_is_a_user_error():
    with pytest.raises(FacsError, match="osmesa"):
        create_context("vulkan")


# -- the back end through the API ----------------------------------------------------------------------
def test_backend_writes_png_frames_and_mp4(tiny, tmp_path):
    lib, rig, root = tiny
    out = tmp_path / "wave"
    res = render("wave", backend="headless", out=out, library=lib, face="tiny", progress=False,
                 options={"width": 64, "height": 48, "mp4": True, "samples": 2, "camera": "four"})
    names = sorted(p.name for p in out.iterdir())
    pngs = [n for n in names if n.endswith(".png")]
    assert len(pngs) == res.frames > 1
    assert pngs[0] == "frame_0000.png" and pngs[-1] == f"frame_{res.frames - 1:04d}.png"
    assert "wave.mp4" in names
    assert not [n for n in names if n.startswith(".")], names
    img = read_png(out / pngs[-1])
    assert img.shape == (48, 64, 3)
    data = (out / "wave.mp4").read_bytes()
    assert data[4:8] == b"ftyp" and len(data) > 500

    # A shorter rerun into the same folder removes the frames it did not write.
    (out / "frame_0099.png").write_bytes(b"stale")
    render("AU1C", backend="headless", out=out, library=lib, face="tiny", progress=False,
           options={"width": 32, "height": 32, "prefix": "frame_"})
    assert sorted(p.name for p in out.glob("frame_*.png")) == ["frame_0000.png"]


def test_backend_options_are_checked(tiny, tmp_path):
    lib, *_ = tiny
    for bad in ({"widht": 10}, {"camera": "back"}, {"shading": "flat"}, {"background": "mauve"}, {"gl": "x"}):
        with pytest.raises(FacsError):
            render("grin", backend="headless", out=tmp_path / "x", library=lib, face="tiny", progress=False, options=bad)
    assert not (tmp_path / "x").exists()


def test_failed_run_leaves_no_mp4(tiny, tmp_path):
    lib, rig, _ = tiny
    scheduler = Scheduler(rig, lib)
    states = [lib.expression_aus("grin")] * 3
    info = scheduler.info("boom", 24.0, 3)
    be = headless.Headless(headless.Headless.parse_options({"width": 32, "height": 32, "mp4": True}), tmp_path / "o")

    def frames():
        for k, f in enumerate(scheduler.frames(states, 24.0)):
            if k == 2:
                raise RuntimeError("boom")
            yield f

    from facs_engine.backend import run_backend

    with pytest.raises(RuntimeError):
        run_backend(be, info, frames())
    names = sorted(p.name for p in (tmp_path / "o").iterdir())
    assert names == ["frame_0000.png", "frame_0001.png", "manifest.json"], names
    m = json.loads((tmp_path / "o" / "manifest.json").read_text())
    assert m["complete"] is False and m["error"] == "boom" and m["mp4"] is None


def test_failed_start_releases_what_it_made(tiny, tmp_path, monkeypatch):
    """A start that fails after the renderer exists (here: the MP4 writer) leaks no GL or threads."""
    import threading

    from facs_engine_plugins.gl.scene import SceneRenderer as Renderer

    lib, rig, _ = tiny
    released = []
    real_release = Renderer.release
    monkeypatch.setattr(Renderer, "release", lambda self: (released.append(self.ctx is not None), real_release(self)))

    def broken_writer(*a, **k):
        raise FacsError("backend headless: mp4: no ffmpeg")

    monkeypatch.setattr(headless, "Mp4Writer", broken_writer)
    info = Scheduler(rig, lib).info("boom", 24.0, 3)
    be = headless.Headless(headless.Headless.parse_options({"width": 32, "height": 32, "mp4": True}), tmp_path / "o")
    with pytest.raises(FacsError, match="no ffmpeg") as exc:
        be.start(info)
    be.finish(exc.value)  # what the runner does when start raises
    assert released == [True]  # the renderer (and its own context) was released once
    assert be.renderer is None and be._pool is None
    assert not [t for t in threading.enumerate() if t.name.startswith("facs-png")]
    be.finish(None)  # a second finish is a no-op
    assert released == [True]


def test_renderer_that_cannot_be_built_releases_its_context(tiny, monkeypatch):
    from facs_engine_plugins.gl import context as gl_context

    _, rig, _ = tiny
    released = []
    real = gl_context.GLContext.release
    monkeypatch.setattr(gl_context.GLContext, "release", lambda self: (released.append(self.kind), real(self)))
    with pytest.raises(FacsError, match="exceeds the GL limit"):
        SceneRenderer(rig.mesh, width=8192, height=16, supersample=4, occlusion=0.0)  # 32768 px wide
    assert len(released) == 1


# -- renderer internals ------------------------------------------------------------------------------
def test_only_changed_vertex_blocks_are_uploaded(tiny):
    lib, rig, _ = tiny
    r = SceneRenderer(rig.mesh, width=32, height=32, occlusion=0.0)
    try:
        v = rig.rest.copy()
        r.set_vertices(v)
        before = r.timings.uploaded_bytes
        r.set_vertices(v)
        assert r.timings.uploaded_bytes == before  # nothing moved, nothing sent
        v[3, 0] += 0.5
        r.set_vertices(v)
        sent = r.timings.uploaded_bytes - before
        assert 0 < sent <= 2 * r.BLOCK * (12 + 16) * 2  # a block or two of positions and normals, not all
    finally:
        r.release()


def test_materials_cover_every_triangle_once(tiny):
    _, rig, _ = tiny
    ranges = draw_ranges(rig.mesh)
    covered = np.zeros(len(rig.mesh.triangles) * 3, dtype=int)
    for rg in ranges:
        covered[rg.first : rg.first + rg.count] += 1
    assert (covered == 1).all()
    assert {rg.material for rg in ranges} >= {"skin", "sclera", "iris", "pupil"}


def test_png_round_trip():
    rng = np.random.default_rng(1)
    for shape in ((5, 7, 3), (4, 3), (3, 9, 4)):
        img = rng.integers(0, 256, size=shape, dtype=np.uint8)
        data = encode_png(img)
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        import tempfile

        with tempfile.NamedTemporaryFile(suffix=".png") as fh:
            fh.write(data)
            fh.flush()
            back = read_png(fh.name)
        assert np.array_equal(back.reshape(img.shape), img)


def test_regenerate_goldens_command_exists():
    out = subprocess.run(
        [os.sys.executable, "-m", "facs_engine_plugins.headless", "--help"], capture_output=True, text=True, check=True
    )
    assert "--regenerate-goldens" in out.stdout


def test_image_ring_reuses_an_image_once_every_user_released_it():
    ring = headless.ImageRing((2, 3, 3), count=1)
    first = ring.acquire(users=2)
    ring.release(first)
    assert ring._free.empty()  # one user still encoding it
    ring.release(first)
    assert ring.acquire(users=1) is first  # the same memory, no new allocation
