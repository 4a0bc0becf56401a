"""The FACS library: faces, AUs, expressions and timelines loaded from YAML, cross-checked, with positions.

A library is read from one or more roots (the shipped ``au_library/`` first, then the user's files and
folders); a later root overrides an earlier one's item of the same name. What a file is follows from its
identifying key: ``face:``, ``au:``, ``expression:`` or ``timeline:``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Generic, Iterable, TypeVar

from pydantic import BaseModel

from .checks import face_findings
from .errors import CompileError, DataError, FacsError, Problem
from .limits import how_to_raise, limits
from .intensity import AURef, parse_au_ref
from .models.action_unit import ActionUnit
from .models.expression import Apex, Expression, GoTo, Timeline
from .models.face import FaceRig
from .suggest import did_you_mean
from .yamlio import Document, parse_document, read_text, validate

if TYPE_CHECKING:
    from .plugins import Plugins

M = TypeVar("M", bound=BaseModel)

KIND_KEYS: dict[str, type[BaseModel]] = {"face": FaceRig, "au": ActionUnit, "expression": Expression, "timeline": Timeline}
#: The kinds whose names a kind's files refer to (an AU's muscles are checked only when faces are loaded).
REFERS_TO = {"face": (), "au": (), "expression": ("au", "expression"), "timeline": ("expression", "au")}
#: A block-style data file's identifying key is a top-level key, at the start of a line.
_TOP_LEVEL_KIND = re.compile(r"^(face|au|expression|timeline)[ \t]*:", re.MULTILINE)
DEFAULT_FACE = "default"


def load_library(
    paths: Iterable[str | Path] = (),
    shipped: bool = True,
    plugins: Plugins | None = None,
    only: Iterable[str] | None = None,
) -> "Library":
    """The shipped FACS library (unless ``shipped=False``) plus ``paths`` (files or folders), validated
    and cross-checked; faces are checked against the actuator kinds of ``plugins`` (default: the
    process-wide plugin manager); ``only`` as in :meth:`Library.load`. Raises DataError listing every problem."""
    from .plugins import default_plugins

    # Only faces are checked against the actuator kinds: ``list aus`` needs none (nor their numpy).
    reads_faces = only is None or "face" in _with_references(only)
    kinds = (plugins or default_plugins()).actuator_kinds() if reads_faces else None
    return Library.load(paths, shipped=shipped, actuator_kinds=kinds, only=only)


def shipped_library_path() -> Path:
    """The ``au_library`` folder that ships with the package."""
    import facs_engine_au_library

    return facs_engine_au_library.PATH


@dataclass
class Entry(Generic[M]):
    """A validated model and the document it came from (for located errors)."""

    model: M
    doc: Document
    root: int

    def problem(self, loc: tuple, message: str) -> Problem:
        return self.doc.problem(loc, message)


@dataclass
class Library:
    """Faces by name, AUs by number, expressions and timelines by name."""

    faces: dict[str, Entry[FaceRig]] = field(default_factory=dict)
    aus: dict[int, Entry[ActionUnit]] = field(default_factory=dict)
    expressions: dict[str, Entry[Expression]] = field(default_factory=dict)
    timelines: dict[str, Entry[Timeline]] = field(default_factory=dict)
    files: list[Path] = field(default_factory=list)
    #: (kind, name) of files that failed validation: references to them are not reported again.
    broken: set[tuple[str, object]] = field(default_factory=set)
    #: What it was loaded from (so it can be re-loaded with more files): the user's paths, and
    #: whether the shipped library came first.
    sources: tuple[Path, ...] = ()
    shipped: bool = True
    #: The actuator kinds the faces were checked against (None: kinds not checked); :meth:`with_paths` reuses them.
    actuator_kinds: dict | None = field(default=None, repr=False)
    #: The kinds of file read (None: all); see :meth:`load`.
    only: frozenset[str] | None = None
    #: expression name -> merged AU intensities (see :meth:`expression_aus`).
    _merged: dict = field(default_factory=dict, repr=False, compare=False)

    # -- loading ---------------------------------------------------------------------------------
    @classmethod
    def load(
        cls,
        paths: Iterable[str | Path] = (),
        shipped: bool = True,
        actuator_kinds: dict | None = None,
        only: Iterable[str] | None = None,
    ) -> "Library":
        """Read the shipped library (unless ``shipped=False``) and then ``paths`` (files or folders).

        ``only`` (e.g. ``{"au"}``) reads just the files of those kinds and of the kinds they refer to
        (:data:`REFERS_TO`); the others are skipped unparsed when their identifying key shows at the
        start of a line, so ``facs-engine list aus`` does not parse the faces' lattices.
        Raises DataError listing every problem of every file read, cross-references included.
        """
        wanted = None if only is None else _with_references(only)
        lib = cls(sources=tuple(Path(p) for p in paths), shipped=shipped, actuator_kinds=actuator_kinds, only=wanted)
        problems: list[Problem] = []
        roots: list[list[Path]] = []
        if shipped:
            roots.append(_yaml_files(shipped_library_path()))
        for p in lib.sources:
            if not p.exists():
                problems.append(Problem(str(p), 1, 1, "", "no such file or folder"))
                continue
            roots.append(_yaml_files(p) if p.is_dir() else [p])
        for r, files in enumerate(roots):
            for f in files:
                try:
                    lib._add(f, r, problems)
                except DataError as exc:
                    problems.extend(exc.problems)
        problems.extend(lib.check(actuator_kinds))
        if problems:
            raise DataError(problems)
        return lib

    def _add(self, path: Path, root: int, problems: list[Problem]) -> None:
        text = read_text(path)
        if self.only is not None:
            found = set(_TOP_LEVEL_KIND.findall(text))
            if len(found) == 1 and not found <= self.only:
                return  # a file of a kind not asked for; anything unclear is parsed and checked below
        doc = parse_document(text, path)
        self.files.append(path)
        tree = doc.data
        if not isinstance(tree, dict):
            raise DataError.single(path, "expected a mapping with one of the keys face, au, expression or timeline")
        kinds = [k for k in KIND_KEYS if k in tree]
        if not kinds and "mapping" in tree:  # a name table (mappings/), read by facs_engine.mappings
            return
        if len(kinds) != 1:
            what = "none" if not kinds else ", ".join(kinds)
            raise DataError.single(
                path, f"a data file has exactly one of the keys face, au, expression, timeline (found {what})"
            )
        kind = kinds[0]
        try:
            model = validate(doc, KIND_KEYS[kind])
        except DataError:
            name = tree.get(kind)
            self.broken.add((kind, name if isinstance(name, (str, int)) else repr(name)))
            raise
        entry = Entry(model, doc, root)
        table, key = {
            "face": (self.faces, getattr(model, "face", None)),
            "au": (self.aus, getattr(model, "au", None)),
            "expression": (self.expressions, getattr(model, "expression", None)),
            "timeline": (self.timelines, getattr(model, "timeline", None)),
        }[kind]
        old = table.get(key)
        if old is not None and old.root == root:
            line, col, _ = old.doc.locate((kind,))
            problems.append(
                doc.problem((kind,), f"{kind} {key!r} is also defined at {old.doc.path}:{line}:{col}")
            )
            return
        table[key] = entry

    # -- cross-references ------------------------------------------------------------------------
    def compile_problems(self, actuator_kinds: dict | None = None) -> list[Problem]:
        """Problems that only compiling shows: each face is compiled against the library's AUs as
        render would (subdivision, every actuator kind's own use of its params), numpy's warnings
        counted as problems. ``validate`` runs it, so what it passes renders."""
        import warnings

        from .rig import Rig

        out: list[Problem] = []
        for name, e in sorted(self.faces.items()):
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("error", RuntimeWarning)
                    Rig(e.model, self.action_units(), actuator_kinds)
            except CompileError as exc:
                out.append(e.problem(exc.loc, str(exc)))
            except FacsError as exc:
                loc = ("subdivision",) if e.model.subdivision else ("face",)
                out.append(e.problem(loc, f"face {name!r} does not compile: {exc}"))
            except RuntimeWarning as exc:
                out.append(e.problem(("face",), f"face {name!r}: a numerical problem while compiling ({exc}): degenerate geometry or parameters"))
        return out

    def check(self, actuator_kinds: dict | None = None) -> list[Problem]:
        """Every problem that spans files: unknown names, out-of-range weights, reference cycles."""
        out: list[Problem] = []
        for e in self.faces.values():
            out += [e.problem(loc, msg) for loc, msg in face_findings(e.model, actuator_kinds)]
        muscles: dict[str, float] = {}
        jaw_limit: float | None = None
        for e in self.faces.values():
            for name, mu in e.model.muscles.items():
                muscles[name] = min(muscles.get(name, mu.max_stretch), mu.max_stretch)
            if e.model.jaw is not None:
                jaw_limit = min(jaw_limit or e.model.jaw.max_open_deg, e.model.jaw.max_open_deg)
        for e in self.aus.values():
            au = e.model
            if self.faces:
                for name, w in au.muscles.items():
                    if name not in muscles:
                        out.append(
                            e.problem(("muscles", name, "[key]"), f"no face names a muscle {name!r}" + did_you_mean(name, muscles))
                        )
                    elif w > muscles[name]:
                        out.append(
                            e.problem(
                                ("muscles", name),
                                f"c = {w:g} at full intensity exceeds the muscle's max_stretch d = {muscles[name]:g}",
                            )
                        )
            if jaw_limit is not None and au.rotations.jaw > jaw_limit:
                out.append(e.problem(("rotations", "jaw"), f"{au.rotations.jaw:g} deg exceeds the jaw's max_open_deg {jaw_limit:g}"))
        for e in self.expressions.values():
            for k, base in enumerate(e.model.based_on):
                if base not in self.expressions and ("expression", base) not in self.broken:
                    out.append(e.problem(("based_on", k), f"unknown expression {base!r}" + did_you_mean(base, self.expressions)))
            out += self._check_aus(e, ("aus",), e.model.aus)
        out += self._cycles()
        for e in self.timelines.values():
            t = e.model
            targets = [(("start",), t.start)]
            for k, seg in enumerate(t.segments):
                if isinstance(seg, GoTo):
                    targets.append((("segments", k, "to"), seg.to))
                elif isinstance(seg, Apex):
                    targets.append((("segments", k, "event"), seg.event))
            for loc, target in targets:
                if isinstance(target, str):
                    if target not in self.expressions and ("expression", target) not in self.broken:
                        out.append(e.problem(loc, f"unknown expression {target!r}" + did_you_mean(target, self.expressions)))
                else:
                    out += self._check_aus(e, loc, target)
        return out

    def _check_aus(self, e: Entry, loc: tuple, aus: dict[str, float]) -> list[Problem]:
        out = []
        known = [f"AU{n}" for n in self.aus]
        for key in aus:
            ref, _ = parse_au_ref(key)
            if ref.number not in self.aus and ("au", ref.number) not in self.broken:
                out.append(e.problem(loc + (key, "[key]"), f"unknown AU {ref}" + did_you_mean(f"AU{ref.number}", known)))
        return out

    def _cycles(self) -> list[Problem]:
        """Reference cycles and over-long chains of ``based_on``, by one iterative depth-first walk
        (linear in the files and references: no recursion, no walk repeated per start)."""
        out: list[Problem] = []
        state: dict[str, int] = {}  # 1 on the current path, 2 done
        height: dict[str, int] = {}  # longest chain of bases below an expression (0: no bases)
        max_chain = limits().based_on
        for start in sorted(self.expressions):
            if start in state:
                continue
            path: list[str] = [start]
            edges: list[list[str]] = [list(reversed(self.expressions[start].model.based_on))]
            state[start] = 1
            while path:
                name = path[-1]
                if edges[-1]:
                    base = edges[-1].pop()
                    if base not in self.expressions:
                        continue  # unknown: reported by the reference check
                    if state.get(base) == 1:
                        cycle = path[path.index(base):] + [base]
                        e = self.expressions[cycle[-2]]
                        out.append(e.problem(("based_on", e.model.based_on.index(base)), "reference cycle: " + " -> ".join(cycle)))
                    elif base not in state:
                        state[base] = 1
                        path.append(base)
                        edges.append(list(reversed(self.expressions[base].model.based_on)))
                    continue
                bases = [b for b in self.expressions[name].model.based_on if b in height]
                height[name] = 1 + max((height[b] for b in bases), default=-1)
                if height[name] > max_chain:
                    out.append(self.expressions[name].problem(
                        ("based_on",), f"a chain of {height[name]} expressions built on one another {how_to_raise('based_on', height[name])}"))
                    height[name] = -(10**9)  # report the chain once, at its deepest file
                state[name] = 2
                path.pop()
                edges.pop()
        return out

    def with_paths(self, paths: Iterable[str | Path], actuator_kinds: dict | None = None) -> "Library":
        """This library re-loaded with more files or folders after its own (they override); faces are
        checked against ``actuator_kinds``, by default the ones this library was loaded with."""
        kinds = self.actuator_kinds if actuator_kinds is None else actuator_kinds
        return Library.load([*self.sources, *paths], shipped=self.shipped, actuator_kinds=kinds, only=self.only)

    # -- lookups ---------------------------------------------------------------------------------
    def face(self, name: str | None = None) -> FaceRig:
        """The face called ``name`` (default: the shipped default face, or the only face there is)."""
        if name is None:
            if DEFAULT_FACE in self.faces:
                name = DEFAULT_FACE
            elif len(self.faces) == 1:
                name = next(iter(self.faces))
            else:
                raise FacsError(f"no face named {DEFAULT_FACE!r}; pass --face (faces: {', '.join(sorted(self.faces)) or 'none'})")
        if name not in self.faces:
            raise FacsError(f"unknown face {name!r}" + did_you_mean(name, self.faces))
        return self.faces[name].model

    def action_units(self) -> dict[int, ActionUnit]:
        return {n: e.model for n, e in sorted(self.aus.items())}

    def expression_aus(self, name: str) -> dict[AURef, float]:
        """An expression's AU intensities with ``based_on`` merged (bases first, later wins, own AUs last).

        Memoised, so a library whose expressions share bases resolves in time linear in its files."""
        if name not in self.expressions:
            raise FacsError(f"unknown expression {name!r}" + did_you_mean(name, self.expressions))
        cache = self._merged
        if name not in cache:
            # Post-order without recursion: a base is merged before whatever is built on it.
            todo: list[tuple[str, bool]] = [(name, False)]
            on_path: set[str] = set()
            while todo:
                item, ready = todo.pop()
                if item in cache:
                    continue
                ex = self.expressions[item].model
                if ready:
                    merged: dict[AURef, float] = {}
                    for base in ex.based_on:
                        merged.update(cache.get(base, {}))
                    merged.update(aus_from_keys(ex.aus))
                    cache[item] = merged
                    on_path.discard(item)
                    continue
                if item in on_path:
                    raise FacsError(f"expression {item!r}: reference cycle in based_on")
                on_path.add(item)
                todo.append((item, True))
                for base in reversed(ex.based_on):
                    if base not in self.expressions:
                        raise FacsError(f"expression {item!r}: unknown base {base!r}" + did_you_mean(base, self.expressions))
                    if base not in cache:
                        todo.append((base, False))
        return dict(cache[name])

    def target_aus(self, target: str | dict[str, float]) -> dict[AURef, float]:
        """A segment target (expression name or AU mapping) as AU intensities."""
        return self.expression_aus(target) if isinstance(target, str) else aus_from_keys(target)


def _with_references(only: Iterable[str]) -> frozenset[str]:
    wanted = set(only)
    unknown = wanted - set(KIND_KEYS)
    if unknown:
        raise ValueError(f"unknown kinds of file {sorted(unknown)} (kinds: {', '.join(KIND_KEYS)})")
    for kind in list(wanted):
        wanted.update(REFERS_TO[kind])
    return frozenset(wanted)


def aus_from_keys(aus: dict[str, float]) -> dict[AURef, float]:
    """``{"AU12": 0.6, "L6": 0.2}`` -> ``{AURef(12): 0.6, AURef(6, "L"): 0.2}``."""
    return {parse_au_ref(k)[0]: v for k, v in aus.items()}


def _yaml_files(folder: Path) -> list[Path]:
    if folder.is_file():
        return [folder]
    # mappings/ holds name tables (facs_engine.mappings), not library items.
    return sorted(
        p
        for p in folder.rglob("*.yaml")
        if not any(part.startswith(".") for part in p.parts) and "mappings" not in p.relative_to(folder).parts[:-1]
    )
