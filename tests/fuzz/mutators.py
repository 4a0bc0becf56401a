"""Deterministic mutations of YAML data files for the loader fuzz tests (a seed picks every choice).

Each mutation is one a hostile or careless user could make: a scalar replaced by an extreme or
ill-typed value, a key turned complex, lines dropped, doubled, swapped or re-indented, bytes inserted,
the file truncated, aliases and deep nesting added.
"""

from __future__ import annotations

import random
import re

HOSTILE_SCALARS = [
    ".inf", "-.inf", ".nan", "1e308", "-1e308", "1e-320", "99999999999999999999999", "-1", "0", "-0.0",
    "true", "false", "null", "~", "''", "'\t'", "0x1F", "0o17", "1_000", "2001-12-14", "12:30:00",
    "[12]", "{a: 1}", "[]", "{}", "!!binary aGVsbG8=", "!!set {a, b}", "!!omap [{a: 1}]", "&x [*x]",
    "AU12", "L12C", "R99", "AU0", "E", "F", "'#ffffff'", "\"\\u0000\"", "'é'", "-", "|\n  block",
    "[" * 80 + "]" * 80, "{a: " * 70 + "1" + "}" * 70, "x" * 5000, "416666", "1e9", "3.5", "-3.5",
]
HOSTILE_KEYS = ["[[1, 2, 3]]", "{rows: [0, 1]}", "!!binary aGVsbG8=", "a\tb", "? [1]", "12", "AU12", "true", "null", "\"'\""]

_SCALAR = re.compile(r"(?<=[:\[,\-] )([^\s,\[\]{}#][^,\[\]{}#\n]*?)(?=\s*(?:[,\]}\n]|$))")


def mutate(text: str, rng: random.Random, rounds: int | None = None) -> str:
    """``text`` with 1-3 random mutations (``rounds`` to fix the count)."""
    for _ in range(rounds if rounds is not None else rng.randint(1, 3)):
        text = rng.choice(_MUTATIONS)(text, rng)
    return text


def _replace_scalar(text: str, rng: random.Random) -> str:
    spans = [m.span(1) for m in _SCALAR.finditer(text)]
    if not spans:
        return text
    a, b = rng.choice(spans)
    return text[:a] + rng.choice(HOSTILE_SCALARS) + text[b:]


def _replace_key(text: str, rng: random.Random) -> str:
    keys = [m.span(1) for m in re.finditer(r"^\s*(?:- )?([A-Za-z_][\w.]*)\s*:", text, re.M)]
    if not keys:
        return text
    a, b = rng.choice(keys)
    return text[:a] + rng.choice(HOSTILE_KEYS) + text[b:]


def _lines(text: str, rng: random.Random) -> str:
    lines = text.split("\n")
    if len(lines) < 2:
        return text
    k = rng.randrange(len(lines))
    op = rng.randrange(5)
    if op == 0:
        del lines[k]
    elif op == 1:
        lines.insert(k, lines[k])
    elif op == 2:
        j = rng.randrange(len(lines))
        lines[k], lines[j] = lines[j], lines[k]
    elif op == 3:
        lines[k] = " " * rng.choice([1, 2, 4, 8]) + lines[k]
    else:
        lines[k] = lines[k].lstrip()
    return "\n".join(lines)


def _bytes(text: str, rng: random.Random) -> str:
    k = rng.randrange(len(text) + 1)
    junk = rng.choice(["\t", "\x00", "\ufeff", ":", "- ", "&a ", "*a", "!", "%", "@", "`", "'", '"', "{", "[", "\r", "\x85"])
    return text[:k] + junk + text[k:]


def _truncate(text: str, rng: random.Random) -> str:
    return text[: rng.randrange(len(text) + 1)]


def _add_field(text: str, rng: random.Random) -> str:
    key = rng.choice(["based_on", "aus", "muscles", "rotations", "translations", "segments", "fps", "start",
                      "subdivision", "landmarks", "au", "expression", "timeline", "face", "schema_version"])
    return text.rstrip("\n") + f"\n{key}: {rng.choice(HOSTILE_SCALARS)}\n"


_MUTATIONS = [_replace_scalar, _replace_scalar, _replace_scalar, _replace_key, _lines, _bytes, _truncate, _add_field]
