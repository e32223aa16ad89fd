"""config/README.md from the pipeline config schema: every key with its type, default, unit and meaning.

    python -m dcfpb.audit.config_docs > config/README.md

tests/test_config_docs.py regenerates the page and compares it with the committed file, so a key,
default or description changed in src/dcfpb/data/config.schema.yaml shows up as a change of the page.
"""

from __future__ import annotations

import json
import re
import sys
from typing import Any

from .config_schema import load_schema

INTRO = """# Configuration

`config/config.yaml` is the thesis study; `config/test.yaml` is the tiny CI configuration, merged on
top of it (`snakemake --cores 2 --configfile config/test.yaml`: nested sections are updated key by
key, lists are replaced). Your own study: copy `config/test.yaml` to a new file, change what you
need, pass it with `--configfile`.

Every section is validated against `src/dcfpb/data/config.schema.yaml` before any rule runs; a bad
value stops the workflow with one line naming the key. The schema is the only home of the defaults
(the thesis study): validation fills in every key it defaults, and `config/config.yaml` sets only what
it cannot default. A rule reads only the sections it declares (`params: cfg=config_subset(...)`), so
editing one section reruns exactly the rules that read it.

This page is generated from the schema (`python -m dcfpb.audit.config_docs > config/README.md`;
`tests/test_config_docs.py` fails when the two disagree). Default "required": the schema asks for it
and `config/config.yaml` gives it; "—": no default, absent means the stage's own behaviour. Unit "1":
dimensionless or a count.
"""

# key suffix -> unit, longest first (the project's naming convention: units end the name)
_SUFFIX_UNITS = (
    ("_mm_s", "mm/s"),
    ("_m_s", "m/s"),
    ("_mpa", "MPa"),
    ("_mm", "mm"),
    ("_pct", "%"),
    ("_c", "degC"),
    ("_s", "s"),
    ("_g", "g"),
)
_UNIT_IN_TEXT = re.compile(r"\((mm/s|mm|s|MPa|degC|m/s|km|g|1|%)\)\s*$")


def resolve_ref(node: dict, defs: dict) -> dict:
    """``node`` merged over the ``$defs`` entry its ``$ref`` names (the node's own keys win)."""
    ref = node.get("$ref")
    if not ref:
        return node
    base = resolve_ref(defs[ref.rsplit("/", 1)[-1]], defs)
    return {**base, **{k: v for k, v in node.items() if k != "$ref"}}


def _type(node: dict, defs: dict) -> str:
    if "oneOf" in node:
        return " or ".join(dict.fromkeys(_type(resolve_ref(n, defs), defs) for n in node["oneOf"]))
    t = node.get("type")
    if "enum" in node:
        return " / ".join(json.dumps(e) for e in node["enum"])
    if t == "array":
        item = resolve_ref(node.get("items", {}), defs)
        return f"list of {_type(item, defs)}" if item else "list"
    if isinstance(t, list):
        return " or ".join(t)
    return t or "any"


def _unit(key: str, node: dict) -> str:
    m = _UNIT_IN_TEXT.search(str(node.get("description", "")))
    if m:
        return m.group(1)
    for suffix, unit in _SUFFIX_UNITS:
        if key.endswith(suffix):
            return unit
    if key.startswith("mu") or key.endswith("_ratio") or key.endswith("_fraction"):
        return "1"  # friction coefficients and ratios
    return ""


def _default(key: str, node: dict, required: set[str]) -> str:
    if "default" in node:
        return f"`{json.dumps(node['default'])}`"
    return "required" if key in required else "—"


def _cell(text: Any) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def _rows(node: dict, defs: dict, prefix: str = "") -> list[str]:
    out = []
    required = set(node.get("required", []))
    for key, sub in node.get("properties", {}).items():
        full = resolve_ref(sub, defs)
        name = f"{prefix}{key}"
        out.append(
            f"| `{name}` | {_cell(_type(full, defs))} | {_default(key, sub, required)} | {_unit(key, full)} "
            f"| {_cell(full.get('description', ''))} |"
        )
        if full.get("type") == "object" and "properties" in full and not sub.get("$ref"):
            out.extend(_rows(full, defs, f"{name}."))
    return out


def markdown(schema: dict | None = None) -> str:
    """config/README.md: one table per section, one row per key (nested keys dotted)."""
    schema = load_schema() if schema is None else schema
    defs = schema.get("$defs", {})
    lines = [INTRO, "## Sections", ""]
    for section, sub in schema["properties"].items():
        node = resolve_ref(sub, defs)
        lines += [f"### `{section}`", "", _cell(node.get("description", "")), ""]
        lines += ["| Key | Type | Default | Unit | Meaning |", "|---|---|---|---|---|", *_rows(node, defs), ""]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    sys.stdout.write(markdown())
    return 0


if __name__ == "__main__":
    sys.exit(main())
