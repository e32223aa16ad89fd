"""One-line reason why a pipeline config fails its JSON schema (src/dcfpb/data/config.schema.yaml).

jsonschema's own message ends with the whole schema and instance (hundreds of lines); the
workflow reports this line instead, e.g. ``unknown top-level config key 'spectrum'; allowed
top-level keys: model, ground_motions, ...`` or ``config key model.T0_c: -300 is less than or equal
to the minimum of -273.15``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

MAX_CHARS = 400
"""Longest reason printed; a longer one (a big instance in the message) is cut."""


def _keys(path) -> str:
    return ".".join(str(p) for p in path)


RENAMED: dict[str, str] = {
    "ingest": "ground_motions",
    "chapter2": "dependency",
    "dependency.dependency": "dependency.study",
}
"""Config keys of earlier versions (dotted) -> their name now, so an old config is told what to write."""


def _nearest(key, allowed, where: str = "") -> str:
    """`` (did you mean 'x'?)`` for the allowed key closest to a mistyped one, else ``""``."""
    import difflib

    old = f"{where}.{key}" if where else str(key)
    if old in RENAMED:
        return f" (renamed {RENAMED[old]!r})"

    close = difflib.get_close_matches(str(key), [str(a) for a in allowed], n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def non_finite_key(config: Any, where: str = "") -> str | None:
    """The dotted key of the first NaN or infinite number in a config (None: every number is finite).

    JSON schema's ``minimum``/``maximum`` let NaN through (every comparison with it is false).
    """
    import math

    if isinstance(config, float) and not math.isfinite(config):
        return where or "."
    items = config.items() if isinstance(config, Mapping) else enumerate(config) if isinstance(config, list) else ()
    for key, value in items:
        found = non_finite_key(value, f"{where}.{key}" if where else str(key))
        if found:
            return found
    return None


def error_line(error) -> str:
    """One line for a ``jsonschema.ValidationError`` (unknown keys listed with the allowed ones)."""
    where = _keys(error.absolute_path)
    if error.validator == "additionalProperties" and isinstance(error.instance, Mapping):
        allowed = list(error.schema.get("properties", {}))
        unknown = [k for k in error.instance if k not in allowed]
        if unknown and error.schema.get("additionalProperties") is False:
            names = ", ".join(repr(k) + _nearest(k, allowed, where) for k in unknown)
            plural = "s" if len(unknown) > 1 else ""
            if not where:
                return f"unknown top-level config key{plural} {names}; allowed top-level keys: {', '.join(allowed)}"
            return f"config key {where}: unknown key{plural} {names}; allowed keys: {', '.join(allowed)}"
    message = " ".join(error.message.split())
    if len(message) > MAX_CHARS:
        message = message[:MAX_CHARS] + " ..."
    return f"config key {where}: {message}" if where else f"config: {message}"


def config_error_line(config: Mapping[str, Any], schema_path: str | os.PathLike | Mapping) -> str | None:
    """One line naming the config key that fails the schema at ``schema_path`` (or the schema
    mapping itself) and why; None if valid."""
    import jsonschema
    import yaml

    schema = (
        schema_path
        if isinstance(schema_path, Mapping)
        else yaml.safe_load(Path(schema_path).read_text(encoding="utf-8"))
    )
    validator = jsonschema.validators.validator_for(schema)(schema)
    best = jsonschema.exceptions.best_match(validator.iter_errors(config))
    return None if best is None else error_line(best)
