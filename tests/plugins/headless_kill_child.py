"""Child process of test_headless_kill.py: render synthetic frames with the headless back end.

    python headless_kill_child.py OUT NAME FRAMES SEED

Prints ``ready`` once imports, the mesh and the GL context are done (the parent's kill clock starts there).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from facs_engine.face_mesh import build_face_mesh
from facs_engine.frame import Frame, SequenceInfo
from facs_engine.models.face import FaceRig
from facs_engine_plugins.headless import Headless

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from conftest import tiny_face_dict  # noqa: E402


def main(out: str, name: str, count: int, seed: int) -> None:
    mesh = build_face_mesh(FaceRig.model_validate(tiny_face_dict(20, 15)))
    rng = np.random.default_rng(seed)
    info = SequenceInfo(name, 24.0, count, mesh, "tiny", ())
    backend = Headless(Headless.parse_options({"width": 160, "height": 120, "mp4": True, "threads": 1}), Path(out))
    backend.start(info)
    print("ready", flush=True)
    error = None
    try:
        for i in range(count):
            v = (mesh.rest + rng.normal(scale=0.05, size=mesh.rest.shape)).astype(np.float32)
            backend.frame(Frame(i, i / 24.0, v, {"AU12": i / count}, np.zeros(0, np.float32)))
    except BaseException as exc:
        error = exc
        raise
    finally:
        backend.finish(error)
    print("done", flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
