"""The full default run, read where ``make check`` left it (its forced run), not built again.

``tests/test_workflow.py`` checks the same properties on the small ``config/test.yaml`` DAG that it
builds itself; here they are checked on the run that regenerates the published tables.  Skipped
unless DCFPB_DEFAULT_RUN=1 (``conftest.default_run``).
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys

import pytest

from dcfpb.audit.provenance import read_provenance, verify

pytestmark = pytest.mark.integration


def test_every_regenerated_item_of_the_index_exists_with_its_log_and_benchmark(default_run):
    index = list(csv.DictReader(open(default_run / "reports/index.csv", encoding="utf-8")))
    regenerated = [r for r in index if r["state"] == "regenerated"]
    assert regenerated
    for row in regenerated:
        assert (default_run / row["file"]).is_file(), row
    logs = {p.stem: p.parent.name for p in (default_run / "logs").glob("*/*.log")}
    for row in regenerated:
        stage = logs.get(row["rule"])
        assert stage, f"rule {row['rule']} left no logs/<stage>/{row['rule']}.log"
        assert (default_run / "benchmarks" / stage / f"{row['rule']}.tsv").is_file(), row["rule"]


def test_every_output_of_the_default_run_carries_provenance_that_verifies(default_run, hash_each_netcdf_once):
    outputs = sorted(default_run.glob("results/**/*.nc")) + sorted(
        p
        for p in default_run.glob("reports/**/*")
        # reports/opensees/: the optional stage, not rerun where openseespy is not installed
        if p.suffix in (".csv", ".md", ".png") and p.name != "report.html" and p.parent.name != "opensees"
    )
    assert len(outputs) > 50
    cwd = os.getcwd()
    os.chdir(default_run)
    try:
        for p in outputs:
            rel = p.relative_to(default_run)
            rec = read_provenance(rel)
            assert rec["rule"] and rec["config_sha256"] and rec["git_commit"], rel
            assert json.loads(rec["config"]) is not None
            assert verify(rel) == [], rel
            if p.suffix == ".nc":
                assert f"rule {rec['rule']})" in rec["history"].splitlines()[-1]
    finally:
        os.chdir(cwd)


def test_after_the_default_run_nothing_is_planned(default_run):
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "1", "--dry-run"],
        cwd=default_run,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Nothing to be done" in proc.stdout + proc.stderr, (proc.stdout + proc.stderr)[-3000:]
