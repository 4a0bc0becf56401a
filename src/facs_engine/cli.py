"""The ``facs-engine`` command line: render, validate, list, schema, backends."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

from . import __version__  # noqa: F401
from .errors import DataError, FacsError
from .timebase import DEFAULT_FPS


def _settings(pairs: Sequence[str]) -> dict[str, object]:
    """``--set KEY=VALUE`` pairs as a dict; values are YAML scalars (numbers, booleans, strings)."""
    from ruamel.yaml import YAML

    yaml = YAML(typ="safe")
    out: dict[str, object] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise FacsError(f"--set {pair!r}: write KEY=VALUE")
        try:
            out[key.strip()] = yaml.load(value) if value.strip() else ""
        except Exception:
            out[key.strip()] = value
    return out


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0 < v <= 1000:
        raise argparse.ArgumentTypeError(f"{text} must be in (0, 1000]")
    return v


def _parser(plugins=None) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="facs-engine", description="Animate a human face from FACS action units.")
    p.add_argument("--version", action="version", version=f"facs-engine {__version__}")
    p.add_argument("--plugins-dir", action="append", default=[], metavar="DIR", help="load plugins from *.py in DIR")
    sub = p.add_subparsers(dest="command", required=True)
    if plugins is not None:
        plugins.pm.hook.register_commands(subparsers=sub)

    r = sub.add_parser("render", help="render a timeline, an expression or inline AUs to a back end")
    r.add_argument("target", nargs="?", help="timeline or expression name, a .yaml file, or AUs like 'AU6+AU12C'")
    r.add_argument("--face", help="face name or face file (default: the shipped default face)")
    r.add_argument("--backend", default="obj", help="output back end (see 'facs-engine backends'; default obj)")
    r.add_argument("--out", type=Path, help="output folder (default out/<target>)")
    r.add_argument("--fps", type=_positive, help=f"frames per second (default: the timeline's, else {DEFAULT_FPS:g})")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="back-end option")
    r.add_argument("--library", action="append", default=[], metavar="PATH", help="extra data files or folders")
    r.add_argument("--quiet", action="store_true", help="no progress bar, no summary")

    v = sub.add_parser("validate", help="check data files; prints path:line:col: field: message for every problem")
    v.add_argument("paths", nargs="+", type=Path)

    ls = sub.add_parser("list", help="list the library's AUs, muscles or expressions")
    ls.add_argument("what", choices=["aus", "muscles", "expressions", "timelines", "faces"])
    ls.add_argument("--face", help="face whose muscles to list")
    ls.add_argument("--library", action="append", default=[], metavar="PATH")

    s = sub.add_parser("schema", help="write the JSON Schemas of the data files")
    s.add_argument("--out", type=Path, default=Path("schema"), help="folder (default schema/)")

    sub.add_parser("backends", help="list the output back ends found, with where each came from")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    # Plugins (and --plugins-dir) first: they may add subcommands.
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--plugins-dir", action="append", default=[])
    known, _ = pre.parse_known_args(argv)
    try:
        plugins = _plugins(known.plugins_dir)
        try:
            args = _parser(plugins).parse_args(argv)
        except SystemExit as exc:  # argparse has printed its usage error (or --help)
            return int(exc.code or 0)
        if hasattr(args, "run"):
            return int(args.run(args) or 0)
        return _run(args, plugins)
    except DataError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return exc.exit_code
    except FacsError as exc:
        print(f"facs-engine: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("facs-engine: interrupted", file=sys.stderr)
        return 130


def _plugins(folders):
    from .api import default_plugins

    plugins = default_plugins()
    for folder in folders:
        plugins.load_dir(folder)
    return plugins


def _face_arg(face: str | None, extra: list) -> str | None:
    """A face given as a file joins the library; the rig then picks it by name."""
    if face and face.endswith((".yaml", ".yml")):
        from .yamlio import read_document

        path = Path(face)
        if not path.is_file():
            raise FacsError(f"--face {face}: no such file")
        extra.append(path)
        tree = read_document(path).data
        name = tree.get("face") if isinstance(tree, dict) else None
        if not isinstance(name, str):
            raise DataError.single(path, "not a face file (no 'face:' name)")
        return name
    return face


def _run(args, plugins) -> int:
    if args.command == "render":
        from .api import render

        extra = list(args.library)
        face = _face_arg(args.face, extra)
        result = render(
            args.target,
            backend=args.backend,
            out=args.out,
            face=face,
            fps=args.fps,
            options=_settings(args.set),
            plugins=plugins,
            extra_paths=extra,
            progress=not args.quiet,
        )
        for w in result.warnings:
            print(f"facs-engine: warning: {w}", file=sys.stderr)
        if not args.quiet:
            where = f" -> {result.out}" if result.out is not None else ""
            print(f"{result.frames} frame(s) of {result.target.name}{where}")
        return 0
    if args.command == "validate":
        from .library import Library

        lib = Library.load(args.paths, actuator_kinds=plugins.actuator_kinds())
        user = [f for f in lib.files if any(_under(f, p) for p in args.paths)]
        print(f"ok: {len(user)} file(s) valid")
        return 0
    if args.command == "list":
        return _list(args, plugins)
    if args.command == "schema":
        from .schema import write_schemas

        for path in write_schemas(args.out):
            print(path)
        return 0
    if args.command == "backends":
        for name, reg in sorted(plugins.backends().items()):
            desc = getattr(reg.cls, "description", "")
            print(f"{name:12s} {desc}\n{'':12s} from {reg.source}")
        for name, why in sorted(plugins.broken.items()):
            print(f"{name:12s} (failed to load) {why}")
        return 0
    raise AssertionError(args.command)


def _under(f: Path, p: Path) -> bool:
    f, p = f.resolve(), p.resolve()
    return f == p or p in f.parents


def _list(args, plugins) -> int:
    from .library import Library

    extra = list(args.library)
    face = _face_arg(getattr(args, "face", None), extra)
    lib = Library.load(extra, actuator_kinds=plugins.actuator_kinds())
    if args.what == "aus":
        for n, au in lib.action_units().items():
            muscles = ", ".join(f"{m} {w:+g}" for m, w in au.muscles.items())
            rots = ", ".join(f"{k} {v:g} deg" for k, v in au.rotations.model_dump().items() if v)
            print(f"AU{n:<3d} {au.name:28s} {'; '.join(x for x in (muscles, rots) if x)}")
    elif args.what == "muscles":
        f = lib.face(face)
        for name, mu in f.muscles.items():
            sides = "midline .L .R" if mu.side == "midline" else ".L .R"
            print(
                f"{name:32s} {sides:8s} kind={mu.kind} fibres={len(mu.fibres)} d={mu.max_stretch:g} "
                f"a={mu.radius:g} rows={list(mu.block.rows)} cols={list(mu.block.cols)}"
            )
    elif args.what == "expressions":
        from .scheduler import canonical

        for name in sorted(lib.expressions):
            aus = canonical(lib.expression_aus(name))
            print(f"{name:20s} " + (" + ".join(f"{k}:{v:g}" for k, v in aus.items()) or "(neutral)"))
    elif args.what == "timelines":
        for name, e in sorted(lib.timelines.items()):
            print(f"{name:20s} {len(e.model.segments)} segment(s) at {e.model.fps:g} fps")
    else:
        for name, e in sorted(lib.faces.items()):
            n, m = e.model.lattice.shape
            print(f"{name:20s} {n}x{m} lattice, {len(e.model.muscles)} muscles  ({e.doc.path})")
    return 0
