"""The shipped face's actuator kinds are the core's own: it loads with entry points disabled."""

import importlib.metadata

from facs_engine.intensity import AURef
from facs_engine.library import load_library
from facs_engine.plugins import ENTRY_POINT_GROUP, Plugins
from facs_engine.rig import load_rig


def test_builtin_kinds_register_through_the_actuators_hook():
    kinds = Plugins(entry_points=False).actuator_kinds()
    assert set(kinds) >= {"linear", "eyelid", "sphincter"}
    assert {kinds[k].source for k in ("linear", "eyelid", "sphincter")} == {"built-in (facs_engine.actuators)"}


def test_no_entry_point_provides_the_builtin_kinds():
    names = {ep.name for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)}
    assert not names & {"eyelid", "sphincter"}


def test_the_default_face_loads_and_poses_without_entry_points():
    builtin = Plugins(entry_points=False)
    lib = load_library(plugins=builtin)
    rig = load_rig(None, lib, plugins=builtin)
    kinds = {mu.kind for mu in rig.face.muscles.values()}
    assert {"eyelid", "sphincter"} <= kinds
    closed = rig.pose({AURef(43): 1.0}).vertices  # eyelid kind
    pucker = rig.pose({AURef(18): 1.0}).vertices  # sphincter kind
    assert abs(closed - rig.rest).max() > 0.3 and abs(pucker - rig.rest).max() > 0.1
