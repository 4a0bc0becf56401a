"""The face file being edited: a ruamel round-trip tree, its plain mirror, undo/redo, validation, saving.

Every edit is a :class:`Change` list of ``(path, old, new)`` at key paths of the YAML tree
(``("lattice", "rows", 27, 0)``, ``("muscles", "procerus", "radius")``). Values are written *into*
the existing nodes where they can be (a point's three numbers, a block's two pairs), so the file keeps
its comments, key order and flow style; :meth:`FaceDocument.save` writes it atomically with a
``.bak`` of the file it replaces.

Validation (:meth:`FaceDocument.problems`) runs the same pydantic model and face checks as
``facs-engine validate``, located at the tree's ``path:line:col`` (positions are those of the file as
loaded: edits change values, not the layout).
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq

from facs_engine.atomic import write_atomic
from facs_engine.checks import face_findings
from facs_engine.errors import DataError, FacsError, Problem
from facs_engine.models.face import FaceRig
from facs_engine.yamlio import Document, parse_document, read_document, validate

Path_ = tuple  # a key path into the tree: str keys and int indices

#: Decimals kept for edited coordinates (cm): 10 micrometres.
DECIMALS = 4


def _yaml() -> YAML:
    y = YAML(typ="rt")
    y.preserve_quotes = True
    y.width = 1 << 16  # never re-wrap the long flow rows of a lattice
    # The layout the shipped faces use: "  rows:\n    - [[...]]" and "- {bone: ..., skin: ...}".
    y.indent(mapping=2, sequence=4, offset=2)
    return y


def clean(value: Any) -> Any:
    """Floats rounded to :data:`DECIMALS` (and -0.0 made 0.0), recursively through lists and dicts."""
    import numpy as np

    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return round(float(value), DECIMALS) + 0.0
    if isinstance(value, dict):
        return {k: clean(v) for k, v in value.items()}
    if hasattr(value, "__iter__"):
        return [clean(v) for v in value]
    raise TypeError(f"cannot write {type(value).__name__} into a face file")


@dataclass(frozen=True)
class Splice:
    """A list item inserted at ``index`` of the list at ``path`` (``insert``), or removed from it."""

    path: Path_
    index: int
    value: Any
    insert: bool

    def inverse(self) -> "Splice":
        return Splice(self.path, self.index, self.value, not self.insert)


@dataclass
class Change:
    """One undoable edit: ``label`` and its entries in the order they were made: ``(path, old, new)``
    (``old`` is :data:`MISSING` for a key the edit added) or a :class:`Splice` (rows, columns)."""

    label: str
    entries: list = field(default_factory=list)

    @property
    def paths(self) -> list[Path_]:
        return [e.path + (e.index,) if isinstance(e, Splice) else e[0] for e in self.entries]


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING = _Missing()


def _get(node: Any, path: Path_) -> Any:
    for k in path:
        node = node[k]
    return node


def _assign(node: Any, key: Any, value: Any) -> None:
    """``node[key] = value``, writing into an existing sequence or mapping to keep its style and comments."""
    if value is MISSING:
        del node[key]
        return
    old = node[key] if (isinstance(node, dict) and key in node) or (isinstance(node, list) and key < len(node)) else MISSING
    if isinstance(old, CommentedSeq) and isinstance(value, list) and len(old) == len(value) and not any(
        isinstance(v, (list, dict)) for v in value
    ):
        for i, v in enumerate(value):
            old[i] = v
        return
    if isinstance(old, CommentedMap) and isinstance(value, dict) and set(old) == set(value):
        for k, v in value.items():
            _assign(old, k, v)
        return
    if isinstance(value, list):
        node[key] = _flow_seq(value)  # written inline, like the files' points, pairs and rows
        return
    node[key] = value


class FaceDocument:
    """A face file: ``tree`` (round-trip), ``data`` (plain dicts and lists, kept in step), undo/redo.

    ``path``: the file it was read from (or will be saved to); ``text``: the text it was read from.
    """

    def __init__(self, text: str, path: str | Path, parsed: Document | None = None):
        self.path = Path(path)
        self.text = text
        doc = parsed or parse_document(text, self.path)  # located DataError for bad YAML
        if not isinstance(doc.data, dict) or "face" not in doc.data:
            raise DataError.single(self.path, "not a face file (no 'face:' key)")
        self.data: dict = doc.data
        self.tree: CommentedMap = _yaml().load(text)
        self.undo_stack: list[Change] = []
        self.redo_stack: list[Change] = []
        self._open: Change | None = None
        self.saved_depth = 0  # len(undo_stack) when last saved or loaded
        self._disk_stamp = self.disk_stamp()

    @classmethod
    def open(cls, path: str | Path) -> "FaceDocument":
        """Read ``path``; a DataError (one clear located line) when it cannot be read or parsed."""
        doc = read_document(path)
        return cls(doc.text, doc.path, parsed=doc)

    # -- reading ----------------------------------------------------------------------------------
    def get(self, path: Path_) -> Any:
        """The plain value at ``path``."""
        return _get(self.data, path)

    def has(self, path: Path_) -> bool:
        try:
            _get(self.data, path)
        except (KeyError, IndexError, TypeError):
            return False
        return True

    def face(self) -> FaceRig:
        """The face as a validated model (raises a located DataError when it is not valid)."""
        return validate(self._doc(), FaceRig)  # type: ignore[return-value]

    def problems(self, actuator_kinds: dict | None = None) -> list[Problem]:
        """Every problem ``facs-engine validate`` would report for this face as it is now."""
        doc = self._doc()
        try:
            face = validate(doc, FaceRig)
        except DataError as exc:
            return exc.problems
        return sorted((doc.problem(loc, msg) for loc, msg in face_findings(face, actuator_kinds)), key=lambda p: (p.line, p.col))

    def _doc(self) -> Document:
        return Document(self.path, self.data, self.text, self.tree)

    # -- editing ----------------------------------------------------------------------------------
    def begin(self, label: str) -> None:
        """Start an edit that several :meth:`set` calls join (a drag); :meth:`commit` ends it."""
        self.commit()
        self._open = Change(label)

    def set(self, path: Path_, value: Any, label: str | None = None) -> None:
        """Set the value at ``path`` (floats rounded); outside :meth:`begin` it is one undoable edit."""
        value = clean(value)
        alone = self._open is None
        if alone:
            self._open = Change(label or ".".join(map(str, path)))
        ch = self._open
        old = self.get(path) if self.has(path) else MISSING
        last = ch.entries[-1] if ch.entries else None
        if isinstance(last, tuple) and last[0] == path:
            ch.entries[-1] = (path, last[1], value)  # a drag: the same value again and again
        elif not any(isinstance(e, tuple) and e[0] == path for e in ch.entries) or any(isinstance(e, Splice) for e in ch.entries):
            ch.entries.append((path, old, value))
        else:
            ch.entries = [(e[0], e[1], value) if isinstance(e, tuple) and e[0] == path else e for e in ch.entries]
        self._write(path, value)
        if alone:
            self.commit()

    def splice(self, path: Path_, index: int, value: Any = None, insert: bool = True) -> None:
        """Insert ``value`` at ``index`` of the list at ``path``, or remove its item ``index``
        (``insert=False``), inside the open edit (:meth:`begin`)."""
        if self._open is None:
            raise ValueError("splice: begin() an edit first")
        lst = self.get(path)
        entry = Splice(path, index, clean(value) if insert else _plain_copy(lst[index]), insert)
        self._open.entries.append(entry)
        self._splice(entry)

    def _splice(self, e: Splice) -> None:
        tree, data = _get(self.tree, e.path), _get(self.data, e.path)
        if e.insert:
            tree.insert(e.index, _flow_seq(e.value) if isinstance(e.value, list) else e.value)
            data.insert(e.index, _plain_copy(e.value))
        else:
            del tree[e.index]
            del data[e.index]

    def commit(self) -> Change | None:
        """End the open edit; it joins the undo stack when it changed anything."""
        ch, self._open = self._open, None
        if ch is None:
            return None
        ch.entries = [e for e in ch.entries if isinstance(e, Splice) or e[1] != e[2]]
        if not ch.entries:
            return None
        self.undo_stack.append(ch)
        self.redo_stack.clear()
        if self.saved_depth > len(self.undo_stack) - 1:
            self.saved_depth = -1  # the saved state can no longer be reached by undo
        return ch

    def undo(self) -> Change | None:
        """Undo the last edit; returns it (its paths tell what changed), or None when there is none."""
        self.commit()
        if not self.undo_stack:
            return None
        ch = self.undo_stack.pop()
        for e in reversed(ch.entries):
            self._splice(e.inverse()) if isinstance(e, Splice) else self._write(e[0], e[1])
        self.redo_stack.append(ch)
        return ch

    def redo(self) -> Change | None:
        self.commit()
        if not self.redo_stack:
            return None
        ch = self.redo_stack.pop()
        for e in ch.entries:
            self._splice(e) if isinstance(e, Splice) else self._write(e[0], e[2])
        self.undo_stack.append(ch)
        return ch

    @property
    def modified(self) -> bool:
        return self._open is not None or len(self.undo_stack) != self.saved_depth

    def _write(self, path: Path_, value: Any) -> None:
        *parent, key = path
        _assign(_get(self.tree, tuple(parent)), key, value)
        pdata = _get(self.data, tuple(parent))
        if value is MISSING:
            del pdata[key]
        else:
            pdata[key] = _plain_copy(value)

    # -- saving and the file on disk --------------------------------------------------------------
    def dumps(self) -> str:
        buf = io.StringIO()
        _yaml().dump(self.tree, buf)
        return buf.getvalue()

    def save(self, path: str | Path | None = None) -> Path:
        """Write the face to ``path`` (default: its own file) atomically, keeping the old file as
        ``<name>.bak``; returns the path written. A face with problems is written too (work in progress);
        the editor shows them, and ``validate`` / ``render`` report them located."""
        self.commit()
        target = Path(path) if path is not None else self.path
        text = self.dumps()
        if target.exists():
            write_atomic(target.with_name(target.name + ".bak"), target.read_bytes())
        write_atomic(target, text.encode("utf-8"))
        self.path, self.text = target, text
        self.saved_depth = len(self.undo_stack)
        self._disk_stamp = self.disk_stamp()
        return target

    def disk_stamp(self) -> tuple[int, int] | None:
        """(mtime_ns, size) of the file on disk, or None when it does not exist."""
        try:
            st = os.stat(self.path)
        except OSError:
            return None
        return st.st_mtime_ns, st.st_size

    def changed_on_disk(self) -> bool:
        """Whether the file was changed (by another program) since it was read or saved."""
        return self.disk_stamp() != self._disk_stamp


def _flow_seq(value: list) -> CommentedSeq:
    seq = CommentedSeq([_flow_seq(v) if isinstance(v, list) else v for v in value])
    seq.fa.set_flow_style()
    return seq


def _plain_copy(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain_copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain_copy(v) for v in value]
    return value


def new_face_text(source: Path, name: str) -> str:
    """The text of ``source`` (a face file) with its ``face:`` name changed to ``name``, comments kept."""
    y = _yaml()
    tree = y.load(source.read_text(encoding="utf-8"))
    tree["face"] = name
    buf = io.StringIO()
    y.dump(tree, buf)
    return buf.getvalue()


def check_name(name: str) -> str:
    import re

    if not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
        raise FacsError(f"face name {name!r}: use letters, digits, '_', '.' or '-'")
    return name
