"""The pipeline config schema (package data ``dcfpb/data/config.schema.yaml``): the one home of every default.

The workflow validates its config against this file with Snakemake's ``validate(config, schema)``
(``schema_path()``), which fills in each missing key that has a ``default``.  Code outside the workflow
(the ``dcfpb gm`` commands, the library's own defaults for a section) fills defaults the same way
through :func:`fill_defaults`, so a default is written once, in the schema.  Being package data, the
schema comes with an installed wheel; nothing reads it before it is first needed.
"""

from __future__ import annotations

import copy
import functools
from importlib import resources
from pathlib import Path

SCHEMA_NAME = "config.schema.yaml"
SCHEMA_DISPLAY = "src/dcfpb/data/config.schema.yaml"  # where a reader of the repository finds it


def schema_path() -> Path:
    """The schema file of this installation (the repository's in an editable install, the wheel's else)."""
    return Path(str(resources.files("dcfpb").joinpath("data", SCHEMA_NAME)))


@functools.lru_cache(maxsize=1)
def _schema_text() -> str:
    path = schema_path()
    if not path.is_file():
        raise FileNotFoundError(f"config schema {path} not found; expected the package data of dcfpb")
    return path.read_text(encoding="utf-8")


@functools.lru_cache(maxsize=1)
def _parsed_schema() -> dict:
    import yaml

    # libyaml's loader where PyYAML has it: the pure-Python one takes ~0.2 s, paid by every job
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml.load(_schema_text(), Loader=loader)  # noqa: S506 - a safe loader


def load_schema() -> dict:
    """A fresh copy of the pipeline config schema (a dict; callers may change it)."""
    return copy.deepcopy(_parsed_schema())


def _filling_validator(schema: dict):
    """Draft 2020-12 validator that sets each absent property's ``default`` (Snakemake's ``set_default``)."""
    from jsonschema import Draft202012Validator, validators

    check_properties = Draft202012Validator.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, subschema):
        if isinstance(instance, dict):
            for name, sub in properties.items():
                if isinstance(sub, dict) and "default" in sub:
                    instance.setdefault(name, copy.deepcopy(sub["default"]))
        yield from check_properties(validator, properties, instance, subschema)

    return validators.extend(Draft202012Validator, {"properties": set_defaults})(schema)


def section_schema(section: str) -> dict:
    """The schema of a config holding only section ``section`` (with the ``$defs`` its ``$ref``s name)."""
    schema = load_schema()
    if section not in schema["properties"]:
        raise KeyError(f"config section {section!r} is not in {SCHEMA_NAME}")
    return {"$defs": schema.get("$defs", {}), "type": "object", "properties": {section: schema["properties"][section]}}


def fill_defaults(section: str, values: dict | None) -> dict:
    """``values`` of config section ``section`` with the schema defaults filled in (a new dict).

    ValueError names the first key that does not match the schema.
    """
    instance = {section: copy.deepcopy(dict(values or {}))}
    error = next(iter(_filling_validator(section_schema(section)).iter_errors(instance)), None)
    if error is not None:
        where = ".".join(str(p) for p in error.absolute_path) or section
        raise ValueError(f"config {where}: {' '.join(error.message.split())}")
    return instance[section]


def defaults_of(path: str) -> dict:
    """The ``default`` of each property of the object at dotted ``path`` (e.g. ``"diagnosis.baseline"``)."""
    node = load_schema()
    for key in path.split("."):
        try:
            node = node["properties"][key]
        except KeyError:
            raise KeyError(f"config {path!r} is not an object of {SCHEMA_NAME}") from None
    return {k: copy.deepcopy(v["default"]) for k, v in node.get("properties", {}).items() if "default" in v}
