"""The shipped default face and FACS library: each AU moves its landmarks the way FACS describes.

Magnitudes are in cm on a head about 23 cm tall; each check states its direction and a minimum.
"""

import numpy as np
import pytest

from facs_engine.api import load_library
from facs_engine.rig import load_rig


@pytest.fixture(scope="module")
def lib():
    return load_library()


@pytest.fixture(scope="module")
def rig(lib):
    return load_rig(None, lib)


def motion(rig, aus, name):
    pose = rig.pose(aus)
    return rig.landmark(pose.vertices, name) - rig.landmark(rig.rest, name)


def test_face_is_big_enough(lib):
    n, m = lib.face().lattice.shape
    assert n >= 40 and m >= 30


def test_au1_raises_inner_brow_more_than_outer(rig):
    inner, outer = motion(rig, "AU1", "inner_brow.L"), motion(rig, "AU1", "outer_brow.L")
    assert inner[1] > 0.3 and inner[1] > outer[1] + 0.2


def test_au2_raises_outer_brow_more_than_inner(rig):
    inner, outer = motion(rig, "AU2", "inner_brow.L"), motion(rig, "AU2", "outer_brow.L")
    assert outer[1] > 0.3 and outer[1] > inner[1] + 0.2


def test_au4_lowers_and_draws_brows_together(rig):
    d = motion(rig, "AU4", "inner_brow.L")
    assert d[1] < -0.2 and d[0] < -0.15  # down, and toward the midline (x > 0 on the left)


def test_au6_raises_cheek(rig):
    assert motion(rig, "AU6", "cheek.L")[1] > 0.2


def test_au10_raises_upper_lip_centre_more_than_corners(rig):
    centre, corner = motion(rig, "AU10", "upper_lip_centre"), motion(rig, "AU10", "mouth_corner.L")
    assert centre[1] > 0.3 and centre[1] > corner[1] + 0.2


def test_au12_moves_mouth_corner_up_and_out(rig):
    d = motion(rig, "AU12", "mouth_corner.L")
    assert d[1] > 0.3 and d[0] > 0.15


def test_au15_moves_mouth_corner_down(rig):
    assert motion(rig, "AU15", "mouth_corner.L")[1] < -0.3


def test_au26_and_au27_lower_the_chin_by_increasing_amounts(rig):
    d26, d27 = motion(rig, "AU26", "chin")[1], motion(rig, "AU27", "chin")[1]
    assert d26 < -0.8 and d27 < d26 - 0.5
    teeth = rig.mesh.part("lower_teeth")
    pose = rig.pose("AU26")
    s, e = teeth.vertices
    assert (pose.vertices[s:e, 1] - rig.rest[s:e, 1]).mean() < -0.3  # the lower teeth follow


@pytest.mark.parametrize("aus", ["AU1", "AU2", "AU4", "AU6", "AU10", "AU12", "AU15", "AU26", "AU27", "AU6+AU12", "AU1+AU2+AU4"])
def test_bilateral_aus_keep_the_face_symmetric(rig, aus):
    v = rig.pose(aus).vertices[: rig.mesh.n_skin].astype(np.float64)
    assert np.abs(v[rig.mesh.skin.mirror] * [-1, 1, 1] - v).max() < 1e-5


@pytest.mark.parametrize("aus", ["L12", "R2", "L4"])
def test_unilateral_aus_move_one_side(rig, aus):
    v = rig.pose(aus).vertices[: rig.mesh.n_skin]
    moved = np.linalg.norm(v - rig.rest[: rig.mesh.n_skin], axis=1) > 1e-6
    other = -1 if aus[0] == "L" else 1
    side = rig.mesh.skin.side
    assert moved[side == -other].any() and not moved[side == other].any()


@pytest.mark.parametrize("aus", ["AU1", "AU2", "AU4", "AU6", "AU10", "AU12", "AU15", "AU26", "AU27", "AU6+AU12+AU26"])
def test_no_skin_triangle_flips(rig, aus):
    tri = rig.mesh.skin.triangles
    def normals(v):
        p = v[tri].astype(np.float64)
        return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    n0, n1 = normals(rig.rest), normals(rig.pose(aus).vertices)
    cos = np.einsum("ij,ij->i", n0, n1) / (np.linalg.norm(n0, axis=1) * np.linalg.norm(n1, axis=1) + 1e-30)
    assert cos.min() > 0.0


def test_smile_timeline_is_the_papers_fig5(lib):
    tl = lib.timelines["smile"].model
    assert tl.fps == 24
    from facs_engine.scheduler import plan

    frames = plan(tl, lib)
    assert len(frames) == 1 + 24  # the neutral start at t = 0, then 24 frames to the smile
    assert frames[-1] == lib.expression_aus("happiness")


@pytest.mark.slow
def test_the_design_check_script_passes():
    """au_library/faces/check_default.py (the engine's own poses: flips, crossings, eyes, teeth, landmarks)."""
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "au_library" / "faces" / "check_default.py"
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
    assert "ALL OK" in run.stdout


def test_default_yaml_is_what_the_design_script_writes():
    """default.yaml is generated: it must be the design script's current output (rerun the script)."""
    import importlib.util
    from pathlib import Path

    here = Path(__file__).resolve().parents[1] / "au_library" / "faces"
    spec = importlib.util.spec_from_file_location("design_default", here / "design_default.py")
    design = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(design)
    assert design.face_yaml() == (here / "default.yaml").read_text(encoding="utf-8"), \
        "au_library/faces/default.yaml is stale: run python au_library/faces/design_default.py"
