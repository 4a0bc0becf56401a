"""Child process of test_obj_kill.py: render synthetic frames with the obj back end into a folder.

    python obj_kill_child.py OUT NAME FRAMES SEED

Prints ``ready`` once imports and the mesh are done (the parent's kill clock starts there).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from facs_engine.backend import run_backend
from facs_engine.face_mesh import build_face_mesh
from facs_engine.frame import Frame, SequenceInfo
from facs_engine.models.face import FaceRig
from facs_engine_plugins.obj_sequence import ObjSequence

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from conftest import tiny_face_dict  # noqa: E402

ROWS, COLS = 40, 30


def main(out: str, name: str, count: int, seed: int) -> None:
    mesh = build_face_mesh(FaceRig.model_validate(tiny_face_dict(ROWS, COLS)))
    rng = np.random.default_rng(seed)
    info = SequenceInfo(name, 24.0, count, mesh, "tiny", ())
    backend = ObjSequence(ObjSequence.parse_options({"cache": "pc2", "threads": 1}), Path(out))
    print("ready", flush=True)

    def frames():
        for i in range(count):
            v = (mesh.rest + rng.normal(scale=0.05, size=mesh.rest.shape)).astype(np.float32)
            yield Frame(i, i / 24.0, v, {"AU12": i / count}, np.zeros(0, np.float32))

    run_backend(backend, info, frames())
    print("done", flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
