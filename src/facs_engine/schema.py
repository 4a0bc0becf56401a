"""JSON Schemas of the data files (for editors and other tools), generated from the pydantic models."""

from __future__ import annotations

import json
from pathlib import Path

from .atomic import write_atomic
from .library import KIND_KEYS
from .models.lighting import Lighting

#: Schemas of data files the library does not load (presets read by their own loaders).
OTHER_SCHEMAS = {"lighting": Lighting}


def schemas() -> dict[str, str]:
    """File name -> JSON text of each data-file schema."""
    out = {}
    for kind, model in {**KIND_KEYS, **OTHER_SCHEMAS}.items():
        schema = model.model_json_schema()
        schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
        schema["$id"] = f"https://facs-engine.invalid/schema/{kind}.schema.json"
        out[f"{kind}.schema.json"] = json.dumps(schema, indent=2, sort_keys=True) + "\n"
    return out


def write_schemas(folder: str | Path) -> list[Path]:
    """Write every schema into ``folder``; returns the paths written."""
    from .output_paths import check_output_folder

    folder = check_output_folder(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in schemas().items():
        path = folder / name
        write_atomic(path, text.encode("utf-8"))
        written.append(path)
    return written
