"""Read YAML data files keeping positions, so every problem is reported at its file:line:col."""

from __future__ import annotations

import functools
import os
import re
import stat
import types
import typing
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Iterable

from pydantic import BaseModel, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError, YAMLError

from .errors import DataError, Problem
from .limits import how_to_raise, limits

if TYPE_CHECKING:
    from .point_blocks import PointBlock

# Tags that pydantic puts into error locations for discriminated unions; they are not keys of the data.
_UNION_TAGS = {"goto", "hold", "apex", "name", "aus", "eye", "teeth", "function-after", "tagged-union"}
# ... and of the appearance section's shapes and wrinkle patterns
_UNION_TAGS |= {"outline", "band", "blob", "lines", "radial", "fold", "strokes", "dimple", "bulge", "pits"}


@dataclass
class Document:
    """A parsed YAML file: plain ``data`` (fast C parse) and, on demand, the round-trip ``tree``
    with positions, which only a problem report needs."""

    path: Path
    data: Any
    text: str = ""
    _tree: Any = None
    #: field path -> the numeric block read by numpy there (``parse_document(arrays=...)``); the
    #: round-trip tree is then built from ``_tree_text``, the text with those blocks cut out.
    blocks: dict[tuple, "PointBlock"] = dataclass_field(default_factory=dict)
    _tree_text: str | None = None

    @property
    def tree(self) -> Any:
        """The round-trip tree, or an empty map where the round-trip parser fails on text the fast one
        took (the two disagree on a few corner cases, e.g. tabs inside keys): positions are then 1:1."""
        if self._tree is None:
            try:
                self._tree = _load(YAML(typ="rt"), self.text if self._tree_text is None else self._tree_text)
            except Exception:  # positions are a nicety: never let finding them fail the report
                self._tree = CommentedMap()
        return self._tree

    def locate(self, loc: Iterable[Any], at_key: bool = False) -> tuple[int, int, str]:
        """Best position and dotted field path for a location (a pydantic ``loc`` or our own tuple).

        Returns 1-based (line, col) of the deepest node that exists, and the field path; ``at_key``
        points at the last part's key rather than its value (for unknown or misspelt keys).
        """
        node = self.tree
        line, col = 1, 1
        parts: list[str] = []
        pending: list[str] = []
        loc = list(loc)
        for k, part in enumerate(loc):
            if part == "[key]":
                continue
            block = self.blocks.get(tuple(parts)) if self.blocks and not pending else None
            if block is not None:  # inside a numeric block: positions from its lines
                rest = [p for p in loc[k:] if p != "[key]"]
                line, col, _ = block.locate(tuple(rest))
                return line, col, ".".join(parts + [str(p) for p in rest])
            is_key = (k + 1 < len(loc) and loc[k + 1] == "[key]") or (at_key and k == len(loc) - 1)
            if isinstance(node, CommentedMap) and part in node:
                pos = node.lc.key(part) if is_key or not _has_value_pos(node, part) else node.lc.value(part)
                if pos and pos[0] is not None:  # ruamel keeps no position for some flow-style keys
                    line, col = pos[0] + 1, pos[1] + 1
                parts.append(str(part))
                node = node[part]
                continue
            if isinstance(node, CommentedSeq) and isinstance(part, int) and 0 <= part < len(node):
                pos = node.lc.item(part)
                if pos and pos[0] is not None:
                    line, col = pos[0] + 1, pos[1] + 1
                parts.append(str(part))
                node = node[part]
                continue
            if isinstance(part, str) and part in _UNION_TAGS:
                continue
            pending.append(str(part))
            node = None
        if self.blocks and not pending and tuple(parts) in self.blocks:
            line, col, _ = self.blocks[tuple(parts)].locate(())
        return line, col, ".".join(parts + pending)

    def problem(self, loc: Iterable[Any], message: str, at_key: bool = False) -> Problem:
        line, col, field = self.locate(loc, at_key)
        return Problem(str(self.path), line, col, field, message)


def _has_value_pos(node: CommentedMap, key: Any) -> bool:
    try:
        node.lc.value(key)
    except (KeyError, IndexError, TypeError):
        return False
    return True


def read_document(path: str | Path) -> Document:
    """Parse one YAML file. Raises DataError (located) for unreadable, oversized or malformed files."""
    return parse_document(read_text(path), path)


def read_text(path: str | Path) -> str:
    """A data file's text (UTF-8). Raises DataError for a missing, unreadable or oversized file.

    Only regular files are read (a FIFO or a device named ``*.yaml`` would hang or never end), and no
    more than the ``file_mb`` limit: the size is checked on the open file before anything is read.
    """
    path = Path(path)
    try:
        # O_NONBLOCK: opening a FIFO must not wait for a writer; a regular file ignores the flag.
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise DataError.single(path, "no such file") from None
    except OSError as exc:
        raise DataError.single(path, f"cannot read: {exc.strerror or exc}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise DataError.single(path, f"not a regular file ({_file_kind(info.st_mode)}); data files must be plain files")
        cap = limits().file_bytes
        if info.st_size > cap:
            raise DataError.single(path, f"file is {info.st_size / 2**20:.1f} MiB, over the limit {how_to_raise('file_mb', _mb_needed(info.st_size))}")
        with os.fdopen(os.dup(fd), "rb") as f:
            raw = f.read(cap + 1)
    except OSError as exc:
        raise DataError.single(path, f"cannot read: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
    if len(raw) > cap:  # grew while we read it
        raise DataError.single(path, f"file is over the size limit {how_to_raise('file_mb', _mb_needed(len(raw)))}")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise DataError.single(path, f"not UTF-8 text (byte {exc.start})", line) from None
    return text


def _mb_needed(size: int) -> float:
    return float(int(size / 2**20) + 1)


def _file_kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def parse_document(text: str, path: str | Path = "<string>", arrays: Iterable[tuple[str, ...]] = ()) -> Document:
    """Parse YAML text (``path`` only names it in errors). Raises a located DataError for bad YAML,
    text over the size limit, nesting deeper than the ``depth`` limit, keys that are not scalars, and
    binary values.

    ``arrays``: field paths (e.g. ``("lattice", "rows")``) whose rows of points, written one row per
    line, may come back as a read-only (n, m, 3) float64 array (:mod:`facs_engine.point_blocks`)
    instead of lists; the values are the ones YAML reads, and problems are located as before."""
    if len(text) > limits().file_bytes:
        raise DataError.single(path, f"text is over the size limit {how_to_raise('file_mb', _mb_needed(len(text)))}")
    if arrays:
        doc = _parse_with_blocks(text, Path(path), {tuple(a) for a in arrays})
        if doc is not None:
            return doc
    try:
        data = _load(_fast_yaml(), text)
    except RecursionError:
        raise DataError.single(path, f"nesting too deep to parse {how_to_raise('depth', limits().depth)}") from None
    except Exception:  # anything the fast parser refuses (or trips on): the round-trip parser reports it
        data = None  # re-parse below with the round-trip parser, whose message and position we report
    else:
        doc = Document(Path(path), data, text)
        _check_structure(doc)
        return doc
    yaml = YAML(typ="rt")
    try:
        tree = _load(yaml, text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        msg = " ".join(str(x) for x in (exc.context, exc.problem) if x) or "invalid YAML"
        raise DataError.single(path, f"invalid YAML: {msg}", line, col) from None
    except RecursionError:
        raise DataError.single(path, f"nesting too deep to parse {how_to_raise('depth', limits().depth)}") from None
    except TypeError as exc:
        if "unhashable" in str(exc):  # YAML's complex keys: `[1, 2]: x`, `{a: 1}: x`
            raise DataError.single(path, "a key must be a plain name or number, not a list or a map") from None
        raise DataError.single(path, f"invalid YAML: {exc}") from None
    except Exception as exc:  # the YAML library's own failures on odd input (e.g. !!omap on a scalar)
        raise DataError.single(path, f"invalid YAML: {type(exc).__name__}: {exc}".rstrip(": ")) from None
    doc = Document(Path(path), None, text, tree)
    _check_structure(doc, tree)
    doc.data = plain(tree)
    return doc


def _parse_with_blocks(text: str, path: Path, arrays: set[tuple[str, ...]]) -> Document | None:
    """The document with its numeric blocks at ``arrays`` read by numpy, or None where there are none
    or anything is unusual (a block elsewhere, in a string, too deep): the caller then parses it all."""
    from .point_blocks import cut_point_blocks  # numpy: only where a caller asks for arrays

    stub, found = cut_point_blocks(text, {a[-1] for a in arrays})
    if not found:
        return None
    try:
        data = _load(_fast_yaml(), stub)
    except Exception:
        return None  # the full parse reports it
    placed = _put_blocks(data, found, arrays)
    if placed is None:
        return None
    doc = Document(path, data, text, blocks=placed, _tree_text=stub)
    _check_structure(doc)
    return doc


def _put_blocks(data: Any, found: dict[str, "PointBlock"], arrays: set[tuple[str, ...]]) -> dict[tuple, "PointBlock"] | None:
    """Replace each placeholder in ``data`` by its block's array; field path -> block, or None unless
    every placeholder stands alone at one of ``arrays`` (a deep enough one for the depth limit)."""
    from .point_blocks import PLACEHOLDER

    placed: dict[tuple, PointBlock] = {}
    stack: list[tuple[Any, tuple]] = [(data, ())]
    budget = 200_000  # aliases can make the structure huge or endless: then the full parse refuses it
    while stack:
        node, loc = stack.pop()
        budget -= 1
        if budget < 0 or len(loc) > limits().depth:
            return None
        items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
        for k, v in items:
            if isinstance(v, (dict, list)):
                stack.append((v, loc + (k,)))
            elif isinstance(v, str) and PLACEHOLDER in v:
                block = found.get(v)
                where = loc + (k,)
                if block is None or where not in arrays or where in placed or len(where) + 2 >= limits().depth:
                    return None
                placed[where] = block
        if isinstance(node, dict) and any(isinstance(k, str) and PLACEHOLDER in k for k in node):
            return None
    if len(placed) != len(found):
        return None
    for where, block in placed.items():
        parent = data
        for part in where[:-1]:
            parent = parent[part]
        parent[where[-1]] = block.array
    return placed


_SCALARS = (str, int, float, bool, type(None))


def _check_structure(doc: Document, tree: Any = None) -> None:
    """Refuse nesting deeper than the ``depth`` limit, keys that are not scalars (YAML's complex keys
    ``[1, 2]: x``) and binary (``!!binary``) values: no model takes them, and they would reach code that
    expects names. Iterative, so a deep file cannot exhaust the stack here."""
    depth = limits().depth
    # YAML aliases share nodes, so a small file can stand for an exponential (or recursive) structure
    # ("billion laughs"); every model walks the expanded structure, so count it expanded.
    budget = max(200_000, 20 * len(doc.text))
    root = doc.data if tree is None else tree
    stack: list[tuple[Any, tuple]] = [(root, ())]
    while stack:
        node, loc = stack.pop()
        budget -= 1
        if budget < 0:
            raise DataError.single(doc.path, "the file expands to too many values (YAML aliases repeating or containing themselves)")
        if isinstance(node, (dict, list, tuple)) and len(loc) >= depth:
            if _contains_itself(root, loc):
                raise DataError.single(doc.path, "a YAML alias contains itself (a value that never ends)")
            # Never build the round-trip tree of a deep file (slow, and it recurses): locate on the text.
            line, col = _flow_depth_position(doc.text, depth)
            field = ".".join(str(p) for p in loc[:3]) + ".…"
            raise DataError.single(doc.path, f"nested deeper than {depth} levels {how_to_raise('depth', depth * 2)}", line, col, field)
        if isinstance(node, dict):
            for k, v in node.items():
                if not isinstance(k, _SCALARS):
                    raise DataError([doc.problem(loc, f"a key must be a plain name or number, not {_kind(k)}")])
                stack.append((v, loc + (k,)))
        elif isinstance(node, (list, tuple)):
            stack.extend((v, loc + (i,)) for i, v in enumerate(node))
        elif isinstance(node, (bytes, bytearray)):
            raise DataError([doc.problem(loc, "binary data (!!binary) is not a valid value here")])


def _contains_itself(root: Any, loc: tuple) -> bool:
    """Whether the path ``loc`` from ``root`` passes through the same container twice."""
    seen: set[int] = set()
    node = root
    for part in loc:
        if id(node) in seen:
            return True
        seen.add(id(node))
        node = node[part]
    return id(node) in seen


def _flow_depth_position(text: str, depth: int) -> tuple[int, int]:
    """1-based (line, col) of the first flow bracket nested deeper than ``depth`` (quotes are not
    parsed: a hint for the message, 1:1 when the nesting is in block style)."""
    level = 0
    for m in re.finditer(r"[\[\]{}]", text):
        level += 1 if m.group() in "[{" else -1
        if level > depth:
            line = text.count("\n", 0, m.start()) + 1
            return line, m.start() - (text.rfind("\n", 0, m.start()) + 1) + 1
    return 1, 1


def _kind(value: Any) -> str:
    if isinstance(value, (bytes, bytearray)):
        return "binary data"
    if isinstance(value, (tuple, list)):
        return "a list"
    if isinstance(value, dict):
        return "a map"
    return type(value).__name__


def _load(yaml: YAML, text: str) -> Any:
    """``yaml.load(text)`` with the parser's warnings (a reused anchor, YAML 1.1 quirks) kept from the
    user: YAML allows what they warn of, and the data's own checks follow."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return yaml.load(text)


def _fast_yaml() -> YAML:
    try:
        return YAML(typ="safe", pure=False)  # libyaml through ruamel.yaml.clib when installed
    except Exception:  # pragma: no cover
        return YAML(typ="safe", pure=True)


def plain(node: Any) -> Any:
    """The round-trip tree as plain dicts, lists and scalars."""
    if isinstance(node, dict):
        return {k: plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [plain(v) for v in node]
    return node


def validate(doc: Document, model: type[BaseModel]) -> BaseModel:
    """Validate a document against a model; every pydantic error becomes a located Problem.

    Numbers are checked first: a boolean where the model wants a number (pydantic would take ``true``
    as 1), and any number beyond ``MAX_MAGNITUDE`` (cm, degrees, seconds: nothing real comes close,
    and such values overflow the float32 geometry)."""
    huge, has_bool = _scan_numbers(doc.data)
    bad = [doc.problem(loc, f"{v:g} is beyond ±{MAX_MAGNITUDE:g}, the largest magnitude a data file may hold") for loc, v in huge]
    if has_bool:  # the model-guided walk only where a boolean could be misread (most files hold none)
        bad += [doc.problem(loc, f"a number is expected, not the boolean {str(v).lower()}") for loc, v in booleans_for_numbers(model, doc.data, ())]
    if bad:
        raise DataError(bad)
    try:
        return model.model_validate(doc.data)
    except ValidationError as exc:
        raise DataError(
            [doc.problem(e["loc"], _message(e, model), at_key=e["type"] == "extra_forbidden") for e in exc.errors()]
        ) from None


#: The largest magnitude of any number in a data file (cm, degrees, seconds, counts).
MAX_MAGNITUDE = 1e6


def _scan_numbers(data: Any) -> tuple[list[tuple[tuple, float]], bool]:
    """One pass over ``data``: (loc, value) of every number whose magnitude exceeds MAX_MAGNITUDE (NaN
    and inf are left to the models, which refuse them as not finite), and whether any boolean occurs."""
    huge: list[tuple[tuple, float]] = []
    has_bool = False
    stack: list[tuple[Any, tuple]] = [(data, ())]
    while stack:
        node, loc = stack.pop()
        if isinstance(node, dict):
            stack.extend((v, loc + (k,)) for k, v in node.items())
        elif isinstance(node, list):
            if node and all(type(x) is float for x in node):  # a point or a row of numbers: no descent
                if any(abs(x) > MAX_MAGNITUDE and abs(x) != float("inf") for x in node):
                    huge += [(loc + (i,), x) for i, x in enumerate(node) if abs(x) > MAX_MAGNITUDE and abs(x) != float("inf")]
                continue
            stack.extend((v, loc + (i,)) for i, v in enumerate(node))
        elif isinstance(node, bool):
            has_bool = True
        elif isinstance(node, (int, float)) and abs(node) > MAX_MAGNITUDE and abs(node) != float("inf"):
            huge.append((loc, float(node)))
        elif hasattr(node, "__array_interface__"):  # a numeric block (parse_document's arrays)
            import numpy as np

            big = np.argwhere((np.abs(node) > MAX_MAGNITUDE) & np.isfinite(node))
            huge += [(loc + tuple(int(i) for i in at), float(node[tuple(at)])) for at in big]
    return huge, has_bool


def booleans_for_numbers(annotation: Any, value: Any, loc: tuple) -> Iterable[tuple[tuple, bool]]:
    """(loc, value) of every boolean in ``value`` that stands where ``annotation`` wants an int or a float."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is Annotated:
        yield from booleans_for_numbers(args[0], value, loc)
    elif isinstance(annotation, type) and issubclass(annotation, BaseModel):
        if isinstance(value, dict):
            for name, field in annotation.model_fields.items():
                key = field.alias or name
                if key in value:
                    yield from booleans_for_numbers(field.annotation, value[key], loc + (key,))
    elif origin in (typing.Union, types.UnionType):
        if isinstance(value, bool):
            if bool not in args and any(a in (int, float) for a in args):
                yield loc, value
        elif isinstance(value, dict):
            # A union of models (a timeline segment): check against the members that take every key.
            for member in args:
                inner = typing.get_args(member)[0] if typing.get_origin(member) is Annotated else member
                if isinstance(inner, type) and issubclass(inner, BaseModel) and set(value) <= set(inner.model_fields):
                    yield from booleans_for_numbers(inner, value, loc)
                    break
                if typing.get_origin(inner) is dict:
                    yield from booleans_for_numbers(inner, value, loc)
                    break
    elif isinstance(value, bool):
        if annotation in (int, float):
            yield loc, value
    elif origin in (list, tuple) and isinstance(value, list):
        for k, item in enumerate(value):
            if origin is list or (len(args) == 2 and args[1] is Ellipsis):
                item_type = args[0] if args else Any
            else:
                item_type = args[k] if k < len(args) else Any
            yield from booleans_for_numbers(item_type, item, loc + (k,))
    elif origin is dict and isinstance(value, dict) and len(args) == 2:
        for key, item in value.items():
            yield from booleans_for_numbers(args[1], item, loc + (key,))


def _message(err: dict[str, Any], model: type[BaseModel]) -> str:
    msg = err["msg"]
    for prefix in ("Value error, ", "Assertion failed, "):
        if msg.startswith(prefix):
            msg = msg[len(prefix):]
    if err["type"] == "extra_forbidden":
        from .suggest import did_you_mean

        key = str(err["loc"][-1]) if err["loc"] else ""
        close = did_you_mean(key, _field_names(model))
        msg = "unknown field (not part of the schema)" + (close if "did you mean" in close else "")
    return msg


@functools.cache
def _field_names(model: type[BaseModel]) -> frozenset[str]:
    """Every property name anywhere in a model's schema (for 'did you mean' on unknown keys)."""
    names: set[str] = set()

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            props = node.get("properties")
            if isinstance(props, dict):
                names.update(props)
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(model.model_json_schema())
    return frozenset(names)
