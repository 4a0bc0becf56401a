"""What the editor edits, without any GL: the document, the compiled rig, the selection, the tools.

:class:`EditSession` turns tool actions into document edits (:mod:`.document`) and keeps the rig in
step with the least work:

* lattice points moved (a drag, numeric entry, undo of one): the rest skin is rewritten and only
  the muscles whose block holds a moved point are recompiled (:meth:`Rig.recompile_muscles`);
* a muscle's fibres, radius, d or block changed: that muscle alone is recompiled;
* anything else (components, landmarks, creases, the jaw): the rig is built again (~50 ms).

Points are design-lattice ``(row, col)`` pairs of the designed half; :data:`CROWN` is the pole.
Midline points (col 0 and m - 1, the crown) are kept on x = 0; a point picked on the mirrored half
moves its designed twin mirrored, so both halves follow live.
"""

from __future__ import annotations

import re
import time
from pathlib import Path
from typing import Callable, Iterable, Sequence

import numpy as np

from facs_engine.errors import DataError, FacsError, Problem
from facs_engine.intensity import AURef
from facs_engine.lattice import mirror_positions

from .document import Change, FaceDocument, new_face_text

#: The crown pole as a selectable point.
CROWN = (-1, 0)
Point = tuple[int, int]


class EditSession:
    """A face file open for editing against ``library``'s AUs and ``actuator_kinds``.

    Attributes
    ----------
    doc : FaceDocument
    rig : Rig or None (None while the face does not compile; ``error`` says why)
    half : (n, m, 3) float64, the designed half's points, cm; ``crown`` : (3,)
    row : the current row (layer); ``selection`` : list of selected points
    muscle, component, landmark : the selected one of each, or None
    preview : {AURef: intensity} posed live on top of the edited rest shape
    version : increases whenever the displayed vertices change
    """

    def __init__(self, doc: FaceDocument, library, actuator_kinds: dict):
        self.doc = doc
        self.library = library
        self.kinds = actuator_kinds
        self.rig = None
        self.error: str | None = None
        self.row = 0
        self.selection: list[Point] = []
        self.muscle: str | None = None
        self.component: str | None = None
        self.landmark: str | None = None
        self.preview: dict[AURef, float] = {}
        self.version = 0
        self.problems: list[Problem] = []
        self.timings: dict[str, float] = {}
        self._drag: tuple[list[Point], np.ndarray] | None = None
        self._vertices: np.ndarray | None = None
        self.rebuild()

    @classmethod
    def open(cls, target: str | None = None, *, library=None, from_face: str | None = None) -> "EditSession":
        """A session on ``target`` (a face file, new or not, or a face name; see :func:`resolve_target`)
        without a window: the editor's tools for scripts."""
        from facs_engine.api import default_plugins, load_library

        library = library or load_library()
        path, text = resolve_target(target, library, from_face)
        doc = FaceDocument(text, path) if text is not None else FaceDocument.open(path)
        if text is not None:
            doc.saved_depth = -1  # not on disk yet
        return cls(doc, library, default_plugins().actuator_kinds())

    # -- geometry ---------------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int]:
        return self.half.shape[0], self.half.shape[1]

    def _read_lattice(self) -> None:
        lat = self.doc.get(("lattice",))
        try:
            self.half = np.asarray(lat["rows"], dtype=np.float64)
            self.crown = np.asarray(lat["crown"], dtype=np.float64)
            if self.half.ndim != 3 or self.half.shape[2] != 3:
                raise ValueError
        except (ValueError, TypeError, KeyError):
            self.half = np.zeros((0, 0, 3))
            self.crown = np.zeros(3)

    def rebuild(self) -> None:
        """Validate the document and compile a new rig (or keep the error that stops it)."""
        from facs_engine.rig import Rig

        t0 = time.perf_counter()
        self._read_lattice()
        self.validate()
        try:
            face = self.doc.face()
            self.rig = Rig(face, self.library.action_units(), self.kinds)
            self.error = None
        except DataError as exc:
            self.rig, self.error = None, str(exc)
        except (FacsError, IndexError, ValueError) as exc:
            self.rig, self.error = None, f"{self.doc.path}: the face does not compile: {exc}"
        self._clip_state()
        self._touch()
        self.timings["rebuild"] = time.perf_counter() - t0

    def _clip_state(self) -> None:
        n, m = self.shape
        self.row = int(np.clip(self.row, 0, max(n - 1, 0)))
        self.selection = [p for p in self.selection if p == CROWN or (0 <= p[0] < n and 0 <= p[1] < m)]
        data = self.doc.data
        if self.muscle not in (data.get("muscles") or {}):
            self.muscle = None
        if self.component not in (data.get("components") or {}):
            self.component = None
        if self.landmark not in (data.get("landmarks") or {}):
            self.landmark = None

    def validate(self) -> list[Problem]:
        """Re-run the checks ``validate`` runs; the located problems are kept in ``problems``."""
        self.problems = self.doc.problems(self.kinds)
        return self.problems

    def _touch(self) -> None:
        self.version += 1
        self._vertices = None

    def skin_rest(self) -> np.ndarray:
        """(V_skin, 3) float64 rest skin from the edited lattice."""
        return mirror_positions(self.half, self.crown)

    def vertices(self) -> np.ndarray | None:
        """(V, 3) float32 vertices to show: the rest shape, posed by ``preview`` when set."""
        if self.rig is None:
            return None
        if self._vertices is None:
            self._vertices = self.rig.pose(self.preview).vertices if self.preview else self.rig.rest
        return self._vertices

    def point(self, p: Point) -> np.ndarray:
        """(3,) position of a design point (or the crown)."""
        return self.crown.copy() if p == CROWN else self.half[p].copy()

    def is_midline(self, p: Point) -> bool:
        return p == CROWN or p[1] in (0, self.shape[1] - 1)

    # -- selection --------------------------------------------------------------------------------
    def select(self, points: Iterable[Point] = (), add: bool = False) -> None:
        pts = [tuple(int(a) for a in p) for p in points]
        if add:
            pts = self.selection + [p for p in pts if p not in self.selection]
        self.selection = pts
        self._clip_state()
        if self.selection and self.selection[-1] != CROWN:
            self.row = self.selection[-1][0]

    def select_row(self, row: int | None = None, add: bool = False) -> None:
        row = self.row if row is None else row
        self.row = row
        self.select([(row, c) for c in range(self.shape[1])], add)

    def select_column(self, col: int, add: bool = False) -> None:
        self.select([(r, col) for r in range(self.shape[0])], add)

    def step_row(self, n: int = 1) -> None:
        """The current row moves by ``n`` layers (clamped); a whole-row selection follows it."""
        whole = self.selection and len(self.selection) == self.shape[1] and {p[0] for p in self.selection} == {self.row}
        self.row = int(np.clip(self.row + n, 0, self.shape[0] - 1))
        if whole:
            self.select_row(self.row)

    # -- moving points ----------------------------------------------------------------------------
    def begin_drag(self, label: str = "move points", points: Sequence[Point] | None = None) -> None:
        """Start moving ``points`` (default: the selection) as one undoable edit."""
        pts = list(points if points is not None else self.selection)
        self.doc.begin(label)
        self._drag = (pts, np.array([self.point(p) for p in pts]).reshape(-1, 3))

    def drag(self, transform: Callable[[np.ndarray], np.ndarray]) -> None:
        """Move the dragged points to ``transform(start positions (N, 3))`` (the live mirror follows)."""
        if self._drag is None:
            raise FacsError("drag: call begin_drag first")
        pts, start = self._drag
        self._place(pts, transform(start.copy()))

    def end_drag(self) -> Change | None:
        self._drag = None
        ch = self.doc.commit()
        self.validate()
        return ch

    def move(self, delta: Sequence[float], points: Sequence[Point] | None = None, label: str = "move points") -> None:
        """Translate ``points`` (default: the selection) by ``delta`` (3,) cm, one undoable edit."""
        d = np.asarray(delta, dtype=np.float64)
        self.begin_drag(label, points)
        self.drag(lambda p: p + d)
        self.end_drag()

    def scale(self, factors: Sequence[float], pivot: Sequence[float] | None = None, points: Sequence[Point] | None = None) -> None:
        """Scale ``points`` by (3,) ``factors`` about ``pivot`` (default :meth:`pivot`)."""
        f = np.asarray(factors, dtype=np.float64)
        pts = list(points if points is not None else self.selection)
        c = np.asarray(pivot if pivot is not None else self.pivot(pts), dtype=np.float64)
        self.begin_drag("scale points", pts)
        self.drag(lambda p: c + (p - c) * f)
        self.end_drag()

    def set_point(self, p: Point, xyz: Sequence[float]) -> None:
        """Numeric entry: put point ``p`` at ``xyz`` (cm)."""
        xyz = np.asarray(xyz, dtype=np.float64)
        self.begin_drag("set point", [p])
        self.drag(lambda _: xyz[None, :])
        self.end_drag()

    def pivot(self, points: Sequence[Point] | None = None) -> np.ndarray:
        """The scale pivot of ``points``: their centroid in y and z, and x = 0 (the mirror plane), so
        the designed half and its mirror widen or narrow together."""
        pts = list(points if points is not None else self.selection)
        if not pts:
            return np.zeros(3)
        c = np.array([self.point(p) for p in pts]).mean(axis=0)
        c[0] = 0.0
        return c

    def _place(self, pts: Sequence[Point], new: np.ndarray) -> None:
        t0 = time.perf_counter()
        new = np.array(new, dtype=np.float64).reshape(-1, 3)
        moved: list[int] = []
        topo = self.rig.mesh.skin if self.rig is not None else None
        for p, xyz in zip(pts, new):
            if self.is_midline(p):
                xyz[0] = 0.0  # midline points are shared by both halves
            if p == CROWN:
                self.crown = xyz
                self.doc.set(("lattice", "crown"), xyz)
                if topo is not None:
                    moved.append(topo.crown)
            else:
                self.half[p] = xyz
                self.doc.set(("lattice", "rows", p[0], p[1]), xyz)
                if topo is not None:
                    v = topo.index(*p)
                    moved += [v, int(topo.mirror[v])]
        t1 = time.perf_counter()
        if self.rig is not None and self.rig.face.lattice.shape == self.shape and not self.rig.face.subdivision:
            self.rig.set_skin_rest(self.skin_rest())
            names = self.rig.muscles_at(moved)
            self.rig.recompile_muscles(names)
            self.timings["recompiled"] = float(len(names))
            self._touch()
        else:
            self.rebuild()  # a refined (subdivided) face: every refined point depends on the design
        self.timings["place_doc"] = t1 - t0
        self.timings["place_rig"] = time.perf_counter() - t1

    # -- other edits --------------------------------------------------------------------------------
    def set(self, path: tuple, value, label: str | None = None) -> None:
        """Set any value of the face file (a muscle's radius, a component's translate, ...) and bring
        the rig up to date."""
        self.doc.set(tuple(path), value, label)
        self.resync([tuple(path)])

    def set_block(self, muscle: str, rows: Sequence[int], cols: Sequence[int]) -> None:
        """Re-pick a muscle's lattice block (inclusive design rows and columns)."""
        r0, r1 = sorted(int(r) for r in rows)
        c0, c1 = sorted(int(c) for c in cols)
        self.set(("muscles", muscle, "block"), {"rows": [r0, r1], "cols": [c0, c1]}, f"block of {muscle}")

    def snap_landmark(self, name: str, point: Point | None = None) -> None:
        """Put landmark ``name`` on a lattice crossing (default: the last selected point)."""
        point = point or (self.selection[-1] if self.selection else None)
        if point is None or point == CROWN:
            raise FacsError("snap landmark: select a lattice point first")
        self.set(("landmarks", name), {"row": int(point[0]), "col": int(point[1])}, f"landmark {name}")

    def toggle_crease(self, row: int | None = None) -> None:
        """Make ``row`` (default: the current row) a crease row, or stop it being one."""
        row = self.row if row is None else row
        creases = list(self.doc.get(("lattice", "creases")) if self.doc.has(("lattice", "creases")) else [])
        creases = sorted(set(creases) ^ {row})
        self.set(("lattice", "creases"), creases, f"crease row {row}")

    # -- rows and columns ---------------------------------------------------------------------------
    def insert_row(self, after: int | None = None) -> None:
        """A new layer between rows ``after`` and ``after + 1`` (default: the current row), midway;
        blocks, landmarks, creases, the jaw and index-valued actuator params re-index (as local
        subdivision does: a block spanning the gap grows by the new row)."""
        i = self.row if after is None else int(after)
        n, _ = self.shape
        if not 0 <= i < n - 1:
            raise FacsError(f"insert row: rows go between 0 and {n - 1}; after row {i} there is none")
        new = 0.5 * (self.half[i] + self.half[i + 1])
        params = np.r_[np.arange(i + 1), i + 0.5, np.arange(i + 1, n)]
        self.doc.begin(f"insert row after {i}")
        self.doc.splice(("lattice", "rows"), i + 1, new)
        self._reindex("rows", lambda v: v + (v > i), lambda a, b: (a + (a > i), b + (b > i)), params)
        self.doc.commit()
        self.row = i + 1
        self.selection = []
        self.rebuild()

    def delete_row(self, row: int | None = None) -> None:
        """Remove layer ``row`` (default: the current one); what pointed at it moves to a neighbour."""
        j = self.row if row is None else int(row)
        n, _ = self.shape
        if n <= 2:
            raise FacsError("delete row: a lattice needs at least 2 rows")
        keep = lambda v: v - (v > j) if v != j else min(j, n - 2)  # noqa: E731
        block = lambda a, b: (a - (a > j), max(a - (a > j), b - (b >= j)))  # noqa: E731
        self.doc.begin(f"delete row {j}")
        self.doc.splice(("lattice", "rows"), j, insert=False)
        self._reindex("rows", keep, block, np.r_[np.arange(j), np.arange(j + 1, n)], drop=j)
        self.doc.commit()
        self.selection = []
        self.rebuild()

    def insert_column(self, after: int) -> None:
        """A new column between columns ``after`` and ``after + 1`` of every row, midway."""
        n, m = self.shape
        j = int(after)
        if not 0 <= j < m - 1:
            raise FacsError(f"insert column: columns go between 0 and {m - 1}; after column {j} there is none")
        new = 0.5 * (self.half[:, j] + self.half[:, j + 1])
        self.doc.begin(f"insert column after {j}")
        for r in range(n):
            self.doc.splice(("lattice", "rows", r), j + 1, new[r])
        self._reindex("cols", lambda v: v + (v > j), lambda a, b: (a + (a > j), b + (b > j)),
                      np.r_[np.arange(j + 1), j + 0.5, np.arange(j + 1, m)])  # fmt: skip
        self.doc.commit()
        self.selection = []
        self.rebuild()

    def delete_column(self, col: int) -> None:
        """Remove column ``col`` of every row (not a midline column)."""
        n, m = self.shape
        c = int(col)
        if not 0 < c < m - 1 or m <= 3:
            raise FacsError(f"delete column: only a side column (1..{m - 2}) can go, and a row keeps at least 3 points")
        keep = lambda v: v - (v > c) if v != c else c  # noqa: E731
        block = lambda a, b: (a - (a > c), max(a - (a > c), b - (b >= c)))  # noqa: E731
        self.doc.begin(f"delete column {c}")
        for r in range(n):
            self.doc.splice(("lattice", "rows", r), c, insert=False)
        self._reindex("cols", keep, block, np.r_[np.arange(c), np.arange(c + 1, m)])
        self.doc.commit()
        self.selection = []
        self.rebuild()

    def _reindex(self, axis: str, index, block, params: np.ndarray, drop: int | None = None) -> None:
        """Re-index what the face indexes by lattice ``axis`` ("rows" or "cols") inside the open edit:
        ``index(v)`` maps one index, ``block(a, b)`` a block range, ``params`` is each new index's
        place in the old lattice (for actuator params, as :func:`facs_engine.subdivision.remap_params`)."""
        from types import SimpleNamespace

        from facs_engine.subdivision import remap_params

        doc, data = self.doc, self.doc.data
        key = "row" if axis == "rows" else "col"
        for name, lm in (data.get("landmarks") or {}).items():
            if isinstance(lm, dict) and isinstance(lm.get(key), int):
                doc.set(("landmarks", name, key), index(lm[key]))
        if axis == "rows" and doc.has(("lattice", "creases")):
            creases = [index(c) for c in data["lattice"]["creases"] if c != drop]
            doc.set(("lattice", "creases"), sorted(set(creases)))

        def remap(path: tuple, b: dict) -> None:
            if isinstance(b, dict) and isinstance(b.get(axis), list) and len(b[axis]) == 2:
                doc.set(path + (axis,), list(block(*b[axis])))

        for name, mu in (data.get("muscles") or {}).items():
            old = {k: list(v) for k, v in (mu.get("block") or {}).items()}
            remap(("muscles", name, "block"), mu.get("block"))
            if mu.get("params") and old:
                ident = np.arange(max(self.shape) + 2, dtype=float)
                rp, cp = (params, ident) if axis == "rows" else (ident, params)
                ob = SimpleNamespace(rows=tuple(old["rows"]), cols=tuple(old["cols"]))
                new = remap_params(mu["params"], ob, mu["block"], rp, cp)
                if new != mu["params"]:
                    doc.set(("muscles", name, "params"), new)
        if isinstance(data.get("jaw"), dict):
            remap(("jaw", "block"), data["jaw"].get("block"))
        for name, blocks in (data.get("skin_materials") or {}).items():
            for k, b in enumerate(blocks or []):
                remap(("skin_materials", name, k), b)

    def set_preview(self, intensities: dict) -> None:
        """Pose ``intensities`` ({AURef or "AU12": value}) live on the edited face ({} for the rest)."""
        from facs_engine.intensity import parse_au_ref

        out = {}
        for k, v in intensities.items():
            ref = k if isinstance(k, AURef) else parse_au_ref(str(k))[0]
            if v:
                out[ref] = float(v)
        if self.rig is not None:
            self.rig.check_aus(out)
        self.preview = out
        self._touch()

    def aus_using(self, muscle: str) -> list[int]:
        """The AU numbers that drive ``muscle``."""
        return [n for n, au in self.library.action_units().items() if muscle in au.muscles]

    # -- undo, reload -------------------------------------------------------------------------------
    def undo(self) -> Change | None:
        ch = self.doc.undo()
        if ch is not None:
            self.resync(ch.paths)
        return ch

    def redo(self) -> Change | None:
        ch = self.doc.redo()
        if ch is not None:
            self.resync(ch.paths)
        return ch

    def resync(self, paths: list[tuple]) -> None:
        """Bring the rig up to date after the values at ``paths`` changed, with the least work."""
        rig = self.rig
        if rig is not None and all(p[:2] == ("lattice", "rows") and len(p) >= 4 for p in paths) and not rig.face.subdivision:
            self._read_lattice()
            if self.shape == rig.face.lattice.shape:
                topo = rig.mesh.skin
                moved = [topo.index(p[2], p[3]) for p in paths]
                moved += [int(topo.mirror[v]) for v in moved]
                rig.set_skin_rest(self.skin_rest())
                rig.recompile_muscles(rig.muscles_at(moved))
                self.validate()
                self._touch()
                return
        names = {p[1] for p in paths if len(p) >= 3 and p[0] == "muscles"}
        if rig is not None and names and all(p[0] == "muscles" and len(p) >= 3 for p in paths):
            try:
                face = self.doc.face()
                if list(face.muscles) == list(rig.face.muscles):
                    rig.recompile_muscles(sorted(names), face=face)
                    self.error = None
                    self.validate()
                    self._touch()
                    return
            except DataError:
                pass  # an invalid value: the full rebuild below records the error
            except (FacsError, IndexError) as exc:
                self.rig, self.error = None, f"{self.doc.path}: the face does not compile: {exc}"
                self.validate()
                self._touch()
                return
        self.rebuild()

    def reload(self) -> None:
        """Read the file again from disk (another program changed it); the undo history is dropped."""
        self.doc = FaceDocument.open(self.doc.path)
        self.rebuild()

    def save(self, path=None):
        """Save the document (atomic, with a ``.bak``); returns the path written."""
        return self.doc.save(path)


def resolve_target(target: str | None, library, from_face: str | None = None) -> tuple[Path, str | None]:
    """(file to edit, text to start it with, or None to read it) for ``edit TARGET``.

    TARGET is a face file (read; a file that does not exist yet starts as a copy of ``from_face``,
    named after the file), a face name of the library (its file copied to ``./<name>.yaml`` unless
    that exists), or None (the default face)."""
    if target is not None and target.endswith((".yaml", ".yml")):
        path = Path(target)
        if path.exists():
            return path, None
        source = _face_file(library, from_face)
        name = re.sub(r"[^A-Za-z0-9_.-]", "_", path.stem) or "face"
        return path, new_face_text(source, name)
    name = target or from_face
    source = _face_file(library, name)
    path = Path(f"{library.faces[name].model.face if name else source.stem}.yaml")
    return (path, None) if path.exists() else (path, source.read_text(encoding="utf-8"))


def _face_file(library, name: str | None) -> Path:
    face = library.face(name)  # FacsError with a suggestion for an unknown name
    return library.faces[face.face].doc.path
