"""The config schema is the one home of the defaults: config/config.yaml repeats none of them, and the
library fills a section the way the workflow's validation does."""

import json
from pathlib import Path

import yaml

from dcfpb.audit.config_docs import resolve_ref
from dcfpb.audit.config_schema import fill_defaults, load_schema
from dcfpb.audit.provenance import load_config

REPO = Path(__file__).resolve().parents[1]


def repeated_defaults(values: dict, node: dict, defs: dict, prefix: str = "") -> list[str]:
    """Dotted keys of ``values`` whose value equals (as JSON) the schema default of that key."""
    out = []
    props = resolve_ref(node, defs).get("properties", {})
    for key, value in values.items():
        sub = props.get(key)
        if sub is None:
            continue
        if "default" in sub and json.dumps(sub["default"]) == json.dumps(value):
            out.append(f"{prefix}{key}")
        elif isinstance(value, dict):
            out.extend(repeated_defaults(value, sub, defs, f"{prefix}{key}."))
    return out


def test_repeated_defaults_are_found():
    schema = {"properties": {"s": {"properties": {"a": {"default": 1}, "b": {"default": [1, 2]}, "c": {}}}}}
    assert repeated_defaults({"s": {"a": 1, "b": [1, 3], "c": 5}}, schema, {}) == ["s.a"]


def test_config_yaml_repeats_no_schema_default():
    schema = load_schema()
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text(encoding="utf-8"))
    assert repeated_defaults(cfg, schema, schema["$defs"]) == []


def test_the_library_fills_a_section_as_the_workflow_does():
    whole = load_config(
        [REPO / "config" / "config.yaml"], schema=REPO / "src" / "dcfpb" / "data" / "config.schema.yaml"
    )
    for section in ("ground_motions", "spectra", "design", "opensees", "report"):
        assert fill_defaults(section, {}) == whole[section], section


def test_a_baseline_takes_its_absent_keys_from_the_schema(monkeypatch):
    from dcfpb.audit.config_schema import defaults_of
    from dcfpb.testing_format import baseline

    defaults = defaults_of("diagnosis.baseline")
    assert {"model", "law", "dt_max_s", "temperature_weight"} <= set(defaults)
    assert baseline.baseline_from_dict({}) == baseline.baseline_from_dict(defaults)
    # the reader has no default of its own: another schema default is what an empty baseline gets
    monkeypatch.setattr(baseline, "defaults_of", lambda path: {**defaults, "dt_max_s": 0.002})
    assert baseline.baseline_from_dict({}).dt_max_s == 0.002


def test_the_library_model_and_the_pipeline_assume_the_same_heat_partition():
    from dcfpb.audit.config_schema import defaults_of
    from dcfpb.bearing.model import BearingModel

    assert defaults_of("model")["heat_partition"] == BearingModel().heat_partition
