"""The ``facs-engine`` command line: render, validate, list, schema, backends, and plugins' commands.

Start-up matters here (``--help`` and ``list`` are run by hand): the heavy modules are imported by
the command that needs them, not at the top.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Sequence

from . import __version__  # noqa: F401
from .errors import DataError, FacsError
from .keyvalue import parse_settings
from .timebase import DEFAULT_FPS


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0 < v <= 1000:
        raise argparse.ArgumentTypeError(f"{text} must be in (0, 1000]")
    return v


#: What ``list`` lists -> the kind of data file it reads (each listing parses only those files and the
#: ones they refer to: the faces' lattices are the bulk of the library, and ``list aus`` needs none).
LISTINGS = {"aus": "au", "muscles": "face", "expressions": "expression", "timelines": "timeline", "faces": "face"}


def _parser(plugins=None) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="facs-engine", description="Animate a human face from FACS action units.")
    p.add_argument("--version", action="version", version=f"facs-engine {__version__}")
    p.add_argument("--plugins-dir", action="append", default=[], metavar="DIR", help="load plugins from *.py in DIR")
    p.add_argument("--limit", action="append", default=[], metavar="NAME=VALUE",
                   help="raise or lower a limit: file_mb, depth, based_on, seconds, frames, output_gb, points (CONVENTIONS.md)")
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("render", help="render a timeline, an expression or inline AUs to a back end")
    r.add_argument("target", nargs="?", help="timeline or expression name, a .yaml file, a capture table (.csv/.jsonl), or AUs like 'AU6+AU12C'")
    r.add_argument("--face", help="face name or face file (default: the shipped default face)")
    r.add_argument("--backend", default="obj", help="output back end (see 'facs-engine backends'; default obj)")
    r.add_argument("--out", type=Path, help="output folder (default out/<target>)")
    r.add_argument("--fps", type=_positive, help=f"frames per second (default: the timeline's, else {DEFAULT_FPS:g})")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="back-end option")
    r.add_argument("--library", action="append", default=[], metavar="PATH", help="extra data files or folders")
    r.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    r.add_argument("--table-format", choices=["openface", "pyfeat", "arkit", "generic"], help="capture table format (default: sniffed)")
    r.add_argument("--capture", action="append", default=[], metavar="KEY=VALUE", help="capture table option (docs/capture.md)")

    v = sub.add_parser("validate", help="check data files; prints path:line:col: field: message for every problem")
    v.add_argument("paths", nargs="+", type=Path)

    ls = sub.add_parser("list", help="list the library's AUs, muscles, expressions, timelines or faces")
    ls.add_argument("what", choices=list(LISTINGS), metavar="WHAT", help="one of: " + ", ".join(LISTINGS))
    ls.add_argument("--face", help="face whose muscles to list: a name or a face file (default: the default face)")
    ls.add_argument("--library", action="append", default=[], metavar="PATH", help="extra data files or folders")

    s = sub.add_parser("schema", help="write the JSON Schemas of the data files")
    s.add_argument("--out", type=Path, default=Path("schema"), help="folder (default schema/)")

    sub.add_parser("backends", help="list the output back ends found, with where each came from")
    if plugins is not None:  # built-in plugins' commands (subdivide) and third parties' (view, ...)
        plugins.pm.hook.register_commands(subparsers=sub)
    return p


#: Exit status of a bug (BSD sysexits' EX_SOFTWARE): not the user's fault, and said so.
EXIT_BUG = 70


def main(argv: Sequence[str] | None = None) -> int:
    """The command line. Exit status: 0 done, 2 a user error (one line per problem, nothing written),
    70 a bug (with its traceback), 130 interrupted, 141 the reader of the output went away."""
    # Plugins (and --plugins-dir) first: they may add subcommands. --limit applies to everything.
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--plugins-dir", action="append", default=[])
    pre.add_argument("--limit", action="append", default=[])
    known, _ = pre.parse_known_args(argv)
    if not known.limit:
        return _main(argv, known)
    from .limits import limits, set_limits

    before = limits()
    try:  # --limit holds for this command only (main may be called again in one process, as tests do)
        return _main(argv, known)
    finally:
        set_limits(before)


def _main(argv: Sequence[str] | None, known: argparse.Namespace) -> int:
    try:
        if known.limit:
            from .limits import limits, set_limits, with_settings

            set_limits(with_settings(limits(), ",".join(known.limit)))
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
    except BrokenPipeError:  # the reader went away (`facs-engine list aus | head`): stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # so the exit's flush cannot fail
        return 141
    except OSError as exc:  # the file system refused: a full disk, a read-only or vanished folder
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"facs-engine: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except Exception:  # anything else is ours: say so, with what a bug report needs
        import traceback

        traceback.print_exc()
        print("facs-engine: internal error (a bug, not a problem with your input): please report the traceback above",
              file=sys.stderr)
        return EXIT_BUG


def _plugins(folders):
    from .plugins import default_plugins

    plugins = default_plugins()
    for folder in folders:
        plugins.load_dir(folder)
    return plugins


def _run(args, plugins) -> int:
    if args.command == "render":
        from .allocator import keep_freed_memory
        from .api import render

        keep_freed_memory()  # a frame loop reuses its big buffers instead of faulting in new pages

        result = render(
            args.target,
            backend=args.backend,
            out=args.out,
            face=args.face,
            fps=args.fps,
            options=parse_settings(args.set),
            plugins=plugins,
            extra_paths=args.library,
            progress=not args.quiet,
            capture={**parse_settings(args.capture, "--capture"), **({"format": args.table_format} if args.table_format else {})},
        )
        for w in result.warnings:
            print(f"facs-engine: warning: {w}", file=sys.stderr)
        if not args.quiet:
            where = f" -> {result.out}" if result.out is not None else ""
            print(f"{result.frames} frame(s) of {result.target.name}{where}")
        return 0
    if args.command == "validate":
        from .library import Library

        kinds = plugins.actuator_kinds()
        lib = Library.load(args.paths, actuator_kinds=kinds)
        # Every face must also compile (what render does next), so validate passes only what renders.
        problems = lib.compile_problems(kinds)
        if problems:
            raise DataError(problems)
        user = {f.resolve() for f in lib.files if any(_under(f, p) for p in args.paths)}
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
    from .library import load_library
    from .targets import data_files, resolve_face

    lib = load_library([*args.library, *data_files(args.face)], plugins=plugins, only={LISTINGS[args.what]})
    rows: list[tuple[str, ...]] = []
    if args.what == "aus":
        for n, au in lib.action_units().items():
            muscles = ", ".join(f"{m} {w:+g}" for m, w in au.muscles.items())
            rots = ", ".join(f"{k} {v:g} deg" for k, v in au.rotations.model_dump().items() if v)
            moves = ", ".join(f"{k} {v:+g} cm" for k, v in au.translations.model_dump().items() if v)
            rows.append((f"AU{n}", au.name, "; ".join(x for x in (muscles, rots, moves) if x)))
    elif args.what == "muscles":
        for name, mu in resolve_face(args.face, lib).muscles.items():
            sides = "midline .L .R" if mu.side == "midline" else ".L .R"
            rows.append((
                name, sides, f"kind={mu.kind}", f"fibres={len(mu.fibres)}", f"d={mu.max_stretch:g}", f"a={mu.radius:g}",
                f"rows={list(mu.block.rows)} cols={list(mu.block.cols)}",
            ))  # fmt: skip
    elif args.what == "expressions":
        from .scheduler import canonical

        for name in sorted(lib.expressions):
            aus = canonical(lib.expression_aus(name))
            rows.append((name, " + ".join(f"{k}:{v:g}" for k, v in aus.items()) or "(neutral)"))
    elif args.what == "timelines":
        for name, e in sorted(lib.timelines.items()):
            rows.append((name, f"{len(e.model.segments)} segment(s) at {e.model.fps:g} fps"))
    else:
        for name, e in sorted(lib.faces.items()):
            n, m = e.model.lattice.shape
            rows.append((name, f"{n}x{m} lattice", f"{len(e.model.muscles)} muscles", f"({e.doc.path})"))
    for line in columns(rows):
        print(line)
    return 0


def columns(rows: Sequence[Sequence[str]]) -> list[str]:
    """Rows of cells as lines, every column but the last padded to its widest cell (long names
    widen their column rather than push the rest of their line out of line)."""
    if not rows:
        return []
    widths = [max(len(r[k]) for r in rows if k < len(r)) for k in range(max(len(r) for r in rows))]
    return [" ".join(c.ljust(widths[k]) if k < len(r) - 1 else c for k, c in enumerate(r)).rstrip() for r in rows]
