"""Reading data files: hostile files are refused with one located line, fast, never by a traceback."""

from __future__ import annotations

import os
import threading
import time

import pytest

from facs_engine.errors import DataError, FacsError
from facs_engine.limits import limits, override, with_settings
from facs_engine.models.action_unit import ActionUnit
from facs_engine.models.expression import Expression, Timeline
from facs_engine.yamlio import parse_document, read_document, validate

AU = "schema_version: 1\nau: 12\nname: Lip Corner Puller\n"


def refused(text: str, model=ActionUnit) -> str:
    with pytest.raises(DataError) as info:
        validate(parse_document(text, "f.yaml"), model)
    assert len(str(info.value).splitlines()) >= 1
    return str(info.value)


def test_a_fifo_is_refused_without_waiting_for_a_writer(tmp_path):
    fifo = tmp_path / "f.yaml"
    os.mkfifo(fifo)
    result: list[BaseException] = []
    t = threading.Thread(target=lambda: result.append(_raises(read_document, fifo)), daemon=True)
    t.start()
    t.join(5)
    assert not t.is_alive(), "reading a FIFO hung"
    assert "not a regular file (a FIFO)" in str(result[0])


def test_a_link_to_a_device_is_refused(tmp_path):
    link = tmp_path / "zero.yaml"
    link.symlink_to("/dev/zero")
    assert "not a regular file (a character device)" in str(_raises(read_document, link))


def test_a_folder_is_refused(tmp_path):
    (tmp_path / "d.yaml").mkdir()
    assert "not a regular file (a folder)" in str(_raises(read_document, tmp_path / "d.yaml"))


def test_an_oversized_file_is_refused_before_it_is_read(tmp_path):
    big = tmp_path / "big.yaml"
    with open(big, "wb") as f:
        f.truncate(int(limits().file_bytes) + 10)  # sparse: costs no disk
    t0 = time.perf_counter()
    msg = str(_raises(read_document, big))
    assert time.perf_counter() - t0 < 1.0
    assert "over the limit" in msg and "--limit file_mb=" in msg


def test_the_size_limit_can_be_raised_and_lowered(tmp_path):
    p = tmp_path / "au.yaml"
    p.write_text(AU + "description: '" + "x" * 3000 + "'\n")
    read_document(p)
    with override(file_mb=0.001):
        assert "--limit file_mb=1" in str(_raises(read_document, p))
    read_document(p)


def test_limits_parse_and_refuse_bad_settings():
    assert with_settings(limits(), "frames=10, file_mb=1.5").frames == 10
    for bad in ("frames", "nope=3", "frames=abc", "frames=0", "file_mb=nan", "file_mb=inf"):
        with pytest.raises(FacsError):
            with_settings(limits(), bad)


def test_not_utf8_is_located(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_bytes(b"schema_version: 1\nname: \xff\n")
    assert str(_raises(read_document, p)).startswith(f"{p}:2:1: not UTF-8")


@pytest.mark.parametrize(
    "text, expected",
    [
        ("[[1, 2, 3]]: 11\n", "a key must be a plain name or number"),
        ("{rows: [0, 1]}: x\n", "a key must be a plain name or number"),
        ("? !!binary aGVsbG8=\n: 3\n", "not binary data"),
        ("schema_version: 1\nau: 12\nname: !!binary aGVsbG8=\n", "binary data"),
        ("a: " + "[" * 300 + "]" * 300 + "\n", "nest"),
        ("a: " + "[" * 5000 + "]" * 5000 + "\n", "nest"),
    ],
)
def test_structures_no_model_takes_are_refused(text, expected):
    assert expected in refused(text)


def test_booleans_are_not_numbers():
    assert refused("schema_version: 1\nau: true\nname: x\n").startswith("f.yaml:2:5: au: a number is expected")
    assert "muscles.m: a number" in refused(AU + "muscles: {m: true}\n")
    msg = refused("schema_version: 1\ntimeline: t\nsegments:\n  - {to: {AU1: C}, over: true}\n", Timeline)
    assert "segments.0.over: a number is expected" in msg


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf"])
def test_numbers_must_be_finite(value):
    assert "finite" in refused(AU + f"rotations: {{jaw: {value}}}\n")


@pytest.mark.parametrize(
    "text, model",
    [("schema_version: 1\nau\t: 12\nname: x\n", ActionUnit), ("schema_version: 1\nau\tx: 12\nname: x\n", ActionUnit),
     ("schema_version: 1\nexpression: e\naus: {AU1\t: C}\n", Expression),
     ("schema_version: 1\nexpression: e\naus: {\"AU\t1\": C}\n", Expression)],
)
def test_a_tab_inside_a_key_is_accepted_or_refused_cleanly(text, model):
    try:
        validate(parse_document(text, "f.yaml"), model)
    except DataError as exc:
        assert str(exc).startswith("f.yaml:")


def test_a_valid_file_still_reads():
    validate(parse_document(AU + "muscles: {zygomaticus_major: -0.2}\n", "f.yaml"), ActionUnit)


def _raises(fn, *args) -> BaseException:
    try:
        fn(*args)
    except DataError as exc:
        return exc
    raise AssertionError("no DataError")


@pytest.mark.parametrize(
    "text",
    [
        "a: &a [*a]\n",  # a list that contains itself
        "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n"
        + "".join(f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n" for p, c in zip("abcdefgh", "bcdefghi")),
    ],
)
def test_alias_bombs_are_refused_fast(text):
    t0 = time.perf_counter()
    assert any(m in refused(text) for m in ("too many values", "contains itself"))
    assert time.perf_counter() - t0 < 2.0


@pytest.mark.parametrize("value", ["1e308", "-1e7", "99999999999999999999999"])
def test_numbers_beyond_any_real_size_are_refused(value):
    assert "beyond ±1e+06" in refused(AU + f"translations: {{head_forward: {value}}}\n")


def test_flow_style_keys_without_positions_are_still_located():
    assert refused("schema_version: 1\nau: 61\nname: x\ntranslations: {a: 1}\n").startswith("f.yaml:4:")


def test_the_same_au_twice_is_refused():
    msg = refused("schema_version: 1\nexpression: e\naus: {AU12: A, 12: E}\n", Expression)
    assert "'AU12' and 12 name the same AU AU12" in msg
    refused("schema_version: 1\ntimeline: t\nsegments:\n  - {to: {L12: A, L12C: E}, over: 1}\n", Timeline)


@pytest.mark.parametrize("segment, expected", [
    ("{hold: 1e308}", "beyond"),
    ("{to: smile, over: .inf}", "finite"),
    ("{hold: 416666}", "longer than a segment may be"),
    ("{event: {AU1: C}, onset: 1, apex: 1e9, offset: 1}", "beyond"),
    ("{event: {AU1: C}, onset: 1, apex: 9e5, offset: 1}", "longer than a segment may be"),
    ("{hold: 3000}", "frames"),
])
def test_timelines_are_bounded_before_planning(segment, expected):
    text = f"schema_version: 1\ntimeline: t\nfps: 60\nsegments:\n  - {segment}\n"
    t0 = time.perf_counter()
    assert expected in refused(text, Timeline)
    assert time.perf_counter() - t0 < 1.0


def test_a_raised_frame_limit_admits_a_long_timeline():
    text = "schema_version: 1\ntimeline: t\nfps: 60\nsegments:\n  - {hold: 3000}\n"
    with override(frames=200_000):
        validate(parse_document(text, "f.yaml"), Timeline)


def test_based_on_is_resolved_in_linear_time(tmp_path):
    # 40 expressions, each built on the next one twice: exponential for a naive walk.
    for k in range(40):
        bases = f"[e{k + 1}, e{k + 1}]" if k < 39 else "[]"
        (tmp_path / f"e{k}.yaml").write_text(f"schema_version: 1\nexpression: e{k}\nbased_on: {bases}\naus: {{AU{1 + k % 2}: 0.{k % 9 + 1}}}\n")
    from facs_engine.library import Library

    t0 = time.perf_counter()
    lib = Library.load([tmp_path])
    assert lib.expression_aus("e0")
    assert time.perf_counter() - t0 < 5.0


def test_a_long_based_on_chain_is_refused_without_recursion(tmp_path):
    n = 1000
    for k in range(n):
        bases = f"[c{k + 1}]" if k < n - 1 else "[]"
        (tmp_path / f"c{k}.yaml").write_text(f"schema_version: 1\nexpression: c{k}\nbased_on: {bases}\n")
    from facs_engine.library import Library

    with pytest.raises(DataError) as info:
        Library.load([tmp_path])
    assert "built on one another" in str(info.value) and "--limit based_on=" in str(info.value)
    with override(based_on=2000):
        lib = Library.load([tmp_path])
        assert lib.expression_aus("c0") == {}


def test_cycles_are_reported_once(tmp_path):
    for a, b in (("x", "y"), ("y", "z"), ("z", "x")):
        (tmp_path / f"{a}.yaml").write_text(f"schema_version: 1\nexpression: {a}\nbased_on: [{b}]\n")
    from facs_engine.library import Library

    with pytest.raises(DataError) as info:
        Library.load([tmp_path])
    assert str(info.value).count("reference cycle") == 1


@pytest.mark.parametrize("text", [
    "schema_version: 1\nau: 12\nname: x\ndescription: &x [1]\nname2: &x [2]\n",  # a reused anchor: YAML allows it
    "schema_version: 1\nau: 12\nname: !!omap x\n",  # ruamel trips on !!omap over a scalar
    "schema_version: 1\nau: 12\nname: !!set x\n",
])
def test_odd_yaml_is_refused_or_accepted_without_warnings(text):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            validate(parse_document(text, "f.yaml"), ActionUnit)
        except DataError as exc:
            assert str(exc).startswith("f.yaml:")
