"""A pipeline config that fails the config schema (src/dcfpb/data/config.schema.yaml) is reported in one line."""

from __future__ import annotations

import copy
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from dcfpb.audit.config_errors import config_error_line

REPO = Path(__file__).resolve().parents[1]
SCHEMA = REPO / "src" / "dcfpb" / "data" / "config.schema.yaml"
# the schema's own top-level sections, in its order: the message must list exactly these
TOP_LEVEL = ", ".join(yaml.safe_load(SCHEMA.read_text(encoding="utf-8"))["properties"])


@pytest.fixture(scope="module")
def config() -> dict:
    return yaml.safe_load((REPO / "config" / "config.yaml").read_text(encoding="utf-8"))


def _with(config: dict, section: str, key: str | None, value) -> dict:
    cfg = copy.deepcopy(config)
    if key is None:
        cfg[section] = value
    else:
        cfg.setdefault(section, {})[key] = value  # a section config.yaml leaves to the schema defaults
    return cfg


def _update(base: dict, extra: dict) -> dict:
    """``base`` updated key by key with ``extra`` (nested mappings merged, lists replaced), as Snakemake does."""
    out = copy.deepcopy(base)
    for key, value in extra.items():
        out[key] = _update(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def test_shipped_configs_pass(config):
    assert config_error_line(config, SCHEMA) is None
    test = yaml.safe_load((REPO / "config" / "test.yaml").read_text(encoding="utf-8"))
    assert config_error_line(_update(config, test), SCHEMA) is None


@pytest.mark.parametrize(
    "section, key, value, line",
    [
        (
            "spectrum",
            None,
            {},
            f"unknown top-level config key 'spectrum' (did you mean 'spectra'?); allowed top-level keys: {TOP_LEVEL}",
        ),
        (
            "chapter2",
            None,
            {},
            f"unknown top-level config key 'chapter2' (renamed 'dependency'); allowed top-level keys: {TOP_LEVEL}",
        ),
        (
            "dependency",
            "dependency",
            {},
            "config key dependency: unknown key 'dependency' (renamed 'dependency.study'); allowed keys: "
            "record_table, study, appendix_a, appendix_b",
        ),
        ("model", "T0_c", -300, "config key model.T0_c: -300 is less than the minimum of -50"),
        ("model", "T0_c", 293.15, "config key model.T0_c: 293.15 is greater than the maximum of 100"),
        (
            "validation",
            "T0_policy",
            -300,
            "config key validation.T0_policy: -300 is less than the minimum of -50",
        ),
        ("design", "foo", 1, "config key design: unknown key 'foo'; allowed keys: table_Tb_s, model, example"),
        (
            "model",
            "model",
            "exact",
            "config key model.model: 'exact' is not one of ['simplified', 'precise', 'constant']",
        ),
    ],
)
def test_bad_config_is_one_line_naming_the_key(config, section, key, value, line):
    assert config_error_line(_with(config, section, key, value), SCHEMA) == line


def test_plausible_initial_temperatures_pass(config):
    # the plausible range of dcfpb.bearing.bounds (-50..100 degC): a temperature in K or degF is refused by the schema
    assert config_error_line(_with(config, "model", "T0_c", -40.0), SCHEMA) is None
    assert config_error_line(_with(config, "model", "T0_c", 60.0), SCHEMA) is None
    assert config_error_line(_with(config, "validation", "T0_policy", -40.0), SCHEMA) is None


@pytest.mark.integration
def test_workflow_stops_with_the_one_line(tmp_path):
    for name in ("Snakefile", "workflow", "config", "data"):
        src = REPO / name
        (shutil.copytree if src.is_dir() else shutil.copy2)(src, tmp_path / name)
    (tmp_path / "config" / "bad.yaml").write_text("spectrum: {}\n")
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "--cores",
            "1",
            "--dry-run",
            "--configfile",
            "config/test.yaml",
            "config/bad.yaml",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert (
        f"ValidationError: unknown top-level config key 'spectrum' (did you mean 'spectra'?); allowed top-level "
        f"keys: {TOP_LEVEL} "
        "(src/dcfpb/data/config.schema.yaml)"
    ) in out.splitlines()
    assert len(out.splitlines()) < 10 and "additionalProperties" not in out
