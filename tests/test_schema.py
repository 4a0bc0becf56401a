"""The committed JSON Schemas (schema/) are what the models generate: run `facs-engine schema` to refresh."""

from pathlib import Path

from facs_engine.schema import schemas

SCHEMA_DIR = Path(__file__).resolve().parent.parent / "schema"


def test_committed_schemas_are_current():
    generated = schemas()
    committed = {p.name: p.read_text() for p in SCHEMA_DIR.glob("*.schema.json")}
    assert set(committed) == set(generated), "run: facs-engine schema --out schema"
    for name, text in generated.items():
        assert committed[name] == text, f"schema/{name} is stale: run facs-engine schema --out schema"


def test_schemas_forbid_unknown_keys():
    import json

    face = json.loads(schemas()["face.schema.json"])
    assert face["additionalProperties"] is False
    assert face["$defs"]["Muscle"]["additionalProperties"] is False
