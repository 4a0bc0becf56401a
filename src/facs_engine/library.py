"""The FACS library: faces, AUs, expressions and timelines loaded from YAML, cross-checked, with positions.

A library is read from one or more roots (the shipped ``au_library/`` first, then the user's files and
folders); a later root overrides an earlier one's item of the same name. What a file is follows from its
identifying key: ``face:``, ``au:``, ``expression:`` or ``timeline:``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Generic, Iterable, TypeVar

from pydantic import BaseModel

from .checks import face_findings
from .errors import DataError, Problem
from .intensity import AURef, parse_au_ref
from .models.action_unit import ActionUnit
from .models.expression import Apex, Expression, GoTo, Timeline
from .models.face import FaceRig
from .suggest import did_you_mean
from .yamlio import Document, read_document, validate

M = TypeVar("M", bound=BaseModel)

KIND_KEYS: dict[str, type[BaseModel]] = {"face": FaceRig, "au": ActionUnit, "expression": Expression, "timeline": Timeline}
DEFAULT_FACE = "default"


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

    # -- loading ---------------------------------------------------------------------------------
    @classmethod
    def load(
        cls, paths: Iterable[str | Path] = (), shipped: bool = True, actuator_kinds: dict | None = None
    ) -> "Library":
        """Read the shipped library (unless ``shipped=False``) and then ``paths`` (files or folders).

        Raises DataError listing every problem of every file, cross-references included.
        """
        lib = cls(sources=tuple(Path(p) for p in paths), shipped=shipped)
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
        doc = read_document(path)
        self.files.append(path)
        tree = doc.data
        if not isinstance(tree, dict):
            raise DataError.single(path, "expected a mapping with one of the keys face, au, expression or timeline")
        kinds = [k for k in KIND_KEYS if k in tree]
        if len(kinds) != 1:
            what = "none" if not kinds else ", ".join(kinds)
            raise DataError.single(
                path, f"a data file has exactly one of the keys face, au, expression, timeline (found {what})"
            )
        kind = kinds[0]
        try:
            model = validate(doc, KIND_KEYS[kind])
        except DataError:
            self.broken.add((kind, tree.get(kind)))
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
        out, done = [], set()
        for start in sorted(self.expressions):
            stack: list[str] = []

            def visit(name: str) -> None:
                if name in stack:
                    cycle = stack[stack.index(name):] + [name]
                    if frozenset(cycle) not in done:
                        done.add(frozenset(cycle))
                        e = self.expressions[cycle[0]]
                        k = e.model.based_on.index(cycle[1])
                        out.append(e.problem(("based_on", k), "reference cycle: " + " -> ".join(cycle)))
                    return
                if name not in self.expressions:
                    return
                stack.append(name)
                for b in self.expressions[name].model.based_on:
                    visit(b)
                stack.pop()

            visit(start)
        return out

    def with_paths(self, paths: Iterable[str | Path], actuator_kinds: dict | None = None) -> "Library":
        """This library re-loaded with more files or folders after its own (they override)."""
        return Library.load([*self.sources, *paths], shipped=self.shipped, actuator_kinds=actuator_kinds)

    # -- lookups ---------------------------------------------------------------------------------
    def face(self, name: str | None = None) -> FaceRig:
        """The face called ``name`` (default: the shipped default face, or the only face there is)."""
        if name is None:
            if DEFAULT_FACE in self.faces:
                name = DEFAULT_FACE
            elif len(self.faces) == 1:
                name = next(iter(self.faces))
            else:
                from .errors import FacsError

                raise FacsError(f"no face named {DEFAULT_FACE!r}; pass --face (faces: {', '.join(sorted(self.faces)) or 'none'})")
        if name not in self.faces:
            from .errors import FacsError

            raise FacsError(f"unknown face {name!r}" + did_you_mean(name, self.faces))
        return self.faces[name].model

    def action_units(self) -> dict[int, ActionUnit]:
        return {n: e.model for n, e in sorted(self.aus.items())}

    def expression_aus(self, name: str) -> dict[AURef, float]:
        """An expression's AU intensities with ``based_on`` merged (bases first, later wins, own AUs last)."""
        from .errors import FacsError

        if name not in self.expressions:
            raise FacsError(f"unknown expression {name!r}" + did_you_mean(name, self.expressions))
        ex = self.expressions[name].model
        out: dict[AURef, float] = {}
        for base in ex.based_on:
            out.update(self.expression_aus(base))
        out.update(aus_from_keys(ex.aus))
        return out

    def target_aus(self, target: str | dict[str, float]) -> dict[AURef, float]:
        """A segment target (expression name or AU mapping) as AU intensities."""
        return self.expression_aus(target) if isinstance(target, str) else aus_from_keys(target)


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
