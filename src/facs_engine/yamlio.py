"""Read YAML data files keeping positions, so every problem is reported at its file:line:col."""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from pydantic import BaseModel, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError, YAMLError

from .errors import DataError, Problem

# Tags that pydantic puts into error locations for discriminated unions; they are not keys of the data.
_UNION_TAGS = {"goto", "hold", "apex", "name", "aus", "eye", "teeth", "function-after", "tagged-union"}
# ... and of the appearance section's shapes and wrinkle patterns
_UNION_TAGS |= {"outline", "band", "blob", "lines", "radial", "fold", "dimple", "bulge", "pits"}


@dataclass
class Document:
    """A parsed YAML file: plain ``data`` (fast C parse) and, on demand, the round-trip ``tree``
    with positions, which only a problem report needs."""

    path: Path
    data: Any
    text: str = ""
    _tree: Any = None

    @property
    def tree(self) -> Any:
        if self._tree is None:
            self._tree = YAML(typ="rt").load(self.text)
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
            is_key = (k + 1 < len(loc) and loc[k + 1] == "[key]") or (at_key and k == len(loc) - 1)
            if isinstance(node, CommentedMap) and part in node:
                pos = node.lc.key(part) if is_key or not _has_value_pos(node, part) else node.lc.value(part)
                line, col = pos[0] + 1, pos[1] + 1
                parts.append(str(part))
                node = node[part]
                continue
            if isinstance(node, CommentedSeq) and isinstance(part, int) and 0 <= part < len(node):
                pos = node.lc.item(part)
                line, col = pos[0] + 1, pos[1] + 1
                parts.append(str(part))
                node = node[part]
                continue
            if isinstance(part, str) and part in _UNION_TAGS:
                continue
            pending.append(str(part))
            node = None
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
    """Parse one YAML file. Raises DataError (located) for unreadable or malformed files."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataError.single(path, "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError.single(path, f"cannot read: {exc}") from None
    return parse_document(text, path)


def parse_document(text: str, path: str | Path = "<string>") -> Document:
    """Parse YAML text (``path`` only names it in errors). Raises a located DataError for bad YAML."""
    try:
        data = _fast_yaml().load(text)
    except YAMLError:
        data = None  # re-parse below with the round-trip parser, whose message and position we report
    else:
        return Document(Path(path), data, text)
    yaml = YAML(typ="rt")
    try:
        tree = yaml.load(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        msg = " ".join(str(x) for x in (exc.context, exc.problem) if x) or "invalid YAML"
        raise DataError.single(path, f"invalid YAML: {msg}", line, col) from None
    except YAMLError as exc:
        raise DataError.single(path, f"invalid YAML: {exc}") from None
    return Document(Path(path), plain(tree), text, tree)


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
    """Validate a document against a model; every pydantic error becomes a located Problem."""
    try:
        return model.model_validate(doc.data)
    except ValidationError as exc:
        raise DataError(
            [doc.problem(e["loc"], _message(e, model), at_key=e["type"] == "extra_forbidden") for e in exc.errors()]
        ) from None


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
