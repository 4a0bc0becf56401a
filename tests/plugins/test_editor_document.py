"""The editor's document and session (no GL): round trip, undo/redo, saving, validation, the rig kept in step."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from facs_engine.api import default_plugins, load_library
from facs_engine.errors import DataError
from facs_engine.library import shipped_library_path
from facs_engine.rig import Rig
from facs_engine_plugins.editor.document import FaceDocument, new_face_text
from facs_engine_plugins.editor.session import CROWN, EditSession

SHIPPED = shipped_library_path() / "faces" / "default.yaml"

HAND_EDITED = """\
# A hand-written face: its comments, key order and flow style must survive the editor.
face: handmade   # the name
schema_version: 1
lattice:
  rows:
    - [[0.0, 1.0, 2.0], [1.0, 1.0, 1.0], [0.0, 1.0, -1.0]]   # first layer
    - [[0.0, 0.0, 2.5], [1.5, 0.0, 1.0], [0.0, 0.0, -1.5]]
    - [[0.0, -1.0, 2.0], [1.0, -1.0, 1.0], [0.0, -1.0, -1.0]]
  crown: [0.0, 2.0, 0.0]
muscles:
  lift:
    fibres:
      - {bone: [0.5, 1.0, 0.5], skin: [0.8, 0.0, 1.2]}
    radius: 1.5   # a
    block: {rows: [0, 2], cols: [0, 2]}
"""


@pytest.fixture(scope="module")
def lib():
    return load_library()


@pytest.fixture
def default_copy(tmp_path) -> Path:
    p = tmp_path / "mine.yaml"
    p.write_text(new_face_text(SHIPPED, "mine"))
    return p


def test_untouched_document_saves_byte_identical(tmp_path):
    p = tmp_path / "hand.yaml"
    p.write_text(HAND_EDITED)
    doc = FaceDocument.open(p)
    assert doc.dumps() == HAND_EDITED
    doc.set(("lattice", "rows", 1, 1), [1.75, 0.0, 1.0])
    doc.set(("muscles", "lift", "block"), {"rows": [1, 2], "cols": [0, 1]})
    out = doc.dumps()
    expected = HAND_EDITED.replace("[1.5, 0.0, 1.0]", "[1.75, 0.0, 1.0]").replace("{rows: [0, 2], cols: [0, 2]}", "{rows: [1, 2], cols: [0, 1]}")
    assert out == expected  # only the two values changed: comments, key order, block style kept


def test_undo_redo_and_one_edit_per_drag(tmp_path):
    p = tmp_path / "hand.yaml"
    p.write_text(HAND_EDITED)
    doc = FaceDocument.open(p)
    doc.begin("drag")
    for x in (1.6, 1.7, 1.8):
        doc.set(("lattice", "rows", 1, 1, 0), x)
    doc.commit()
    doc.set(("muscles", "lift", "radius"), 2.0)
    assert len(doc.undo_stack) == 2 and doc.modified
    assert doc.undo().label == "muscles.lift.radius"
    assert doc.get(("muscles", "lift", "radius")) == 1.5
    doc.undo()
    assert doc.get(("lattice", "rows", 1, 1)) == [1.5, 0.0, 1.0]
    assert doc.dumps() == HAND_EDITED and not doc.modified
    assert doc.undo() is None
    doc.redo()
    assert doc.get(("lattice", "rows", 1, 1, 0)) == 1.8
    doc.set(("lattice", "crown", 1), 2.5)
    assert doc.redo_stack == []  # a new edit drops the redo history


def test_save_is_atomic_with_a_backup_and_notices_changes_on_disk(tmp_path):
    p = tmp_path / "hand.yaml"
    p.write_text(HAND_EDITED)
    doc = FaceDocument.open(p)
    assert not doc.changed_on_disk()
    doc.set(("muscles", "lift", "radius"), 1.25)
    doc.save()
    assert (tmp_path / "hand.yaml.bak").read_text() == HAND_EDITED
    assert "radius: 1.25  # a" in p.read_text()  # the comment keeps its column
    assert not doc.modified and not doc.changed_on_disk()
    assert sorted(f.name for f in tmp_path.iterdir()) == ["hand.yaml", "hand.yaml.bak"]  # no temp files left
    p.write_text(p.read_text().replace("1.25", "1.3"))
    assert doc.changed_on_disk()


def test_problems_are_located_like_validate(tmp_path):
    p = tmp_path / "hand.yaml"
    p.write_text(HAND_EDITED)
    doc = FaceDocument.open(p)
    assert doc.problems() == []
    doc.set(("lattice", "rows", 1, 0, 0), 0.5)  # a midline point off x = 0
    doc.set(("muscles", "lift", "radius"), -1.0)
    text = [str(x) for x in doc.problems()]
    assert f"{p}:14:13: muscles.lift.radius: Input should be greater than 0" in text, text
    doc.set(("muscles", "lift", "radius"), 1.0)
    (prob,) = doc.problems()
    assert str(prob) == f"{p}:7:9: lattice.rows.1.0.0: column 0 is a midline column: x must be 0, got 0.5"


def test_a_file_that_is_not_a_face_is_a_located_error(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("face: [unclosed\n")
    with pytest.raises(DataError, match=r"bad.yaml:\d+:\d+: invalid YAML"):
        FaceDocument.open(p)
    p.write_text("au: 12\n")
    with pytest.raises(DataError, match="not a face file"):
        FaceDocument.open(p)


def test_session_drag_recompiles_only_the_block_muscles_and_mirrors_live(lib, default_copy):
    kinds = default_plugins().actuator_kinds()
    s = EditSession(FaceDocument.open(default_copy), lib, kinds)
    nose = (27, 0)
    s.select([nose, (35, 7)])
    s.begin_drag()
    s.drag(lambda p: p + np.array([0.4, 0.1, 0.5]))
    s.drag(lambda p: p + np.array([0.3, 0.2, 0.6]))
    s.end_drag()
    assert s.point(nose)[0] == 0.0  # the nose tip stays on the midline
    assert s.doc.get(("lattice", "rows", 27, 0)) == pytest.approx([0.0, s.half[27, 0, 1], s.half[27, 0, 2]])
    topo = s.rig.mesh.skin
    v = topo.index(35, 7)
    np.testing.assert_allclose(s.rig.rest[topo.mirror[v]], s.rig.rest[v] * [-1, 1, 1], atol=1e-6)  # live mirror
    assert 0 < s.timings["recompiled"] < len(s.rig.face.muscles)
    fresh = Rig(s.doc.face(), lib.action_units(), kinds)
    np.testing.assert_allclose(s.rig.operator.matrix.toarray(), fresh.operator.matrix.toarray(), atol=1e-6)
    np.testing.assert_allclose(s.rig.pose("AU12").vertices, fresh.pose("AU12").vertices, atol=1e-5)
    s.undo()
    np.testing.assert_allclose(s.rig.rest, Rig(lib.face(), lib.action_units(), kinds).rest, atol=1e-6)


def test_session_tools_scale_row_block_landmark_crease_component(lib, default_copy):
    kinds = default_plugins().actuator_kinds()
    s = EditSession(FaceDocument.open(default_copy), lib, kinds)
    s.row = 34
    s.step_row(1)
    s.select_row()
    assert s.row == 35 and len(s.selection) == s.shape[1]
    before = s.half[35].copy()
    s.scale((1.2, 1.0, 1.0))  # widen the mouth row about the mirror plane
    np.testing.assert_allclose(s.half[35, :, 0], before[:, 0] * 1.2, atol=1e-4)
    s.set_block("zygomaticus_major", (24, 44), (1, 14))
    assert s.rig.face.muscles["zygomaticus_major"].block.cols == (1, 14)
    s.select([(30, 6)])
    s.snap_landmark("cheek")
    assert s.doc.get(("landmarks", "cheek")) == {"row": 30, "col": 6}
    s.toggle_crease(21)
    assert s.doc.get(("lattice", "creases")) == [15, 21]
    eye0 = s.rig.mesh.part("eye.L").pivot.copy()
    s.set(("components", "eye", "place", "translate"), [3.3, 0.7, 7.0])
    np.testing.assert_allclose(s.rig.mesh.part("eye.L").pivot, [3.3, 0.7, 7.0])
    assert not np.allclose(eye0, [3.3, 0.7, 7.0])
    s.set_preview({"AU12": 1.0})
    assert np.abs(s.vertices() - s.rig.rest).max() > 0.1
    s.save()
    saved = default_copy.read_text()
    assert "place: {translate: [3.3, 0.7, 7.0]}" in saved and "creases: [15, 21]" in saved
    assert "cheek: {row: 30, col: 6}" in saved
    assert "# the upper-lid margin" in saved  # comments kept
    for _ in range(6):
        s.undo()
    assert s.doc.dumps() == new_face_text(SHIPPED, "mine")


def test_crown_and_invalid_edits_keep_the_session_alive(lib, default_copy):
    s = EditSession(FaceDocument.open(default_copy), lib, default_plugins().actuator_kinds())
    s.select([CROWN])
    s.move((1.0, 0.5, 0.0))
    assert s.crown[0] == 0.0 and s.crown[1] == pytest.approx(12.5)
    s.set(("muscles", "procerus", "radius"), -2.0)
    assert s.rig is None and "muscles.procerus.radius" in s.error
    assert any("muscles.procerus.radius" in str(p) for p in s.problems)
    s.undo()
    assert s.rig is not None and s.error is None and s.problems == []


def test_insert_and_delete_rows_and_columns_reindex_and_undo(lib, default_copy):
    s = EditSession(FaceDocument.open(default_copy), lib, default_plugins().actuator_kinds())
    text0 = s.doc.dumps()
    n, m = s.shape
    s.insert_row(26)  # between the nose rows 26 and 27
    assert s.shape == (n + 1, m) and s.rig is not None and s.problems == []
    np.testing.assert_allclose(s.half[27], 0.5 * (s.half[26] + s.half[28]))
    assert s.doc.get(("landmarks", "nose_tip")) == {"row": 28, "col": 0}
    assert s.doc.get(("landmarks", "nasion")) == {"row": 13, "col": 0}
    assert s.doc.get(("muscles", "levator_labii_superioris", "block", "rows")) == [26, 38]  # spans the gap: grows
    assert s.doc.get(("muscles", "zygomaticus_major", "block", "rows")) == [25, 45]
    assert s.doc.get(("muscles", "procerus", "block", "rows")) == [8, 13]  # above: unchanged
    assert s.doc.get(("jaw", "block", "rows")) == [39, 53]
    text = s.doc.dumps()
    assert "# 27 nose_tip" in text and text.count("\n") == text0.count("\n") + 1  # one new line, comments kept
    s.insert_column(3)
    assert s.shape == (n + 1, m + 1) and s.rig is not None and s.problems == []
    assert s.doc.get(("landmarks", "nostril_wing")) == {"row": 29, "col": 5}
    s.delete_column(4)
    s.delete_row(27)
    assert s.shape == (n, m) and s.problems == []
    assert s.doc.get(("landmarks", "nose_tip")) == {"row": 27, "col": 0}
    with pytest.raises(Exception, match="midline|side column"):
        s.delete_column(0)
    for _ in range(4):
        s.undo()
    assert s.doc.dumps() == text0 and s.shape == (n, m)
    s.redo()
    assert s.shape == (n + 1, m)
