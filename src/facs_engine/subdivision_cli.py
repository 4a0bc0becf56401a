"""``facs-engine subdivide FACE [--rows I1:I2] [--cols J1:J2] [--levels L] -o OUT.yaml``.

Refines a face's lattice by corner cutting (:mod:`facs_engine.subdivision`) and writes the refined
face as a new face file, with every lattice index (landmarks, creases, muscle and jaw blocks)
remapped. FACE is a face name from the library or a path to a face YAML file. Ranges are inclusive
indices of FACE's design lattice. Steps already listed in FACE's ``subdivision:`` are applied first,
then this one; the output lists none (it is already refined). The refined face is named after the
output file's stem unless ``--name`` is given. The file is written atomically (a temporary file in
the same folder, then a rename); a bad range is a one-line error and writes nothing.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .atomic import write_atomic
from .errors import FacsError
from .hookspecs import hookimpl

if TYPE_CHECKING:
    from .models.face import FaceRig

_NAME = re.compile(r"^[A-Za-z0-9_.-]+$")
_RESERVED = {"true", "false", "null", "yes", "no", "on", "off", "~", "-", ".inf", ".nan"}


def add_subdivide_command(subparsers) -> Any:
    """Add the ``subdivide`` sub-command to an argparse ``subparsers`` object; returns its parser."""
    p = subparsers.add_parser(
        "subdivide",
        help="refine a face's lattice locally by corner cutting (paper §1.2) and write the refined face",
        description="Refine rows and/or columns of a face's lattice by Chaikin corner cutting "
        "(columns first, then rows); landmarks, creases, muscle and jaw blocks follow.",
    )
    p.add_argument("face", metavar="FACE", help="face name from the library, or a face .yaml file")
    p.add_argument("--rows", metavar="I1:I2", help="inclusive range of design rows to refine, e.g. 12:20")
    p.add_argument("--cols", metavar="J1:J2", help="inclusive range of design columns to refine, e.g. 0:12")
    p.add_argument("--levels", type=int, default=1, help="how many times to cut the range (1..6, default 1)")
    p.add_argument("-o", "--out", type=Path, required=True, metavar="OUT.yaml", help="face file to write")
    p.add_argument("--name", help="face name of the refined face (default: the output file's stem)")
    p.add_argument("--library", action="append", default=[], metavar="PATH", help="extra data files or folders")
    p.set_defaults(run=run_subdivide)
    return p


def parse_range(text: str | None, what: str) -> tuple[int, int] | None:
    """``"12:20"`` -> (12, 20); None stays None. Raises FacsError on anything else."""
    if text is None:
        return None
    m = re.fullmatch(r"\s*(\d+)\s*:\s*(\d+)\s*", text)
    if not m:
        raise FacsError(f"--{what} {text!r}: write FIRST:LAST with whole numbers, e.g. 12:20")
    first, last = int(m.group(1)), int(m.group(2))
    if first >= last:
        raise FacsError(f"--{what} {text}: FIRST must be less than LAST")
    return first, last


def run_subdivide(args) -> int:
    """Run ``facs-engine subdivide``; returns the exit status. User errors raise FacsError."""
    from .checks import face_findings
    from .library import load_library
    from .models.face import SubdivisionStep
    from .subdivision import refine
    from .targets import data_files, names_file, resolve_face

    rows = parse_range(args.rows, "rows")
    cols = parse_range(args.cols, "cols")
    if rows is None and cols is None:
        raise FacsError("subdivide needs --rows I1:I2, --cols J1:J2, or both")
    if not 1 <= args.levels <= 6:
        raise FacsError(f"--levels {args.levels}: must be 1..6")
    from .output_paths import check_output_file

    out = check_output_file(args.out, "-o")
    name = args.name or out.stem
    if not _NAME.match(name):
        raise FacsError(f"face name {name!r} (from {'--name' if args.name else 'the output file name'}): use letters, digits, _ . -")
    # A face file is refined on its own: the shipped library is not needed to read it.
    extra = [*(getattr(args, "library", None) or []), *data_files(args.face)]
    library = load_library(extra, shipped=not names_file(args.face))
    face = resolve_face(args.face, library)
    source = library.faces[face.face].doc.path
    n, m = face.lattice.shape
    for what, r, size in (("rows", rows, n), ("cols", cols, m)):
        if r is not None and r[1] >= size:
            raise FacsError(f"--{what} {r[0]}:{r[1]}: face {face.face!r} has {what} 0..{size - 1}")
    step = SubdivisionStep(rows=rows, cols=cols, levels=args.levels)
    result = refine(face, [*face.subdivision, step])
    refined = result.face.model_copy(update={"face": name})
    problems = [f"{'.'.join(map(str, loc))}: {msg}" for loc, msg in face_findings(refined)]
    if problems:  # a bug, not a user error: refinement must keep every check
        raise AssertionError("refined face fails its checks: " + "; ".join(problems))
    n2, m2 = refined.lattice.shape
    what = " ".join(x for x in (f"--rows {args.rows}" if rows else "", f"--cols {args.cols}" if cols else "") if x)
    header = [
        f"Refined from face {face.face!r} ({source}) by `facs-engine subdivide {what} --levels {args.levels}`.",
        f"Lattice {n}x{m} -> {n2}x{m2} (rows x cols of the designed half); indices below are of the refined lattice.",
    ]
    if face.subdivision:
        header.append(f"The face's own subdivision steps ({len(face.subdivision)}) were applied first.")
    write_face_yaml(refined, out, header)
    print(f"{out}: {face.face} {n}x{m} -> {refined.face} {n2}x{m2}")
    return 0


# -- writing -------------------------------------------------------------------------------------------
def _scalar(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    s = str(v)
    if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.-]*", s) and s.lower() not in _RESERVED:
        return s
    return json.dumps(s, ensure_ascii=False)  # a JSON string is a YAML double-quoted scalar


def _flow(v: Any) -> str:
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_flow(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_scalar(k)}: {_flow(x)}" for k, x in v.items()) + "}"
    return _scalar(v)


def _is_leafy(v: Any) -> bool:
    """Short lists of scalars (vectors, [first, last] ranges) are written in flow style."""
    return isinstance(v, (list, tuple)) and all(not isinstance(x, (list, tuple, dict)) for x in v)


def _emit(v: Any, indent: int, out: list[str]) -> None:
    pad = " " * indent
    if isinstance(v, dict):
        for k, x in v.items():
            plain = _NAME.match(str(k)) and not str(k)[0].isdigit() and str(k).lower() not in _RESERVED
            key = k if plain else json.dumps(str(k))
            if isinstance(x, dict) and x:
                out.append(f"{pad}{key}:")
                _emit(x, indent + 2, out)
            elif isinstance(x, (list, tuple)) and x and not _is_leafy(x):
                out.append(f"{pad}{key}:")
                _emit(x, indent + 2, out)
            else:
                out.append(f"{pad}{key}: {_flow(x) if isinstance(x, (list, tuple, dict)) else _scalar(x)}")
    elif isinstance(v, (list, tuple)):
        for x in v:
            if isinstance(x, dict) and x:
                sub: list[str] = []
                _emit(x, indent + 2, sub)
                out.append(f"{pad}- {sub[0].lstrip()}")
                out.extend(sub[1:])
            else:
                # A lattice row (a list of points) goes on one line, as in the shipped faces.
                out.append(f"{pad}- {_flow(x)}")
    else:
        out.append(pad + _scalar(v))


def face_yaml(face: FaceRig, header: list[str] | tuple[str, ...] = ()) -> str:
    """The face as YAML text (fields it was given, refined values); floats keep full precision."""
    d = face.model_dump(mode="json", exclude_unset=True)
    d.setdefault("schema_version", face.schema_version)
    order = ["schema_version", "face", "description", "unit", "lattice", "landmarks", "components", "jaw", "neck", "muscles"]
    d = {k: d[k] for k in order if k in d} | {k: v for k, v in d.items() if k not in order}
    if "lattice" in d:
        lat = d["lattice"]
        # row_params / col_params: the design coordinates (texture u, v) the refined rows keep
        d["lattice"] = {k: lat[k] for k in ("crown", "creases", "row_params", "col_params", "rows") if k in lat}
    lines = [f"# {h}" for h in header]
    _emit(d, 0, lines)
    return "\n".join(lines) + "\n"


def write_face_yaml(face: FaceRig, path: str | Path, header: list[str] | tuple[str, ...] = ()) -> Path:
    """Write :func:`face_yaml` to ``path`` atomically (temporary file in the same folder, then rename)."""
    path = Path(path)
    text = face_yaml(face, header)
    folder = path.parent if str(path.parent) else Path(".")
    if folder.exists() and not folder.is_dir():
        raise FacsError(f"{path}: {folder} is not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FacsError(f"{path}: cannot create folder {folder}: {exc.strerror}") from None
    write_atomic(path, text.encode("utf-8"))  # mode 0o666 less the umask, like open()
    return path


@hookimpl
def register_commands(subparsers):
    add_subdivide_command(subparsers)
